#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Write out/report.md and the comparison figures from the sweeps in out/.

usage: report.py OUTDIR

Reads OUTDIR/sweep_{paper,robust,pid}_{design,payload}.json (host_sim sweep
--json, with --csv-dir), writes OUTDIR/e_vs_delta.png (E% against delta, log
scale, all controllers), OUTDIR/u_paper_vs_robust.png (control signal of both
sliding-mode laws at one delta) and OUTDIR/report.md (every table beside the
paper's values). Sections other tools produce (the fixed-point sweeps and equiv.txt,
identification.txt, montecarlo.md, reliability.md in OUTDIR) are appended
when present.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CTRLS = ("paper", "robust", "pid")
VARIES = ("design", "payload")


def load(outdir, ctrl, vary):
    p = os.path.join(outdir, "sweep_%s_%s.json" % (ctrl, vary))
    with open(p) as f:
        return json.load(f)["runs"]


def e_vs_delta(sweeps, out_png):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, vary in zip(axes, VARIES):
        for ctrl, style in zip(CTRLS, ("o-", "s-", "^-")):
            runs = sorted(sweeps[(ctrl, vary)], key=lambda r: r["delta"])
            d = [r["delta"] for r in runs]
            e = [max(r["max_error_pct"], 1e-3) for r in runs]
            ax.plot(d, e, style, label=ctrl)
            bad = [(x, y) for x, y, r in zip(d, e, runs) if not r["stable"]]
            if bad:
                ax.plot(*zip(*bad), "rx", ms=12, mew=2, label="%s unstable" % ctrl)
        if vary == "design":
            paper = sorted(sweeps[("paper", vary)], key=lambda r: r["delta"])
            ax.plot([r["delta"] for r in paper], [r["paper_e_pct"] for r in paper], "k--",
                    lw=1, label="paper, Tables 1-2")
        ax.axhline(1.0, color="grey", lw=0.8, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$\delta = J_a/J$" if vary == "design" else
                      r"$\delta$ (real inertia $J/\delta$, design $J_a=J$)")
        ax.set_title("--vary %s" % vary)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("max tracking error E% (log)")
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def u_compare(sweeps, delta, out_png):
    fig, ax = plt.subplots(figsize=(10, 4))
    for ctrl, c in (("paper", "tab:red"), ("robust", "tab:blue")):
        run = min(sweeps[(ctrl, "design")], key=lambda r: abs(r["delta"] - delta))
        d = np.genfromtxt(run["csv"], delimiter=",", names=True)
        m = d["t_s"] <= 1.5
        ax.plot(d["t_s"][m], d["u_v"][m], color=c, lw=0.8,
                label="%s: chatter %.3f V RMS" % (ctrl, run["chatter_rms_v"]))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("u [V]")
    ax.set_title(r"Control signal at $\delta$ = %g (--vary design)" % delta)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def table(sweeps, vary):
    rows = sorted(sweeps[("paper", vary)], key=lambda r: (r["table"], -r["delta"]
                                                          if r["table"] == 2 else r["delta"]))
    by = {c: {r["delta_label"]: r for r in sweeps[(c, vary)]} for c in CTRLS}
    out = ["| table | δ | J/J_a | paper's E% | " +
           " | ".join("%s E%% / final cnt / chatter V" % c for c in CTRLS) + " |",
           "|---|---|---|---|" + "---|" * len(CTRLS)]
    for r in rows:
        cells = []
        for c in CTRLS:
            x = by[c][r["delta_label"]]
            cells.append("%.2f / %.1f / %.3f%s" % (x["max_error_pct"], x["final_error_counts"],
                                                  x["chatter_rms_v"],
                                                  "" if x["stable"] else " **unstable**"))
        out.append("| %d | %s | %.0f%% | %.2f | %s |" % (r["table"], r["delta_label"],
                                                         100.0 / r["delta"], r["paper_e_pct"],
                                                         " | ".join(cells)))
    return "\n".join(out)


def fixed_section(outdir, sweeps):
    """Paper mode on the integer-only path beside the float path."""
    out = []
    for vary in VARIES:
        p = os.path.join(outdir, "sweep_paper_%s_fixed.json" % vary)
        if not os.path.exists(p):
            continue
        with open(p) as f:
            fx = {r["delta_label"]: r for r in json.load(f)["runs"]}
        fl = {r["delta_label"]: r for r in sweeps[("paper", vary)]}
        if not out:
            out = ["## Fixed-point path (paper mode, `host_sim sweep --unchecked --arith fixed`)", "",
                   "The integer-only controller (firmware/core/mcq_*) beside the float32 one; "
                   "equivalence figures in `equiv.txt` (`host_sim equiv`).", ""]
        out += ["`--vary %s`:" % vary, "",
                "| δ | paper's E% | float E% | fixed E% | |ΔE%| | float final | fixed final | "
                "stable f/x |", "|---|---|---|---|---|---|---|---|"]
        for lab, r in sorted(fl.items(), key=lambda kv: -kv[1]["delta"]):
            x = fx[lab]
            out.append("| %s | %.2f | %.3f | %.3f | %.4f | %.2f | %.2f | %s/%s |" % (
                lab, r["paper_e_pct"], r["max_error_pct"], x["max_error_pct"],
                abs(r["max_error_pct"] - x["max_error_pct"]), r["final_error_counts"],
                x["final_error_counts"], "y" if r["stable"] else "n", "y" if x["stable"] else "n"))
        out.append("")
    eq = os.path.join(outdir, "equiv.txt")
    if os.path.exists(eq):
        with open(eq) as f:
            lines = [ln.strip() for ln in f if ln.startswith("equiv")]
        out += ["```"] + lines + ["```", ""]
    return out


