/* SPDX-License-Identifier: MIT */
/*
 * mc_config_schema.h - the one table of the drive's configuration.
 *
 * Every parameter is one row. From this table come the float record
 * (mc_config_t), the fixed-point record (mcq_config_t), both defaults, the
 * range validation of both, the float-to-fixed conversion, the CAN
 * parameter ids and table (mc_can_param_t, mc_can_param_info) and the
 * parameter table of docs/can.md (checked by the test config.schema).
 * Adding a parameter is one row here plus the code that uses it.
 *
 * Values are written once, in the fixed record's unit (the unit is in the
 * fixed field's name): the float value is fixed / scale, which for these
 * integers and powers of ten is the correctly rounded decimal value, the
 * same float the literal "6.87e-5f" gives. Ranges are the one range a
 * value is accepted in, on every path: config validation, the fixed-point
 * formats (docs/fixed_point.md "Ranges") and a CAN PARAM_SET. Every value
 * in range builds a drive (tested at the corners by config.schema), so the
 * boundary is the only place a value is checked.
 *
 *   X (kind, float field, fixed field, scale, default, min, max, live, unit, doc)
 *   XC(... the same ..., CAN id, CAN symbol, CAN name): also a CAN parameter
 *
 * A row macro that does not read the CAN columns takes the columns after
 * the last one it reads as "..." and serves for both: MC_CONFIG_TABLE(M, M)
 * (every row has 10 or 13 columns, so "..." is never empty).
 *
 * kind  REAL  float / uint32_t fixed = round(float * scale)
 *       SREAL float / int32_t, signed
 *       UINT  uint32_t in both records (scale 1, whole numbers)
 *       CTRL, TRAJ  the enums mc_ctrl_mode_t / mc_traj_kind_t (scale 1)
 * live  1: may change over CAN while the drive is enabled (docs/can.md).
 *
 * Ranges are what the drive can use at 1 ms on the RH-8D (docs/can.md
 * "Parameter ranges" gives each reason: j_a J/20 .. 20 J (the paper's
 * design rows), lambda 10 .. 500,
 * rho >= 1.6 x the breakaway voltage xi/k, gamma for a hold band <= 1 mrad,
 * u_limit >= the stale-encoder threshold 1.5 V, v <= 20 x nominal, xi below
 * what 10 V can beat with margin); what is checked together is
 * mc_config_check_combination (mc_config.h). CAN ids 10 (v) and 11 (xi)
 * were added for tools/identify.py --apply (issue 13); their rows stay in
 * the design-model block, their ids at the end.
 *
 * Robust-mode rows (rob_*) belong to the robust controller (mc_rsmc.h);
 * renaming or adding one is a one-line change here.
 */
#ifndef MC_CONFIG_SCHEMA_H
#define MC_CONFIG_SCHEMA_H

#include <stdint.h>

