#!/usr/bin/env python3
"""Log-log plot of relMSE against render seconds, one line per sampler.

usage: plot_convergence.py CSV|- OUT.png [--title TEXT] [--targets E1,E2,...]
The CSV is what `tessera converge --csv` writes (sampler, spp, seeds, seconds,
mse, relmse, est_relmse, efficiency; sampler "adaptive" for adaptive
sampling). The legend gives each sampler's fitted slope of log relMSE against
log seconds. --targets draws the relMSE levels of
converge's time-to-equal-error table as dashed lines (converge passes them).
Exit 3 when matplotlib is missing.
"""
import math
import sys

import plot_common


def slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    if n < 2:
        return float("nan")
    mx, my = sum(lx) / n, sum(ly) / n
    den = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / den if den > 0 else float("nan")


def main(argv):
    started = plot_common.begin(argv, __doc__, "relMSE against render time")
    if isinstance(started, int):
        return started
    plt, rows, title = started
    targets = [float(t) for t in argv[argv.index("--targets") + 1].split(",")] if "--targets" in argv[3:-1] else []
    samplers = []
    for r in rows:
        if r["sampler"] not in samplers:
            samplers.append(r["sampler"])
    fig, ax = plt.subplots(figsize=(7, 5), dpi=110)
    for s in samplers:
        pts = [(float(r["seconds"]), float(r["relmse"]), int(r["spp"])) for r in rows if r["sampler"] == s]
        pts = [p for p in pts if p[0] > 0 and p[1] > 0]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        ax.plot(xs, ys, marker="o", markersize=3, label=f"{s} (slope {slope(xs, ys):.2f})")
    for t in targets:
        ax.axhline(t, color="0.5", linestyle="--", linewidth=0.8)
        ax.annotate(f"relMSE {t:g}", (0.99, t), xycoords=("axes fraction", "data"), ha="right", va="bottom",
                    fontsize=8, color="0.4")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("render seconds (cumulative at doubling spp; adaptive: each render's)")
    ax.set_ylabel("relMSE vs reference (eps 0.01)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
