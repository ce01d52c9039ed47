#!/usr/bin/env python3
"""An independent C3D writer, from the C3D manual (https://www.c3d.org), with the standard library only: the
files that tests/io/c3d_reader_test.cpp reads and the fuzz seeds of fuzz/make_seeds.py. It shares no code with
the C++ reader, so a misreading of the manual on one side shows as a mismatch.

Usage: c3d_writer.py OUTDIR [CASE...]  writes OUTDIR/<case>.c3d for every case below (or those named) and, for
the valid ones,
       c3d_writer.py --from-csv MOTION.csv OUT.c3d  writes a motion CSV (uniform times, m; empty cells missing) as
the float C3D a motion-capture system would hand over (its clock starts at the first frame);
OUTDIR/<case>.csv: what the writer meant, as a motion CSV (time from 0 at the first stored frame, m, empty
cells for invalid samples) whose first line "# tolerance T" is how far a reader may be off (m): 0 for float
data, half a scale step for int16 data."""
import math
import os
import struct
import sys

CHAR, BYTE, INT16, FLOAT = -1, 1, 2, 4


def f32(v):
    """v rounded to the nearest 32-bit float, as the file stores it."""
    return struct.unpack("<f", struct.pack("<f", v))[0]


def dec_float(v):
    """The 4 bytes of v as a DEC (VAX F) float: ±0.1f × 2^(E−128), stored as two little-endian 16-bit words,
    the first with the sign, the exponent and the fraction's top 7 bits. v must be a 32-bit float."""
    if v != v:
        return struct.pack("<HH", 0x8000, 0)  # the "reserved operand", DEC's not-a-number
    if v == 0:
        return b"\0\0\0\0"
    sign = 1 if v < 0 else 0
    m, e = math.frexp(abs(v))  # |v| = m·2^e, 1/2 <= m < 1: DEC's own normalization
    mantissa = int(m * (1 << 24))  # exact for a 32-bit float: 24 significant bits, the top one hidden
    exponent = e + 128
    assert 1 <= exponent <= 255 and m * (1 << 24) == mantissa
    fraction = mantissa - (1 << 23)
    return struct.pack("<HH", (sign << 15) | (exponent << 7) | (fraction >> 16), fraction & 0xFFFF)


class Format:
    """The number formats of a processor type: 84 Intel, 85 DEC, 86 MIPS (big-endian)."""

    def __init__(self, processor):
        self.processor = processor
        self.order = ">" if processor == 86 else "<"

    def int16(self, v):
        return struct.pack(self.order + "h", v)

    def uint16(self, v):
        return struct.pack(self.order + "H", v)

    def float(self, v):
        return dec_float(f32(v)) if self.processor == 85 else struct.pack(self.order + "f", v)


class Param:
    def __init__(self, group, name, kind, values, dims=None, locked=False):
        self.group, self.name, self.kind, self.values, self.locked = group, name, kind, values, locked
        if kind == CHAR:
            strings = [values] if isinstance(values, str) else list(values)
            width = max([len(s) for s in strings] + [1])
            self.data = b"".join(s.ljust(width).encode() for s in strings)
            self.dims = dims if dims is not None else ([width] if isinstance(values, str) else [width, len(strings)])
        else:
            self.values = values if isinstance(values, list) else [values]
            self.dims = dims if dims is not None else ([] if not isinstance(values, list) else [len(values)])


