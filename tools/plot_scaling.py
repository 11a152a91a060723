#!/usr/bin/env python3
"""Speed-up and parallel efficiency against threads: measured and projected.

usage: plot_scaling.py CSV|- OUT.png [--title TEXT]
The CSV is what `tessera scale --csv` writes (source = measured,
dynamic-queue, lpt or lower-bound, and with --ranks measured-ranks and
rank-model; ranks; threads; seconds; speedup; efficiency ...). The x axis is
all threads, ranks x threads per rank; the rank series are drawn per
threads-per-rank.
Exit 3 when matplotlib is missing.
"""
import sys

import plot_common

STYLE = {
    "measured": dict(marker="o", linestyle="none", markersize=7, color="black"),
    "dynamic-queue": dict(marker=".", color="tab:blue"),
    "lpt": dict(marker=".", linestyle="--", color="tab:green"),
    "lower-bound": dict(linestyle=":", color="tab:gray"),
    "measured-ranks": dict(marker="s", linestyle="none", markersize=7, color="tab:red"),
    "rank-model": dict(marker="x", linestyle="-.", color="tab:red"),
}
LABEL = {
    "measured": "measured",
    "dynamic-queue": "projected: dynamic queue (tile order)",
    "lpt": "projected: longest tile first",
    "lower-bound": "bound: max(work/threads, largest tile)",
    "measured-ranks": "measured: MPI ranks x {t} thread(s)",
    "rank-model": "projected: MPI ranks x {t} thread(s)",
}


def total_threads(r):
    return int(r.get("ranks") or 1) * int(r["threads"])


def main(argv):
    started = plot_common.begin(argv, __doc__, "thread scaling")
    if isinstance(started, int):
        return started
    plt, rows, title = started
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=110)
    top = max(total_threads(r) for r in rows)
    a1.plot([1, top], [1, top], color="lightgray", label="ideal")
    series = [(s, None) for s in ["lower-bound", "lpt", "dynamic-queue", "measured"]]
    for source in ["rank-model", "measured-ranks"]:
        series += [(source, t) for t in sorted({int(r["threads"]) for r in rows if r["source"] == source})]
    for source, per_rank in series:
        pts = sorted((total_threads(r), float(r["speedup"]), float(r["efficiency"])) for r in rows
                     if r["source"] == source and (per_rank is None or int(r["threads"]) == per_rank))
        if not pts:
            continue
        t = [p[0] for p in pts]
        style = dict(STYLE[source])
        if per_rank is not None and per_rank > 1:
            style["alpha"] = 0.55
        label = LABEL[source].format(t=per_rank)
        a1.plot(t, [p[1] for p in pts], label=label, **style)
        a2.plot(t, [100 * p[2] for p in pts], label=label, **style)
    # A measured point is only as good as the cores the run got: say so beside it.
    for r in rows:
        if r["source"] == "measured" and r.get("cpu_cores"):
            note = f"{float(r['cpu_cores']):.2f} cores got"
            a1.annotate(note, (int(r["threads"]), float(r["speedup"])), textcoords="offset points", xytext=(6, 6), fontsize=7)
            a2.annotate(note, (int(r["threads"]), 100 * float(r["efficiency"])), textcoords="offset points", xytext=(6, -10), fontsize=7)
    for a in (a1, a2):
        a.set_xscale("log", base=2)
        a.set_xlabel("threads (ranks x threads per rank)")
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
