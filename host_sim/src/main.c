/* SPDX-License-Identifier: MIT */
/*
 * host_sim - runs the drive firmware against a simulated RH-8D.
 * See usage() for the commands; README.md for how to read the output.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "equiv.h"
#include "hil.h"
#include "montecarlo.h"

void host_sim_usage(FILE *f)
{
    fputs(
        "usage: host_sim COMMAND [OPTIONS]\n"
        "\n"
        "Runs the drive firmware's 1 ms control tick against a simulated Harmonic\n"
        "Drive RH-8D-6006 (Mamani, Becedas, Feliu: Robust Position Control of a DC\n"
        "Motor by Sliding Mode). delta = J_a/J is the design-to-real inertia ratio.\n"
        "\n"
        "commands:\n"
        "  run      one closed-loop experiment\n"
        "  sweep    the 13 rows of the paper's Tables 1 and 2\n"
        "  plant    open-loop plant: voltage profile in, true state out\n"
        "  bench    simulation speed: simulated seconds per wall second\n"
        "  montecarlo  random plants and moves, percentiles (host_sim montecarlo --help)\n"
        "  montecarlo-merge  join shard files of montecarlo --shard I/K\n"
        "  hil      play the plant over CAN for a drive (docs/can.md)\n"
        "  busload  CAN bus load of HIL and telemetry at 1 kHz\n"
        "  equiv    fixed vs float over the 13 rows: closed-loop metrics and a\n"
        "           lockstep per-tick |u_fixed - u_float| (exit 1 if a limit fails)\n"
        "  help     this text\n"
        "\n"
        "run options:\n"
        "  --delta D            inertia ratio J_a/J, > 0; a fraction like 1/20 works (1)\n"
        "  --vary design|payload  design: J_a = delta*J, real plant nominal (the\n"
        "                       paper's experiment, default); payload: J_a = J and the\n"
        "                       real inertia is J/delta\n"
        "  --controller paper|robust|pid  control law: paper = eqs. 10-11 of the paper;\n"
        "                       robust = tracking SMC + disturbance observer + inertia\n"
        "                       adaptation; pid = cascade PID baseline (paper)\n"
        "  --arith float|fixed  controller arithmetic: float32 path (mc_*) or the\n"
        "                       integer path (mcq_*, docs/fixed_point.md; paper\n"
        "                       controller only) (float)\n"
        "  --trajectory move|sine|multi  move: quintic 0 -> amplitude in --move-time s,\n"
        "                       then hold; sine: amplitude*(1-cos(2 pi t/P))/2 with\n"
        "                       period P = --move-time; multi: four moves commanded\n"
        "                       at 0, 2, 4.5, 5.5 s to 1, -0.5, 0.25, 0 x amplitude\n"
        "                       lasting 1, 1.5, 0.6, 0.4 x --move-time (move)\n"
        "  --amplitude RAD      Theta, the reference amplitude (1)\n"
        "  --move-time S        move duration or sine period (1, or 2 for sine)\n"
        "  --duration S         length of the run (8)\n"
        "  --noise-counts RMS   Gaussian encoder noise in counts RMS (0)\n"
        "  --fault KIND@T[:ARG] inject a fault at T s (repeatable, docs/safety.md):\n"
        "                       enc_stuck, enc_jump:COUNTS, enc_noise:RMS (100 ms),\n"
        "                       supply_sag:VOLTS, amp_fault, payload:FACTOR,\n"
        "                       host_silence (command timeout 100 ms); the can_*\n"
        "                       kinds are for hil. JSON gains faults, fault_tick,\n"
        "                       detect_tick, max_abs_theta_rad, nonfinite\n"
        "  --noise-seed N       seed of the noise generator (1)\n"
        "  --counts-per-rev N   encoder resolution, counts per output turn (90000)\n"
        "  --substeps N         plant integration sub-steps per 1 ms (1; exact anyway)\n"
        "  --plant-j-scale F, --plant-v-scale F, --plant-xi-scale F, --plant-k-scale F\n"
        "                       real plant J, v, xi, k = F x the paper's value (1); the\n"
        "                       controller's design model stays nominal\n"
        "  --plant-model ideal|realistic  the plant terms below at their documented\n"
        "                       values (realistic: lag 0.2 ms, delay 1 tick, breakaway\n"
        "                       1.3 x xi with a 0.1 rad/s Stribeck velocity, Harmonic\n"
        "                       Drive size-8 compliance and hysteresis); each option\n"
        "                       below overrides its term (ideal: all off, exact plant)\n"
        "  --plant-amp-tau S    servo-amplifier current-loop lag, first order, 0..0.01 s\n"
        "  --plant-delay-ticks N  measurement-to-output delay, 0..10 ticks\n"
        "  --plant-breakaway F  static friction F x xi, 1..5 (1 = Coulomb only), with a\n"
        "  --plant-stribeck W   Stribeck velocity W rad/s (output side), 1e-4..100\n"
        "  --plant-stiffness-scale F  gear compliance between the motor-side encoder and\n"
        "                       the load: F x the size-8 stiffness K1..K3 (0 = rigid,\n"
        "                       else 0.01..100); a payload above the actuator's own\n"
        "                       inertia sits behind it\n"
        "  --plant-hysteresis-scale F  F x the catalogue hysteresis loss, 0..100\n"
        "  --gear-stiffness K   the drive's configured gear stiffness, N·m/rad output\n"
        "                       side (robust mode: > 0 damps the load mode from any\n"
        "                       payload, docs/robust_control.md §8; 0 = rigid);\n"
        "                       default: the size-8 catalogue 440 if the simulated gear\n"
        "                       is compliant, else 0\n"
        "  --param NAME=VALUE   a drive parameter as PARAM_SET sets it over CAN\n"
        "                       (docs/can.md; repeatable): j_a, lambda, rho, gamma,\n"
        "                       u_limit, vel_tau; j_a overrides --delta\n"
        "  --unchecked          run a set the drive would refuse: by default the\n"
        "                       controller configuration must pass the drive's\n"
        "                       combination rules and a move its MOVE check (one-line\n"
        "                       refusal naming the rule; docs/can.md \"Parameter\n"
        "                       ranges\"); the paper's --vary design rows >= 10 need it\n"
        "  --csv FILE           write the time series t_s,theta_ref_rad,theta_rad,\n"
        "                       theta_meas_rad,omega_est_rad_s,u_v,s\n"
        "  --json               print the result as one JSON object on stdout\n"
        "\n"
        "sweep options: --vary, --controller, --arith, --noise-counts, --noise-seed,\n"
        "  --duration, --plant-model, the --plant-* terms and --unchecked as for run\n"
        "  (every row is checked before any runs), and\n"
        "  --json FILE          write {\"runs\": [...]} with every row\n"
        "  --csv-dir DIR        write one time-series CSV per row into DIR\n"
        "\n"
        "plant options:\n"
        "  --input IN.csv       header t_s,u_v; each row's voltage holds from its time\n"
        "                       to the next row's; the last row ends the run\n"
        "  --output OUT.csv     header t_s,theta_rad,omega_rad_s: true state at each\n"
        "                       input row's time\n"
        "  --payload-ratio R    real inertia = R * J (1)\n"
        "\n"
        "equiv options: --vary design|payload|both (both), --trajectory, --duration,\n"
        "  --noise-counts, --noise-seed as for run. Limits per row: same stable\n"
        "  outcome, |dE%| <= 0.05, |d final| <= 1 count, |du| <= 2 DAC LSB on >= 99.9 % of ticks (both ways:\n"
        "  float driving the plant with fixed in lockstep, and fixed driving).\n"
        "\n"
        "bench options:\n"
        "  --duration S         simulated seconds of the long run (2000)\n"
        "\n"
        "JSON fields of a run (scored against the COMMANDED trajectory theta*, which\n"
        "does not stop when the drive faults): controller, arith, delta, vary,\n"
        "trajectory, max_error_pct (100 max|theta*-theta|/Theta, true load angle),\n"
        "final_error_counts (mean |theta*-theta_meas| over the last 100 ms, counts),\n"
        "stable (bounded and settled and no fault), u_max_abs_v, chatter_rms_v (RMS of\n"
        "u minus its centred 21 ms moving average), bounded (finite, |theta| <= 10\n"
        "Theta + 1 rad), settled (move: max|theta*-theta| over the last 100 ms <=\n"
        "max(10 counts, 0.5 % of Theta); sine: the error does not grow period to\n"
        "period), fault (the supervisor fault that stopped the move, or null),\n"
        "u_req_max_v (peak (J n a* + v n w* + xi sign w*)/k on the real plant),\n"
        "feasible (u_req_max_v <= 8 V), plant_model (and plant_terms if any is on).\n"
        "\n"
        "Exit status: 0 success, 1 runtime failure (I/O), 2 bad usage or input.\n",
        f);
    hil_usage(f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        host_sim_usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        host_sim_usage(stdout);
        return 0;
    }
    static const struct {
        const char *name;
        int (*fn)(int argc, char **argv);
    } commands[] = {
        {"run", cmd_run_main},      {"sweep", cmd_sweep_main}, {"plant", cmd_plant_main},
        {"bench", cmd_bench_main},      {"montecarlo", montecarlo_main}, {"hil", hil_main},
        {"montecarlo-merge", montecarlo_merge_main},
        {"busload", busload_main}, {"equiv", equiv_main},
    };
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i) {
        if (strcmp(cmd, commands[i].name) == 0) {
            return commands[i].fn(argc - 2, argv + 2);
        }
    }
    cli_error("unknown command '%s' (commands: run, sweep, plant, bench, montecarlo, "
              "montecarlo-merge, hil, busload, equiv, help)",
              cmd);
    return 2;
}
