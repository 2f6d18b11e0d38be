#!/usr/bin/python3
"""Plot Monte Carlo results and write their summary table.

usage: plot_montecarlo.py OUTDIR MC_JSON [MC_JSON ...]

Each MC_JSON is `host_sim montecarlo --json` output (one per controller).
Writes OUTDIR/montecarlo.png (distribution of E% and final error per
controller, log scale, empirical CDF) and OUTDIR/montecarlo.md (worst case,
percentiles and the replay command of the worst run of each controller).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    outdir, paths = sys.argv[1], sys.argv[2:]
    data = []
    for p in paths:
        try:
            with open(p) as f:
                data.append(json.load(f))
        except (OSError, ValueError) as e:
            sys.exit("plot_montecarlo: cannot read %s: %s" % (p, e))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    md = ["## Monte Carlo robustness", "",
          "`host_sim montecarlo --runs N --seed S --controller C --jobs 2`: each run draws J "
          "log-uniform over [1/20, 20]×, ξ and v ±50 %, k ±20 %, the encoder resolution, "
          "noise 0-1.5 counts RMS, amplitude 0.2-2 rad and move time 0.5-2 s "
          "(docs/montecarlo_identification.md). Design model nominal in every run.", "",
          "| controller | runs | stable | E% p50 / p90 / p99 / max | final [counts] p50 / p90 / p99 | "
          "chatter [V] p50 / p90 | wall |",
          "|---|---|---|---|---|---|---|"]
    for d in data:
        res = d["results"]
        e = np.sort([max(r["max_error_pct"], 1e-3) for r in res])
        fe = np.sort([max(r["final_error_counts"], 1e-2) for r in res])
        y = np.arange(1, len(e) + 1) / len(e)
        axes[0].step(e, y, where="post", label=d["controller"])
        axes[1].step(fe, y, where="post", label=d["controller"])
        m, f, c = d["max_error_pct"], d["final_error_counts"], d["chatter_rms_v"]
        md.append("| %s | %d | %d | %.2f / %.2f / %.2f / %.1f | %.1f / %.1f / %.0f | %.3f / %.3f | "
                  "%.2f s |" % (d["controller"], d["runs"], d["stable"], m["p50"], m["p90"],
                                m["p99"], m["max"], f["p50"], f["p90"], f["p99"], c["p50"],
                                c["p90"], d["wall_s"]))
    for ax, lab in zip(axes, ("max tracking error E% (log)", "final error [counts] (log)")):
        ax.set_xscale("log")
        ax.set_xlabel(lab)
        ax.set_ylabel("fraction of runs ≤ x")
        ax.grid(alpha=0.3, which="both")
        ax.legend()
    axes[0].axvline(1.0, color="grey", ls=":", lw=1)
    axes[1].axvline(2.0, color="grey", ls=":", lw=1)
    fig.suptitle("Monte Carlo: %d runs per controller, seed %d" % (data[0]["runs"],
                                                                   data[0]["seed"]))
    fig.tight_layout()
    png = os.path.join(outdir, "montecarlo.png")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    md.append("")
    for d in data:
        worst = max(d["results"], key=lambda r: r["max_error_pct"])
        md.append("- worst %s run (E%% %.1f): `%s`" % (d["controller"], worst["max_error_pct"],
                                                       worst["replay"]))
    md.append("")
    with open(os.path.join(outdir, "montecarlo.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("wrote", png, os.path.join(outdir, "montecarlo.md"))


if __name__ == "__main__":
    main()
