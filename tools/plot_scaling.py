#!/usr/bin/env python3
"""Speed-up and parallel efficiency against threads: measured and projected.

usage: plot_scaling.py CSV|- OUT.png [--title TEXT]
The CSV is what `tessera scale --csv` writes (source = measured,
dynamic-queue, lpt or lower-bound; threads; seconds; speedup; efficiency ...).
Exit 3 when matplotlib is missing.
"""
import sys

import plot_common

STYLE = {
    "measured": dict(marker="o", linestyle="none", markersize=7, color="black"),
    "dynamic-queue": dict(marker=".", color="tab:blue"),
    "lpt": dict(marker=".", linestyle="--", color="tab:green"),
    "lower-bound": dict(linestyle=":", color="tab:gray"),
}
LABEL = {
    "measured": "measured",
    "dynamic-queue": "projected: dynamic queue (tile order)",
    "lpt": "projected: longest tile first",
    "lower-bound": "bound: max(work/threads, largest tile)",
}


def main(argv):
    started = plot_common.begin(argv, __doc__, "thread scaling")
    if isinstance(started, int):
        return started
    plt, rows, title = started
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=110)
    top = max(int(r["threads"]) for r in rows)
    a1.plot([1, top], [1, top], color="lightgray", label="ideal")
    for source in ["lower-bound", "lpt", "dynamic-queue", "measured"]:
        pts = sorted((int(r["threads"]), float(r["speedup"]), float(r["efficiency"])) for r in rows if r["source"] == source)
        if not pts:
            continue
        t = [p[0] for p in pts]
        a1.plot(t, [p[1] for p in pts], label=LABEL[source], **STYLE[source])
        a2.plot(t, [100 * p[2] for p in pts], label=LABEL[source], **STYLE[source])
    # A measured point is only as good as the cores the run got: say so beside it.
    for r in rows:
        if r["source"] == "measured" and r.get("cpu_cores"):
            note = f"{float(r['cpu_cores']):.2f} cores got"
            a1.annotate(note, (int(r["threads"]), float(r["speedup"])), textcoords="offset points", xytext=(6, 6), fontsize=7)
            a2.annotate(note, (int(r["threads"]), 100 * float(r["efficiency"])), textcoords="offset points", xytext=(6, -10), fontsize=7)
    for a in (a1, a2):
        a.set_xscale("log", base=2)
        a.set_xlabel("threads")
        a.grid(True, which="both", alpha=0.3)
    a1.set_yscale("log", base=2)
    a1.set_ylabel("speed-up")
    a2.set_ylabel("parallel efficiency (%)")
    a2.set_ylim(0, 105)
    a1.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