def realistic_section(outdir, sweeps):
    """The paper mode's Tables 1 and 2 on the ideal and the realistic plant."""
    p = os.path.join(outdir, "sweep_paper_design_realistic.json")
    if not os.path.exists(p):
        return []
    with open(p) as f:
        real = json.load(f)["runs"]
    ideal = sweeps[("paper", "design")]
    out = ["## The paper's experiment on the realistic plant", "",
           "`host_sim sweep --unchecked --plant-model realistic`: amplifier lag 0.2 ms, one tick of delay, "
           "breakaway 1.3 ξ with a Stribeck curve, the Harmonic Drive's compliance and "
           "hysteresis (docs/montecarlo_identification.md). Nothing in that set was fitted to "
           "the paper's figures.", "",
           "| δ | paper E% | ideal E% | realistic E% | realistic final [counts] | realistic "
           "stable |", "|---|---|---|---|---|---|"]
    for x, r in zip(ideal, real):
        out.append("| %s | %.2f | %.2f | %.2f | %.1f | %s |" % (
            x["delta_label"], x["paper_e_pct"], x["max_error_pct"], r["max_error_pct"],
            r["final_error_counts"], "yes" if r["stable"] else "no"))
    return out + [""]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    outdir = sys.argv[1]
    try:
        sweeps = {(c, v): load(outdir, c, v) for c in CTRLS for v in VARIES}
    except (OSError, ValueError, KeyError) as e:
        sys.exit("report: missing or bad sweep: %s (run tools/reproduce.sh)" % e)
    e_vs_delta(sweeps, os.path.join(outdir, "e_vs_delta.png"))
    u_compare(sweeps, 1.0, os.path.join(outdir, "u_paper_vs_robust.png"))
    md = ["# Results", "",
          "Produced by `tools/reproduce.sh`. Every figure is from the firmware's control code "
          "(float path) on the simulated RH-8D, 1 ms tick, 90,000 counts/rev, no noise.",
          "Columns: E% = 100 max|θ*−θ|/Θ; final = mean |θ*−θ_meas| over the last 100 ms in "
          "counts; chatter = RMS of u minus its 21 ms moving average.", "",
          "## The paper's experiment (`--vary design`, J_a = δ·J, real motor nominal)", "",
          table(sweeps, "design"), "",
          "## Unknown payload (`--vary payload`, J_a = J, real inertia J/δ)", "",
          table(sweeps, "payload"), "",
          "## Figures", "",
          "- `fig1.png`, `fig2.png`: θ* and θ of every row of Tables 1 and 2 (paper mode), as "
          "the paper's Figs. 1-2; `fig_robust1.png`, `fig_robust2.png`, `fig_pid1.png`, "
          "`fig_pid2.png` the same for the other controllers.",
          "- `e_vs_delta.png`: E% against δ for the three controllers (log-log).",
          "- `u_paper_vs_robust.png`: the control signal of paper and robust mode at δ = 1.",
          "- `montecarlo.png`: E% against the real inertia over 10,000 random plants per "
          "controller, ideal and realistic plant (per-band median and p90 lines).", ""]
    md += realistic_section(outdir, sweeps)
    md += fixed_section(outdir, sweeps)
    ident = os.path.join(outdir, "identification.txt")
    if os.path.exists(ident):
        with open(ident) as f:
            md += ["## Identification (`tools/identify.py out/ident_log.csv`)", "",
                   "A PID-controlled multi-segment move on a plant with 3× the nominal inertia "
                   "and 1 count RMS encoder noise (true J = 2.061e-4 kg·m², v = 1.041e-3 N·m·s, "
                   "ξ = 0.119 N·m):", "", "```", f.read().strip(), "```", ""]
    for extra in ("montecarlo.md", "reliability.md"):
        p = os.path.join(outdir, extra)
        if os.path.exists(p):
            with open(p) as f:
                md += [f.read(), ""]
    with open(os.path.join(outdir, "report.md"), "w") as f:
        f.write("\n".join(md))
    print("wrote", os.path.join(outdir, "report.md"), "e_vs_delta.png", "u_paper_vs_robust.png")


if __name__ == "__main__":
    main()