def parameter_section(fmt, groups, params, order=None, next_patch=None):
    """The parameter section: the 4-byte header and the group and parameter records, each with its offset to
    the next one (counted from the offset's own first byte; 0 after the last), padded to 512-byte blocks.
    groups: [(id, name)]; order: record order as indices into groups + params (default: all groups first);
    next_patch: {record index: offset} writes a wrong offset there."""
    ids = {name: gid for gid, name in groups}
    records = []
    for gid, name in groups:
        n = name.encode()
        records.append((struct.pack("bb", len(n), -gid) + n, struct.pack("B", 0)))
    for p in params:
        n = p.name.encode()
        head = struct.pack("bb", -len(n) if p.locked else len(n), ids[p.group.upper()]) + n
        if p.kind == CHAR:
            data = p.data
        elif p.kind == BYTE:
            data = bytes(p.values)
        elif p.kind == INT16:
            data = b"".join(fmt.int16(v) if v < 32768 else fmt.uint16(v) for v in p.values)
        else:
            data = b"".join(fmt.float(v) for v in p.values)
        body = struct.pack("bB", p.kind, len(p.dims)) + bytes(p.dims) + data + struct.pack("B", 0)
        records.append((head, body))
    order = order if order is not None else list(range(len(records)))
    out = b""
    for k, r in enumerate(order):
        head, body = records[r]
        offset = 0 if k == len(order) - 1 else 2 + len(body)
        if next_patch and k in next_patch:
            offset = next_patch[k]
        out += head + fmt.int16(offset) + body
    blocks = (4 + len(out) + 511) // 512
    section = struct.pack("BBBB", 1, 0x50, blocks, fmt.processor) + out
    return section + b"\0" * (blocks * 512 - len(section))