/* MISRA-DEV-13: X-macro table (Dir 4.9, rules 20.7, 20.10); see docs/static_analysis.md. */
/* clang-format off */
#define MC_CONFIG_TABLE(X, XC) \
    /* Design model of eq. (2) (paper Sec. 5, RH-8D-6006). */ \
    XC(REAL, design_j_kg_m2, design_j_nkgm2, 1000000000u, 68700u, 3000u, 1500000u, 0, \
       "kg·m²", "J_a, the inertia the controller assumes", 0, J_A, "j_a") \
    X(REAL, k_nm_per_v, k_unm_per_v, 1000000u, 210000u, 1u, 100000000u, 0, \
      "N·m/V", "k, electromechanical constant") \
    XC(REAL, v_nm_s, v_nnms, 1000000000u, 1041000u, 1u, 20000000u, 0, \
       "N·m·s", "v, viscous friction of the design model", 10, V, "v") \
    X(REAL, gear_ratio, gear_ratio_milli, 1000u, 50000u, 1000u, 1000000u, 0, \
      "–", "n, gear ratio") \
    XC(REAL, xi_nm, xi_unm, 1000000u, 119000u, 0u, 1400000u, 0, \
       "N·m", "xi, Coulomb friction of the design model", 11, XI, "xi") \
    /* Sliding-mode tuning, paper mode (eqs. 6-11; README "Parameters and why"). */ \
    XC(REAL, lambda_rad_s, lambda_mrad_s, 1000u, 30000u, 10000u, 500000u, 1, \
       "rad/s", "sliding pole: s = 0 gives e' = -lambda e", 1, LAMBDA, "lambda") \
    XC(REAL, rho_v, rho_mv, 1000u, 2500u, 900u, 10000u, 1, \
       "V", "switching gain of eq. (11)", 2, RHO, "rho") \
    XC(REAL, gamma_rad_s, gamma_urad_s, 1000000u, 20000u, 6000u, 8000000u, 1, \
       "rad/s", "boundary term of eq. (11)", 3, GAMMA, "gamma") \
    /* Velocity estimator: backward difference + first-order low-pass. */ \
    XC(REAL, vel_tau_s, vel_tau_us, 1000000u, 2000u, 0u, 100000u, 0, \
       "s", "velocity low-pass time constant, 0 = raw difference", 5, VEL_TAU, "vel_tau") \
    /* Reference trajectory generated in the firmware at 1 ms. */ \
    X(TRAJ, traj_kind, traj_kind, 1u, MC_TRAJ_MOVE, MC_TRAJ_MOVE, MC_TRAJ_HOLD, 0, \
      "–", "0 move, 1 sine, 2 hold") \
    X(SREAL, traj_amplitude_rad, traj_amplitude_urad, 1000000u, 1000000, -1000000000, 1000000000, 0, \
      "rad", "Theta, the move or sine amplitude") \
    X(REAL, traj_duration_s, traj_duration_ms, 1000u, 1000u, 1u, 3600000u, 0, \
      "s", "move duration, or sine period") \
    /* Encoder and output stage. */ \
    X(UINT, enc_counts_per_rev, enc_counts_per_rev, 1u, 90000u, 4u, 524288u, 0, \
      "counts", "encoder counts per output revolution") \
    XC(REAL, u_limit_v, u_limit_mv, 1000u, 10000u, 1500u, 10000u, 1, \
       "V", "clamp of the output magnitude before the DAC", 4, U_LIMIT, "u_limit") \
    X(REAL, fault_ramp_v_per_tick, fault_ramp_mv_per_tick, 1000u, 100u, 0u, 10000u, 0, \
      "V", "command-timeout ramp to 0 V, per tick (0: cut at once)") \
    X(CTRL, ctrl_mode, ctrl_mode, 1u, MC_CTRL_PAPER, MC_CTRL_PAPER, MC_CTRL_PID, 0, \
      "–", "0 paper, 1 robust, 2 pid") \
    /* Robust mode (mc_rsmc.h). */ \
    X(REAL, rob_lambda_rad_s, rob_lambda_mrad_s, 1000u, 40000u, 1u, 2000000u, 0, \
      "rad/s", "robust: sliding surface pole") \
    X(REAL, rob_k_rad_s, rob_k_mrad_s, 1000u, 40000u, 1u, 2000000u, 0, \
      "rad/s", "robust: reaching law s' = -K s") \
    X(REAL, rob_wo_rad_s, rob_wo_mrad_s, 1000u, 250000u, 1u, 500000u, 0, \
      "rad/s", "robust: observer bandwidth (wo T <= 0.5)") \
    X(REAL, rob_adapt_rate_1_s, rob_adapt_rate_milli_1_s, 1000u, 40000u, 0u, 1000000u, 0, \
      "1/s", "robust: estimator rate (normalised gradient)") \
    X(REAL, rob_adapt_u0_v, rob_adapt_u0_mv, 1000u, 100u, 1u, 100000u, 0, \
      "V", "robust: estimator normalisation floor") \
    X(REAL, rob_adapt_max_1_s, rob_adapt_max_milli_1_s, 1000u, 60000u, 0u, 1000000u, 0, \
      "1/s", "robust: |d ln J^/dt| limit") \
    X(REAL, rob_j0_ratio, rob_j0_ratio_ppm, 1000000u, 1000000u, 20000u, 50000000u, 0, \
      "–", "robust: J^(0) = ratio J_a") \
    X(REAL, rob_fric_eps_rad_s, rob_fric_eps_urad_s, 1000000u, 1u, 1u, 10000000u, 0, \
      "rad/s", "robust: friction smoothing floor (lambda x one count rules)") \
    X(REAL, rob_j_ref_kg_m2, rob_j_ref_nkgm2, 1000000000u, 68700u, 1u, 100000000u, 0, \
      "kg·m²", "robust: output filter engages above this J^") \
    X(REAL, rob_tau_per_j_s, rob_tau_per_j_us, 1000000u, 2000u, 0u, 1000000u, 0, \
      "s", "robust: output filter tau per (J^/J_ref - 1)") \
    X(REAL, rob_tau_max_s, rob_tau_max_us, 1000000u, 20000u, 0u, 1000000u, 0, \
      "s", "robust: output filter tau limit") \
    X(REAL, rob_gear_k_nm_rad, rob_gear_k_mnm_rad, 1000u, 0u, 0u, 100000000u, 0, \
      "N·m/rad", "robust: gear torsional stiffness, output side (0 = rigid; > 0: load-mode damping from any payload)") \
    /* PID baseline (mc_pid.h). */ \
    X(REAL, pid_pos_kp_1_s, pid_pos_kp_milli_1_s, 1000u, 30000u, 1u, 10000000u, 0, \
      "1/s", "pid: position loop gain") \
    X(REAL, pid_vel_bw_rad_s, pid_vel_bw_mrad_s, 1000u, 150000u, 1u, 1000000u, 0, \
      "rad/s", "pid: velocity loop bandwidth at J_a") \
    X(REAL, pid_vel_ti_s, pid_vel_ti_us, 1000000u, 27000u, 1000u, 100000000u, 0, \
      "s", "pid: velocity loop integral time") \
    /* CAN service (firmware/app/mc_app_can.h). */ \
    XC(UINT, tel_rate_hz, tel_rate_hz, 1u, 0u, 0u, 1000u, 1, \
       "Hz", "telemetry rate, 0 = off", 6, TEL_RATE, "tel_rate") \
    XC(UINT, node_id, node_id, 1u, 1u, 1u, 15u, 0, \
       "–", "CAN node id", 7, NODE_ID, "node_id") \
    XC(UINT, cmd_timeout_ms, cmd_timeout_ms, 1u, 500u, 0u, 60000u, 1, \
       "ms", "command timeout while enabled, 0 = off", 8, CMD_TIMEOUT, "cmd_timeout") \
    XC(REAL, pos_limit_rad, pos_limit_urad, 1000000u, 100000000u, 1000u, 2000000000u, 1, \
       "rad", "limit of a move or setpoint target magnitude", 9, POS_LIMIT, "pos_limit")
/* clang-format on */

/* The range tests of both records' integer fields (one definition each). */
static inline int mc_cfg_in_u32(uint32_t x, uint32_t lo, uint32_t hi)
{
    return ((x >= lo) && (x <= hi)) ? 1 : 0;
}
static inline int mc_cfg_in_i32(int32_t x, int32_t lo, int32_t hi)
{
    return ((x >= lo) && (x <= hi)) ? 1 : 0;
}

/* For expansions that only want the CAN rows: a plain row expands to nothing. */
#define MC_CFG_NO_ROW(k, f, q, s, d, lo, hi, live, unit, doc)

#endif /* MC_CONFIG_SCHEMA_H */
