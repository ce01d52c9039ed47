#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (fuzz/corpus/<target>/seed_*) from the repository's own files:
the scenes, URDFs and joint trajectories, the meshes quoted in tests/mesh/*_test.cpp, and small edits of them
that reach each input class of issue #24 (deep nesting, huge counts, duplicates, out-of-range numbers), and
C3D files of the tests' independent writer (tests/support/c3d_writer.py).
Crash reproducers found by `make fuzz` are kept beside the seeds under other names (crash_*), never rewritten
by this script. Run from anywhere: python3 fuzz/make_seeds.py"""
import glob
import os
import re
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def write(target, name, data):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(folder, "seed_" + name), "wb") as f:
        f.write(data)


def read(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read().decode()


def raw_strings(path):
    """The R"(...)" literals of a test file, by the name of the constant they initialize."""
    text = read(path)
    return dict(re.findall(r'const std::string (k\w+) = R"\((.*?)\)";', text, re.S))


def clear_seeds():
    for f in glob.glob(os.path.join(CORPUS, "*", "seed_*")):
        os.remove(f)


def scene_json():
    files = sorted(glob.glob(os.path.join(ROOT, "scenes", "*.json"))) + sorted(
        glob.glob(os.path.join(ROOT, "tests", "scene", "data", "*.json")))
    for f in files:
        write("scene_json", os.path.basename(f), read(f))
    whip = read("scenes/whip_1.json")
    rod = read("scenes/rod_swing.json")
    write("scene_json", "deep_200.json", "[" * 200 + "]" * 200)
    write("scene_json", "deep_in_scene.json", rod.replace('"steps"', '"x": ' + "[" * 150 + "]" * 150 + ', "steps"', 1))
    write("scene_json", "duplicate_key.json", rod.replace('"steps"', '"steps": 10, "steps"', 1))
    write("scene_json", "duplicate_escaped_key.json", rod.replace('"steps"', '"steps": 10, "st\\u0065ps"', 1))
    write("scene_json", "number_1e400.json", re.sub(r'"time_step":\s*[0-9.e-]+', '"time_step": 1e400', rod, 1))
    write("scene_json", "steps_1e9.json", re.sub(r'"steps":\s*\d+', '"steps": 1000000000', rod, 1))
    write("scene_json", "steps_3e9.json", re.sub(r'"steps":\s*\d+', '"steps": 3000000000', rod, 1))
    write("scene_json", "box_1000.json",
          '{"object": {"mesh": {"box": {"nodes": [1000, 1000, 1000], "size": [1, 1, 1]}}, "density": 1,'
          ' "material": {"shear_modulus": 1, "bulk_modulus": 1}}}')
    write("scene_json", "box_overflow.json",
          '{"object": {"mesh": {"box": {"nodes": [2000, 2000, 2000], "size": [1, 1, 1]}}, "density": 1,'
          ' "material": {"shear_modulus": 1, "bulk_modulus": 1}}}')
    write("scene_json", "bad_utf8.json", b'{"name": "\xff\xfe", "object": 1}')
    write("scene_json", "robot_whip_edit.json", whip.replace("1.0", "-1.0", 1))


def msh():
    s = raw_strings("tests/mesh/msh_reader_test.cpp")
    for name, text in s.items():
        write("msh", name + ".msh", text)
    cube22 = s.get("kCube22", "")
    if cube22:
        write("msh", "nodes_1e9.msh", cube22.replace("$Nodes\n8\n", "$Nodes\n1000000000\n", 1))
        write("msh", "num_tags_huge.msh", cube22.replace("3 4 2 1 1 1 2 3 5", "3 4 9223372036854775807 1 1 1 2 3 5", 1))
        write("msh", "duplicate_tet.msh",
              cube22.replace("7\n1 15", "8\n1 15", 1).replace("$EndElements", "8 4 2 1 1 2 3 5 8\n$EndElements", 1))


def tetgen():
    s = raw_strings("tests/mesh/tetgen_reader_test.cpp")
    sep = "\n#--ele--\n"
    pairs = [("kNode0", "kEle0"), ("kNode1", "kEle1")]
    for node, ele in pairs:
        if node in s and ele in s:
            write("tetgen", node + ".txt", s[node] + sep + s[ele])
    if "kNode0" in s and "kEle0" in s:
        node, ele = s["kNode0"], s["kEle0"]
        write("tetgen", "points_1e9.txt", re.sub(r"^(\s*)\d+", r"\g<1>1000000000", node, 1, re.M) + sep + ele)
        write("tetgen", "tets_1e9.txt", node + sep + re.sub(r"^(\s*)\d+", r"\g<1>1000000000", ele, 1, re.M))


def urdf():
    files = sorted(glob.glob(os.path.join(ROOT, "robots", "*", "*.urdf"))) + sorted(
        glob.glob(os.path.join(ROOT, "tests", "robot", "data", "*.urdf")))
    for f in files:
        write("urdf", os.path.basename(f), read(f))
    planar = read("robots/planar3/planar3.urdf")
    write("urdf", "deep_200.urdf", '<robot name="r">' + "<a>" * 200 + "</a>" * 200 + "</robot>")
    cycle = ('<robot name="c"><link name="base"/><link name="a"/><link name="b"/>'
             '<joint name="j0" type="fixed"><parent link="base"/><child link="a"/></joint>'
             '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/></joint>'
             '<joint name="j2" type="continuous"><parent link="b"/><child link="a"/></joint></robot>')
    write("urdf", "cycle.urdf", cycle)
    island = ('<robot name="i"><link name="base"/><link name="a"/><link name="b"/><link name="c"/>'
              '<joint name="j0" type="fixed"><parent link="base"/><child link="a"/></joint>'
              '<joint name="j1" type="continuous"><parent link="b"/><child link="c"/></joint>'
              '<joint name="j2" type="continuous"><parent link="c"/><child link="b"/></joint></robot>')
    write("urdf", "cycle_island.urdf", island)
    write("urdf", "planar3_nan.urdf", planar.replace('xyz="0', 'xyz="nan', 1))


def controls_csv():
    files = [os.path.join(ROOT, "scenes", "yumi_rod_wave.csv")] + sorted(
        glob.glob(os.path.join(ROOT, "tests", "scene", "data", "*.csv")))
    for f in files:
        text = read(f)
        lines = text.splitlines(True)
        write("controls_csv", os.path.basename(f), "".join(lines[:12]))  # the header and a few samples
    base = "".join(read("scenes/yumi_rod_wave.csv").splitlines(True)[:6])
    write("controls_csv", "bom_crlf.csv", "\ufeff" + base.replace("\n", "\r\n"))
    write("controls_csv", "duplicate_joint.csv", "time,a,a\n0,1,2\n")
    write("controls_csv", "number_1e400.csv", "time,a\n0,1e400\n")
    write("controls_csv", "decreasing.csv", "time,a\n0,1\n0,2\n")


def c3d():
    """The small files of the C3D reader's tests (valid and bad; not the 70000-frame one, past -max_len)."""
    sys.dont_write_bytecode = True  # no __pycache__ in the source tree
    sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
    import c3d_writer
    with tempfile.TemporaryDirectory() as folder:
        c3d_writer.write_all(folder)
        for name in sorted(os.listdir(folder)):
            if name.endswith(".c3d") and os.path.getsize(os.path.join(folder, name)) <= 65536:
                with open(os.path.join(folder, name), "rb") as f:
                    write("c3d", name, f.read())


if __name__ == "__main__":
    clear_seeds()
    scene_json()
    msh()
    tetgen()
    urdf()
    controls_csv()
    c3d()
    for t in sorted(os.listdir(CORPUS)):
        print(t, len(os.listdir(os.path.join(CORPUS, t))), "files")
