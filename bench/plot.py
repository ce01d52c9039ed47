# SPDX-License-Identifier: MIT
"""fling_sweep's CSVs -> the paper's Figs. 3, 5, 8, 9 as PNG (next to the CSVs) and tables.md (markdown).

usage: python3 bench/plot.py SWEEP_DIR
Reads points.csv and fig3.csv, fig5.csv, fig8.csv, fig9.csv, knots.csv (whichever exist).
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

SOLVER_STYLE = {"newton": ("tab:blue", "o"), "ddp": ("tab:red", "s"), "ilqr": ("tab:orange", "^"),
                "ipopt": ("tab:green", "d")}
SCENE_TITLE = {"pendulum_hit_1": "pendulum", "whip_1": "rod (whip)", "cloth_toss_1arm": "cloth, one arm",
               "cloth_toss_2arm": "cloth, two arms"}


def read(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def sizes(r):
    return f"n_t={r['n_t']}, n_s={r['n_s']}, n_c={r['n_c']}, n_z={r['n_z']}"


def failed(p):
    """A point whose solver stopped on a failure (e.g. Ipopt's restoration): its time per iteration is not one."""
    status = p.get("solver_status", "")
    return "fail" in status.lower() or "FAILURE" in status


def per_iteration_split(iterations):
    """Mean wall seconds per iteration (iterations >= 1) spent in rollouts (line search) and in the rest."""
    its = [r for r in iterations if int(r["iteration"]) >= 1]
    if not its:
        return math.nan, math.nan
    roll = sum(fnum(r["rollout_s"]) for r in its) / len(its)
    lin = sum(fnum(r["derivative_s"]) + fnum(r["solve_s"]) for r in its) / len(its)
    return roll, lin


FIG3_TITLE = "Fig. 3: time per iteration vs horizon (same duration, h = T / n_t; ✗ = stopped)"
KNOTS_TITLE = "Knots every 25 ms: time per iteration vs n_t\n(h = T / n_t; ✗ = stopped or failed)"


def fig3(d, points, iterations, md, figure="fig3", title=FIG3_TITLE):
    """Seconds per iteration against n_t: Fig. 3 (per-step controls) or "knots" (a spline, knots fixed)."""
    pts = [p for p in points if p["figure"] == figure]
    if not pts:
        return
    by_point = defaultdict(list)
    for r in iterations:
        by_point[(r["scene"], r["solver"], r["n_t"])].append(r)
    scenes = list(dict.fromkeys(p["scene"] for p in pts))
    cols = min(2, len(scenes))
    rows_ = (len(scenes) + cols - 1) // cols
    fig, axes = plt.subplots(rows_, cols, figsize=(5.2 * cols, 3.6 * rows_), squeeze=False)
    for ax in axes.flat[len(scenes):]:
        ax.set_visible(False)
    for ax, scene in zip(axes.flat, scenes):
        for solver in dict.fromkeys(p["solver"] for p in pts if p["scene"] == scene):
            color, marker = SOLVER_STYLE.get(solver, ("k", "."))
            rows = [p for p in pts if p["scene"] == scene and p["solver"] == solver]
            ok = [p for p in rows if fnum(p["cpu_per_iteration"]) > 0 and not failed(p)]
            xs = [int(p["n_t"]) for p in ok]
            ax.plot(xs, [fnum(p["cpu_per_iteration"]) for p in ok], color=color, marker=marker, label=f"{solver} (CPU)")
            ax.plot(xs, [fnum(p["wall_per_iteration"]) for p in ok], color=color, ls=":", label=f"{solver} (wall)")
            for p in rows:
                if p["status"] != "finished" or failed(p):
                    y = fnum(p["cpu_per_iteration"])
                    why = p["status"] if p["status"] != "finished" else p["solver_status"]
                    ax.annotate("✗ " + why.split(":")[0].split(" ")[0], (int(p["n_t"]), y if y > 0 else ax.get_ylim()[1]),
                                color=color, fontsize=7)
        ns = next((p for p in pts if p["scene"] == scene and p["n_s"]), None)
        sub = f"n_s={ns['n_s']}, n_c={ns['n_c']}" if ns else ""
        ax.set_title(f"{SCENE_TITLE.get(scene, scene)}\n{sub}", fontsize=9)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        horizons = sorted({int(p["n_t"]) for p in pts if p["scene"] == scene})
        ax.set_xticks(horizons)
        ax.set_xticklabels([str(h) for h in horizons])
        ax.minorticks_off()
        ax.set_xlabel("n_t")
        ax.grid(True, which="both", alpha=0.3)
    for row in axes:
        row[0].set_ylabel("seconds per iteration")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, f"{figure}.png"), dpi=110)
    plt.close(fig)

    md.append(f"### {title.split(':')[0].splitlines()[0]}: seconds per iteration\n")
    md.append("| scene | n_t | n_s | n_c | n_z | knots | solver | status | its | CPU s/it | wall s/it | wall s/it in rollouts | wall s/it in derivatives + solve | peak RSS MB |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for p in pts:
        roll, lin = per_iteration_split(by_point[(p["scene"], p["solver"], p["n_t"])])
        knots = p.get("n_k") or "—"
        md.append(f"| {p['scene']} | {p['n_t']} | {p['n_s']} | {p['n_c']} | {p['n_z']} | {knots if knots != '0' else '—'} | {p['solver']} | {p['status']} | "
                  f"{p['iterations']} | {fmt(p['cpu_per_iteration'])} | {fmt(p['wall_per_iteration'])} | {fmt(roll)} | {fmt(lin)} | {fmt(p['max_rss_mb'])} |")
    md.append("")


def fmt(v):
    v = fnum(v)
    if math.isnan(v):
        return "—"
    return f"{v:.3g}"


def convergence(d, name, title, rows, key, ylabel, md_rows, x="iteration"):
    """One panel per scene: `key` against iteration (or CPU seconds), one line per series."""
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    fig, axes = plt.subplots(1, len(scenes), figsize=(5 * len(scenes), 3.8), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        series = defaultdict(list)
        for r in rows:
            if r["scene"] == scene:
                series[key(r)].append(r)
        for label, rs in series.items():
            xs = [fnum(r[x]) for r in rs]
            ax.plot(xs, [max(fnum(r["objective"]), 1e-300) for r in rs], marker=".", label=label)
        r0 = next(r for r in rows if r["scene"] == scene)
        ax.set_title(f"{SCENE_TITLE.get(scene, scene)} ({sizes(r0)})", fontsize=9)
        ax.set_yscale("log")
        ax.set_xlabel("iteration" if x == "iteration" else "CPU seconds")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel(ylabel)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, name), dpi=110)
    plt.close(fig)


