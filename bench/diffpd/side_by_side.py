# SPDX-License-Identifier: MIT
"""Medians of bench/diffpd/side_by_side.sh's log: per bar size, fling (plain, kept), the reference and DiffPD
(forward, backward), CPU s (wall s), each round's median first, then the median over rounds, and the ratios
fling / reference and DiffPD / fling (CPU). usage: python3 bench/diffpd/side_by_side.py LOG..."""
import re
import statistics
import sys
from collections import defaultdict

LINE = re.compile(r"^(fling|reference|diffpd) (\S+) (\S+) round (\d+) (.*)$")
ROUND = re.compile(r"^== round (\d+) (\S+) load_before (\S+)")


def main():
    runs = defaultdict(lambda: defaultdict(list))  # (who, size) -> round -> [figures]
    loads = defaultdict(list)
    for path in sys.argv[1:]:
        for line in open(path):
            if m := ROUND.match(line):
                loads[m[2]].append(float(m[3]))
            elif m := LINE.match(line):
                who, kind, size, rnd, rest = m.groups()
                f = rest.split()
                runs[(f"{who} {kind}", size)][(path, int(rnd))].append(dict(zip(f[::2], map(float, f[1::2]))))

    def med(who, size, key):
        per_round = [statistics.median(r[key] for r in rs) for rs in runs[(who, size)].values()]
        return (statistics.median(per_round), per_round) if per_round else (None, [])

    sizes = sorted({s for _, s in runs}, key=lambda s: eval(s.replace("x", "*")))
    for size in sizes:
        print(f"{size}: load at round start {loads[size]}")
        for who in sorted({w for w, s in runs if s == size}):
            keys = ("fcpu", "fwall", "bcpu", "bwall") if who.startswith("diffpd") else ("cpu", "wall")
            parts = []
            for k in keys:
                m, rounds = med(who, size, k)
                parts.append(f"{k} {m:.4g} (rounds {', '.join(f'{x:.4g}' for x in rounds)})")
            print(f"  {who}: " + "; ".join(parts))
        fling, _ = med("fling plain", size, "cpu")
        ref = [med(w, size, "cpu")[0] for w in ("reference ldlt", "reference cholmod") if runs.get((w, size))]
        dpd_f, _ = med("diffpd newton_cholesky", size, "fcpu")
        dpd_b, _ = med("diffpd newton_cholesky", size, "bcpu")
        if fling and ref:
            print(f"  reference / fling plain (CPU): {ref[0] / fling:.2f}")
        if fling and dpd_f is not None:
            print(f"  DiffPD (forward + backward) / fling plain (CPU): {(dpd_f + dpd_b) / fling:.1f}; "
                  f"DiffPD forward / fling plain: {dpd_f / fling:.1f}")
        kept, _ = med("fling kept", size, "cpu")
        if kept and dpd_f is not None:
            print(f"  DiffPD (forward + backward) / fling kept (CPU): {(dpd_f + dpd_b) / kept:.1f}")


if __name__ == "__main__":
    main()