def write_one(folder, name, processor=84, scale=-0.1, units="mm", rate=100.0, frames=4, markers=3,
               labels=None, analog_channels=0, analog_samples=1, invalid=(), locked=False, shuffled=False,
               mixed_case=False, long_frames=None, label_split=255, drop=(), tweak=None, data=None):
    """One C3D file and the CSV of its intended values. Marker j at frame k is at a smooth, distinct position;
    `invalid` holds (frame, marker) pairs written with residual −1 (and junk coordinates); long_frames "trial"
    or "long" gives the frame count in TRIAL:ACTUAL_START/END_FIELD or POINT:LONG_FRAMES (POINT:FRAMES 65535);
    `drop` names POINT parameters left out (the reader takes the header's words instead); `data` (frames × markers
    of (x, y, z) in `units`, or None for a missing sample) replaces the smooth positions."""
    fmt = Format(processor)
    floats = scale < 0
    metres = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}.get(units.lower(), 1.0)
    labels = labels if labels is not None else ["marker%d" % j for j in range(markers)]
    truth = [[(100 * j + 12.5 * math.sin(0.3 * k + j), -50.25 * j + 70 * math.sin(0.1 * k),
               300 + 20 * math.cos(0.05 * k) - 3.3 * j) for j in range(markers)] for k in range(frames)]
    if data is not None:
        invalid = set(invalid) | {(k, j) for k in range(frames) for j in range(markers) if data[k][j] is None}
        truth = [[x if x is not None else (0.0, 0.0, 0.0) for x in row] for row in data]
    analog_per_frame = analog_channels * analog_samples
    p = ("Point", "Rate") if mixed_case else ("POINT", "RATE")
    params = [
        Param(p[0], "USED", INT16, markers, locked=locked),
        Param(p[0], p[1], FLOAT, rate, locked=locked),
        Param("POINT", "SCALE", FLOAT, scale),
        Param("POINT", "UNITS", CHAR, units),
        Param("POINT", "DATA_START", INT16, 0),  # patched below
        Param("POINT", "FRAMES", INT16, min(frames, 65535) if not long_frames else 65535),
    ]
    for chunk in range(0, max(len(labels), 1), label_split):
        params.append(Param("POINT", "LABELS" if chunk == 0 else "LABELS%d" % (chunk // label_split + 1), CHAR,
                            labels[chunk:chunk + label_split]))
    params.append(Param("ANALOG", "USED", INT16, analog_channels))
    if analog_channels:
        params.append(Param("ANALOG", "RATE", FLOAT, rate * analog_samples))
    if long_frames == "trial":
        params.append(Param("TRIAL", "ACTUAL_START_FIELD", INT16, [1, 0]))
        params.append(Param("TRIAL", "ACTUAL_END_FIELD", INT16, [frames & 0xFFFF, frames >> 16]))
    elif long_frames == "long":
        params.append(Param("POINT", "LONG_FRAMES", FLOAT, float(frames)))
    params = [q for q in params if not (q.group.upper() == "POINT" and q.name.upper() in drop)]
    groups = [(1, "POINT"), (2, "ANALOG"), (3, "TRIAL")]
    if tweak and "params" in tweak:
        tweak["params"](params)
    count = len(groups) + len(params)
    order = None
    if shuffled:  # parameters before their groups, as the manual allows
        order = list(range(len(groups), count)) + list(range(len(groups)))
    patch = tweak.get("next") if tweak else None
    section = parameter_section(fmt, groups, params, order, patch)
    data_start = 2 + len(section) // 512
    for q in params:
        if q.name == "DATA_START" and not (tweak and "data_start" in tweak):
            q.values = [data_start]
        elif q.name == "DATA_START":
            q.values = [tweak["data_start"]]
    section = parameter_section(fmt, groups, params, order, patch)

    word = fmt.float if floats else fmt.int16
    data = []
    for k in range(frames):
        for j in range(markers):
            x = truth[k][j]
            if (k, j) in invalid:
                junk = float("nan") if floats else 0
                data.append(word(junk) * 3 + (fmt.float(-1.0) if floats else fmt.int16(-1)))
            elif floats:
                data.append(b"".join(fmt.float(f32(c)) for c in x) + fmt.float(float((0x1F << 8) | 2)))
            else:
                data.append(b"".join(fmt.int16(round(c / scale)) for c in x) + fmt.int16((0x1F << 8) | 2))
        for a in range(analog_per_frame):
            data.append(fmt.float(f32(1000.0 + a)) if floats else fmt.int16(-2000 + a))  # junk the reader skips

    header = bytearray(512)
    header[0], header[1] = 2, 0x50
    header[2:4] = fmt.uint16(markers & 0xFFFF)
    header[4:6] = fmt.uint16(analog_per_frame)
    header[6:8] = fmt.uint16(1)
    header[8:10] = fmt.uint16(min(frames, 65535))
    header[10:12] = fmt.uint16(10)
    header[12:16] = fmt.float(scale)
    header[16:18] = fmt.uint16(data_start)
    header[18:20] = fmt.uint16(analog_samples)
    header[20:24] = fmt.float(rate)
    blob = bytes(header) + section + b"".join(data)
    if tweak and "bytes" in tweak:
        blob = tweak["bytes"](bytearray(blob))
    with open(os.path.join(folder, name + ".c3d"), "wb") as f:
        f.write(bytes(blob))
    if tweak:
        return
    tolerance = 0.0 if floats else 0.5 * scale * metres
    lines = ["# tolerance %r" % tolerance,
             ",".join(["time"] + ["%s.%s" % (n or "M%d" % (j + 1), c) for j, n in enumerate(labels) for c in "xyz"])]
    for k in range(frames):
        cells = [repr(k / rate)]
        for j in range(markers):
            for c in truth[k][j]:
                cells.append("" if (k, j) in invalid else repr((f32(c) if floats else c) * metres))
        lines.append(",".join(cells))
    with open(os.path.join(folder, name + ".csv"), "w") as f:
        f.write("\n".join(lines) + "\n")


def set_param(name, kind, values, dims=None):
    def edit(params):
        for q in params:
            if q.name == name:
                params.remove(q)
                break
        if kind is not None:
            params.append(Param("POINT", name, kind, values, dims))
    return edit


def write_all(folder, only=()):
    os.makedirs(folder, exist_ok=True)

    def write_case(folder, name, **options):
        if not only or name in only:
            write_one(folder, name, **options)
    # valid files
    write_case(folder, "intel_float", invalid={(1, 2)})
    write_case(folder, "intel_int", scale=0.05, markers=4, frames=6, rate=120.0, analog_channels=2,
               analog_samples=2, invalid={(0, 1), (5, 3)})
    write_case(folder, "dec_float", processor=85, units="cm", rate=60.0, analog_channels=3, locked=True,
               invalid={(2, 0)})
    write_case(folder, "dec_int", processor=85, scale=0.125, units="mm", analog_channels=1, analog_samples=10)
    write_case(folder, "mips_float", processor=86, units="m", scale=-1.0, analog_channels=1, analog_samples=4,
               shuffled=True, mixed_case=True, invalid={(3, 1)})
    write_case(folder, "mips_int", processor=86, scale=0.1, rate=250.0, frames=5, analog_channels=4)
    labels = ["L%03d" % j for j in range(260)]
    labels[2] = ""
    write_case(folder, "labels2", markers=260, frames=2, labels=labels)
    write_case(folder, "long_frames", scale=0.5, markers=1, frames=70000, rate=1000.0, long_frames="trial")
    write_case(folder, "long_frames_float", scale=-1.0, markers=1, frames=65600, rate=500.0, long_frames="long")
    write_case(folder, "header_words", scale=0.25, processor=86, drop=("USED", "RATE", "SCALE", "DATA_START", "FRAMES"))
    # bad files, each refused with the field named (tests/io/c3d_reader_test.cpp)
    good = dict(invalid={(1, 2)})
    write_case(folder, "bad_wrong_key", tweak={"bytes": lambda b: b[:1] + b"\x51" + b[2:]}, **good)
    write_case(folder, "bad_truncated", tweak={"bytes": lambda b: b[:len(b) - 20]}, **good)
    write_case(folder, "bad_truncated_header", tweak={"bytes": lambda b: b[:300]}, **good)
    write_case(folder, "bad_parameter_block", tweak={"bytes": lambda b: b"\xc8" + b[1:]}, **good)
    write_case(folder, "bad_processor", tweak={"bytes": lambda b: b[:512 + 3] + b"\x5a" + b[512 + 4:]}, **good)
    write_case(folder, "bad_units", units="furlong", tweak={"params": lambda ps: None}, **good)
    write_case(folder, "bad_no_units", tweak={"params": set_param("UNITS", None, None)}, **good)
    write_case(folder, "bad_rate_zero", rate=0.0, tweak={"params": lambda ps: None}, **good)
    write_case(folder, "bad_rate_nan", tweak={"params": set_param("RATE", FLOAT, float("nan"))}, **good)
    write_case(folder, "bad_data_start", tweak={"data_start": 400}, **good)
    write_case(folder, "bad_next_past_end", tweak={"next": {2: 30000}}, **good)
    write_case(folder, "bad_next_loop", tweak={"next": {4: -20}}, **good)
    write_case(folder, "bad_frames_huge", tweak={"params": set_param("FRAMES", INT16, 60000)}, **good)
    write_case(folder, "bad_dims_past_end", tweak={"params": set_param("JUNK", CHAR, "x", [255, 255])}, **good)
    write_case(folder, "bad_analog_rate", analog_channels=2,
               tweak={"params": lambda ps: [setattr(q, "values", [150.0]) for q in ps if q.group == "ANALOG"
                                            and q.name == "RATE"]}, **good)
    nan_x = b"\x00\x00\xc0\x7f"  # a float NaN over the last frame's last x (a valid sample)
    write_case(folder, "bad_sample_nan", tweak={"bytes": lambda b: b[:len(b) - 16] + nan_x + b[len(b) - 12:]}, **good)


def write_motion_csv_as_c3d(csv_path, c3d_path):
    with open(csv_path) as f:
        rows = [line.strip().split(",") for line in f if line.strip() and not line.startswith("#")]
    header, body = rows[0], rows[1:]
    names = [header[c][:-2] for c in range(1, len(header), 3)]
    times = [float(r[0]) for r in body]
    step = (times[-1] - times[0]) / (len(times) - 1)
    if any(abs(b - a - step) > 1e-9 for a, b in zip(times, times[1:])):
        sys.exit(f"{csv_path}: times are not uniform: a C3D file has one rate")
    data = [[tuple(float(r[1 + 3 * j + d]) for d in range(3)) if all(r[1 + 3 * j + d] for d in range(3)) else None
             for j in range(len(names))] for r in body]
    folder, name = os.path.split(os.path.splitext(c3d_path)[0])
    write_one(folder or ".", name, scale=-1.0, units="m", rate=1 / step, frames=len(body), markers=len(names),
              labels=names, data=data)
    os.remove(os.path.join(folder or ".", name + ".csv"))  # what the writer meant: the input itself


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if sys.argv[1] == "--from-csv":
        write_motion_csv_as_c3d(sys.argv[2], sys.argv[3])
    else:
        write_all(sys.argv[1], sys.argv[2:])