def summary_table(md, title, pts, label):
    md.append(f"### {title}\n")
    md.append("| scene | sizes | series | status | solver status | its | first O | last O | CPU s/it | wall s/it |")
    md.append("|---|---|---|---|---|---|---|---|---|---|")
    for p in pts:
        md.append(f"| {p['scene']} | {sizes(p)} | {label(p)} | {p['status']} | {p['solver_status']} | {p['iterations']} | "
                  f"{fmt(p['first_objective'])} | {fmt(p['last_objective'])} | {fmt(p['cpu_per_iteration'])} | "
                  f"{fmt(p['wall_per_iteration'])} |")
    md.append("")


def lambda_label(r):
    return "adaptive" if r["adaptive"] == "1" else f"λ = {fnum(r['lambda']):g}"


def fig9(d, rows, pts, md):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    series = defaultdict(list)
    for r in rows:
        series[r["solver"]].append(r)
    for solver, rs in series.items():
        color, marker = SOLVER_STYLE.get(solver, ("k", "."))
        its = [int(r["iteration"]) for r in rs]
        axes[0].plot(its, [fnum(r["objective"]) for r in rs], color=color, marker=marker, ms=3, label=solver)
        axes[1].plot(its, [max(fnum(r["violation"]), 1e-17) for r in rs], color=color, marker=marker, ms=3, label=solver)
    r0 = rows[0]
    axes[0].set_title(f"objective (reduced whip: {sizes(r0)})", fontsize=9)
    axes[1].set_title("dynamics violation max |g| (N)", fontsize=9)
    for ax in axes:
        ax.set_yscale("log")
        ax.set_xlabel("iteration")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    if "ipopt" not in series:
        fig.suptitle("Fig. 9 (Newton and DDP only: this build has no Ipopt)", fontsize=10)
    else:
        fig.suptitle("Fig. 9: Newton, DDP and Ipopt", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig9.png"), dpi=110)
    plt.close(fig)
    md.append("### Fig. 9: reduced whip\n")
    md.append("| solver | status | solver status | its | last O | max violation over iterates (N) | final violation (N) | CPU s/it |")
    md.append("|---|---|---|---|---|---|---|---|")
    for p in pts:
        rs = series.get(p["solver"], [])
        v = [fnum(r["violation"]) for r in rs]
        md.append(f"| {p['solver']} | {p['status']} | {p['solver_status']} | {p['iterations']} | {fmt(p['last_objective'])} | "
                  f"{fmt(max(v) if v else math.nan)} | {fmt(v[-1] if v else math.nan)} | {fmt(p['cpu_per_iteration'])} |")
    md.append("")


def main():
    d = sys.argv[1]
    points = read(os.path.join(d, "points.csv"))
    md = []
    if points:
        p = points[0]
        md.append(f"Machine: {p['hostname']}, {p['cpu_model']}, {p['cores']} cores; build {p['build_type']}.\n")
    fig3(d, points, read(os.path.join(d, "fig3.csv")), md)
    fig3(d, points, read(os.path.join(d, "knots.csv")), md, figure="knots", title=KNOTS_TITLE)
    f5 = read(os.path.join(d, "fig5.csv"))
    if f5:
        convergence(d, "fig5.png", "Fig. 5: DDP objective per iteration, fixed λ and adaptive", f5, lambda_label, "objective", md)
        summary_table(md, "Fig. 5: DDP, fixed λ and adaptive", [p for p in points if p["figure"] == "fig5"], lambda_label)
    f8 = read(os.path.join(d, "fig8.csv"))
    if f8:
        convergence(d, "fig8.png", "Fig. 8: Newton vs DDP, objective per iteration", f8, lambda r: r["solver"], "objective", md)
        convergence(d, "fig8_time.png", "Fig. 8: Newton vs DDP, objective per CPU second", f8, lambda r: r["solver"],
                    "objective", md, x="cpu_s")
        summary_table(md, "Fig. 8: Newton vs DDP", [p for p in points if p["figure"] == "fig8"], lambda r: r["solver"])
    f9 = read(os.path.join(d, "fig9.csv"))
    if f9:
        fig9(d, f9, [p for p in points if p["figure"] == "fig9"], md)
    with open(os.path.join(d, "tables.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"wrote the figures and tables.md in {d}")


if __name__ == "__main__":
    main()
