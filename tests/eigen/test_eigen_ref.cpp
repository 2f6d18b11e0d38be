// SPDX-License-Identifier: MIT
// Reference tests in double precision with Eigen. Usage:
//   test_eigen_ref surface|plant|controller
// Each part prints what it measured and exits non-zero on a violated bound.
#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

extern "C" {
#include "mc_config.h"
#include "mc_smc.h"
#include "mcq_config.h"
#include "mcq_smc.h"
#include "rh8d_plant.h"
}

namespace {

int g_failures = 0;

void check(bool ok, const char *what, double got, double bound)
{
    if (!ok) {
        std::printf("FAIL: %s: %.6g (bound %.6g)\n", what, got, bound);
        ++g_failures;
    }
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kLsb = 20.0 / 65536.0;

// ---------------------------------------------------------------- surface
// Eq. (5): an orthogonal T_r from the QR decomposition of B, such that
// T_r B = [0; B2]; the reduced system (A11, A12); M by pole placement on
// (8); S = S2 [M 1] T_r, normalised like the firmware (second entry 1).
struct Design {
    double s1, s2, k_eq, pole;
};

Design design_general(double a, double b, double lambda)
{
    Eigen::Matrix2d A;
    A << 0.0, 1.0, 0.0, -a;
    Eigen::Vector2d B(0.0, b);
    Eigen::HouseholderQR<Eigen::Matrix<double, 2, 1>> qr(B);
    const Eigen::Matrix2d Q = qr.householderQ();
    Eigen::Matrix2d P;
    P << 0.0, 1.0, 1.0, 0.0; // QR puts the range of B first; eq. (5) last
    const Eigen::Matrix2d Tr = P * Q.transpose();
    const Eigen::Vector2d TB = Tr * B;
    const Eigen::Matrix2d Ab = Tr * A * Tr.transpose();
    check((Tr * Tr.transpose() - Eigen::Matrix2d::Identity()).norm() < 1e-14,
          "T_r orthogonal", (Tr * Tr.transpose() - Eigen::Matrix2d::Identity()).norm(), 1e-14);
    check(std::fabs(TB(0)) < 1e-12 * std::fabs(b), "T_r B = [0; B2]", TB(0), 0.0);
    const double A11 = Ab(0, 0), A12 = Ab(0, 1);
    // Pole placement on the 1x1 reduced system: A11 - A12 M = -lambda.
    const double M = (A11 + lambda) / A12;
    Eigen::Matrix<double, 1, 1> red;
    red(0, 0) = A11 - A12 * M;
    const auto ev = red.eigenvalues();
    Eigen::RowVector2d Sz(M, 1.0);            // S2 = 1 in z coordinates
    Eigen::RowVector2d S = Sz * Tr;           // s = S x, x = T_r^T z
    S /= S(1);                                // firmware normalisation s2 = 1
    const double SB = S * B;
    const Eigen::RowVector2d Keq = -(1.0 / SB) * S * A;
    check(std::fabs(Keq(0)) < 1e-12 * (std::fabs(Keq(1)) + 1.0), "-(SB)^-1 S A first entry 0",
          Keq(0), 0.0);
    check(SB > 0.0, "S B > 0 (reaching condition sign)", SB, 0.0);
    return {S(0), S(1), Keq(1), ev(0).real()};
}

int part_surface()
{
    const double deltas[] = {1.0 / 20, 1.0 / 3, 1.0, 3.0, 20.0};
    const double lambdas[] = {10.0, 30.0, 200.0}; // within the schema's 10 .. 500 rad/s
    double worst_rel = 0.0, worst_pole = 0.0, worst_q = 0.0;
    for (double d : deltas) {
        for (double lam : lambdas) {
            mc_config_t cfg;
            mc_config_default(&cfg);
            cfg.design_j_kg_m2 = static_cast<float>(d * 6.87e-5);
            cfg.lambda_rad_s = static_cast<float>(lam);
            mc_smc_t smc;
            if (mc_smc_init(&smc, &cfg) != MC_OK) {
                check(false, "mc_smc_init", 0, 0);
                continue;
            }
            // The design from the very (float) configuration values.
            const double J = cfg.design_j_kg_m2, k = cfg.k_nm_per_v, v = cfg.v_nm_s,
                         n = cfg.gear_ratio;
            const double a = v / J, b = k / (J * n);
            const Design g = design_general(a, b, lam);
            const double rel_s1 = std::fabs(smc.s1_rad_s - g.s1) / std::fabs(g.s1);
            const double rel_s2 = std::fabs(smc.s2 - g.s2);
            const double rel_k = std::fabs(smc.k_eq_v_s_rad - g.k_eq) / std::fabs(g.k_eq);
            const double rel_m = std::fabs(smc.m_rad_s - lam) / lam;
            worst_rel = std::max({worst_rel, rel_s1, rel_s2, rel_k, rel_m});
            worst_pole = std::max(worst_pole, std::fabs(g.pole + lam) / lam);
            // Float precision: a few roundings of 2^-24 each.
            check(rel_s1 <= 4.8e-7 && rel_s2 <= 4.8e-7 && rel_k <= 4.8e-7 && rel_m <= 4.8e-7,
                  "float gains = general design", std::max({rel_s1, rel_s2, rel_k}), 4.8e-7);
            check(std::fabs(g.pole + lam) <= 1e-12 * lam, "eig(A11 - A12 M) = -lambda",
                  g.pole, -lam);

            // The fixed path's integer gains, from the scaled configuration.
            mcq_config_t qc;
            mcq_config_default(&qc);
            qc.design_j_nkgm2 = static_cast<uint32_t>(std::llround(d * 68700.0));
            qc.lambda_mrad_s = static_cast<uint32_t>(std::llround(lam * 1000.0));
            mcq_smc_t q;
            if (mcq_smc_init(&q, &qc) != MC_OK) {
                check(false, "mcq_smc_init", 0, 0);
                continue;
            }
            // The design from the exact decimal values the integers encode.
            const double Jq = qc.design_j_nkgm2 * 1e-9, kq = qc.k_unm_per_v * 1e-6,
                         vq = qc.v_nnms * 1e-9, nq = qc.gear_ratio_milli * 1e-3;
            const Design gq = design_general(vq / Jq, kq / (Jq * nq), lam);
            // k_eq in 1e-9 V s/rad is exactly rounded: 0.5e-9 V s/rad.
            const double dk = std::fabs(q.k_eq_nv_s_rad * 1e-9 - gq.k_eq);
            const double bk = 0.5e-9 + 1e-13 * std::fabs(gq.k_eq);
            worst_q = std::max(worst_q, dk / std::fabs(gq.k_eq));
            check(dk <= bk, "fixed k_eq = general design", dk, bk);
            check(std::fabs(q.lambda_q20 / 1048576.0 - gq.s1) <= 0.5 / 1048576.0,
                  "fixed lambda = S1", q.lambda_q20 / 1048576.0, gq.s1);
        }
    }
    std::printf("surface: 15 designs; float gains vs general design: max rel. error %.3g; "
                "pole error %.3g; fixed k_eq max rel. error %.3g\n",
                worst_rel, worst_pole, worst_q);
    return g_failures == 0 ? 0 : 1;
}

// ------------------------------------------------------------------ plant
// With Coulomb friction xi (the paper's plant): w' = bu - a w - mu sgn(w),
// mu = xi/(J n), and stiction at w = 0 while |bu| <= mu. Between velocity
// reversals the motion is linear with the constant acceleration
// c = bu - mu dir, so each piece is exp(F t) of the augmented state
// (theta, w, 1), F = [[0 1 0]; [0 -a c]; [0 0 0]]; a reversal inside a
// step is located by bisection on w(t) of that exponential. Independent of
// the plant's closed form (expm1/log1p), same physics.
struct FricRef {
    double a, mu;
    double th = 0.0, w = 0.0;
    Eigen::Vector3d at(double c, double t) const
    {
        Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
        F(0, 1) = 1.0;
        F(1, 1) = -a;
        F(1, 2) = c;
        return (F * t).exp() * Eigen::Vector3d(th, w, 1.0);
    }
    void step(double bu, double h)
    {
        double left = h;
        for (int seg = 0; seg < 3 && left > 0.0; ++seg) {
            double dir = (w > 0.0) ? 1.0 : ((w < 0.0) ? -1.0 : 0.0);
            if (dir == 0.0) {
                if (std::fabs(bu) <= mu) {
                    return; // stuck
                }
                dir = (bu > 0.0) ? 1.0 : -1.0;
            }
            const double c = bu - mu * dir;
            const Eigen::Vector3d z = at(c, left);
            if (z(1) * dir >= 0.0) {
                th = z(0);
                w = z(1);
                return;
            }
            double lo = 0.0, hi = left; // w(lo) has sign dir, w(hi) not
            for (int i = 0; i < 80; ++i) {
                const double mid = 0.5 * (lo + hi);
                (at(c, mid)(1) * dir > 0.0 ? lo : hi) = mid;
            }
            th = at(c, hi)(0);
            w = 0.0;
            left -= hi;
        }
    }
};

int part_plant_friction()
{
    double worst_th = 0.0, worst_w = 0.0;
    int reversals = 0, stuck_ticks = 0;
    for (double ratio : {1.0, 1.0 / 20.0, 20.0}) {
        plant_params_t p;
        plant_params_default(&p);
        p.j_kg_m2 *= ratio;
        plant_t pl;
        if (plant_init(&pl, &p) != 0) {
            check(false, "plant_init", 0, 0);
            continue;
        }
        const double jn = p.j_kg_m2 * p.gear_ratio;
        FricRef ref{p.v_nm_s / p.j_kg_m2, p.xi_nm / jn};
        const double T = 1e-3;
        // 5 s: a slow sine with a square wave (reversals inside steps), a
        // stretch below the breakaway voltage (0.57 V: stiction), steps.
        for (int k = 0; k < 5000; ++k) {
            const double t = k * T;
            double u = (k >= 3000 && k < 3600)
                           ? 0.4 * std::sin(2.0 * kPi * 2.0 * t)
                           : 6.0 * std::sin(2.0 * kPi * 0.4 * t) +
                                 (std::sin(2.0 * kPi * 3.0 * t) >= 0.0 ? 2.5 : -2.5) +
                                 (k >= 2000 && k < 2400 ? -1.2 : 0.0);
            const double w0 = ref.w;
            plant_step(&pl, u, T);
            ref.step(p.k_nm_per_v * u / jn, T);
            reversals += (w0 * ref.w < 0.0) || (w0 != 0.0 && ref.w == 0.0);
            stuck_ticks += (w0 == 0.0 && ref.w == 0.0);
            worst_th = std::max(worst_th, std::fabs(pl.theta_rad - ref.th));
            worst_w = std::max(worst_w, std::fabs(pl.omega_rad_s - ref.w));
        }
    }
    std::printf("plant: xi = %.3g N m, same profile + stiction stretch, J x {1, 1/20, 20}: "
                "%d stops, %d stuck ticks; max |theta - ref| = %.3g rad, "
                "max |omega - ref| = %.3g rad/s\n",
                0.119, reversals, stuck_ticks, worst_th, worst_w);
    // The profile must exercise what friction adds: stops and sticking.
    check(reversals >= 15, "velocity stops in the profile", reversals, 15);
    check(stuck_ticks >= 100, "stuck ticks in the profile", stuck_ticks, 100);
    check(worst_th <= 1e-9, "plant theta vs friction reference", worst_th, 1e-9);
    check(worst_w <= 1e-9, "plant omega vs friction reference", worst_w, 1e-9);
    return g_failures == 0 ? 0 : 1;
}

// Friction-free linear model x' = A x + B u under ZOH: [Ad Bd] from the
// exponential of the augmented matrix [[A B]; [0 0]] T.
int part_plant()
{
    double worst_th = 0.0, worst_w = 0.0;
    for (double ratio : {1.0, 1.0 / 20.0, 20.0}) {
        plant_params_t p;
        plant_params_default(&p);
        p.xi_nm = 0.0;
        p.j_kg_m2 *= ratio;
        plant_t pl;
        if (plant_init(&pl, &p) != 0) {
            check(false, "plant_init", 0, 0);
            continue;
        }
        const double a = p.v_nm_s / p.j_kg_m2, b = p.k_nm_per_v / (p.j_kg_m2 * p.gear_ratio);
        const double T = 1e-3;
        Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
        F(0, 1) = 1.0;
        F(1, 1) = -a;
        F(1, 2) = b;
        const Eigen::Matrix3d E = (F * T).exp();
        const Eigen::Matrix2d Ad = E.topLeftCorner<2, 2>();
        const Eigen::Vector2d Bd = E.topRightCorner<2, 1>();
        Eigen::Vector2d x(0.0, 0.0);
        // 5 s: a slow sine, a fast square wave and steps, all within +/-10 V
        // (the plant's saturation is not part of the linear model).
        for (int k = 0; k < 5000; ++k) {
            const double t = k * T;
            double u = 6.0 * std::sin(2.0 * kPi * 0.4 * t) +
                       (std::sin(2.0 * kPi * 3.0 * t) >= 0.0 ? 2.5 : -2.5) +
                       (k >= 2000 && k < 3000 ? -1.2 : 0.0);
            plant_step(&pl, u, T);
            x = Ad * x + Bd * u;
            worst_th = std::max(worst_th, std::fabs(pl.theta_rad - x(0)));
            worst_w = std::max(worst_w, std::fabs(pl.omega_rad_s - x(1)));
        }
    }
    std::printf("plant: xi = 0, 5 s profile, J x {1, 1/20, 20}: max |theta - expm| = %.3g rad, "
                "max |omega - expm| = %.3g rad/s\n",
                worst_th, worst_w);
    check(worst_th <= 1e-9, "plant theta vs matrix exponential", worst_th, 1e-9);
    check(worst_w <= 1e-9, "plant omega vs matrix exponential", worst_w, 1e-9);
    return part_plant_friction();
}

// ------------------------------------------------------------- controller
// Both paths against s = lambda (theta - theta*) + (omega - omega*),
// u = k_eq omega - rho s / (|s| + gamma) in double, on inputs that both
// paths represent: theta in whole counts, theta* in Q16 counts, velocities
// in Q8 counts/s. Budgets as documented in mc_smc.h and mcq_smc.h.
int part_controller()
{
    mc_config_t cfg;
    mc_config_default(&cfg);
    mcq_config_t qc;
    mcq_config_default(&qc);
    mc_smc_t f;
    mcq_smc_t q;
    if (mc_smc_init(&f, &cfg) != MC_OK || mcq_smc_init(&q, &qc) != MC_OK) {
        check(false, "init", 0, 0);
        return 1;
    }
    const double cpr = qc.enc_counts_per_rev, rpc = 2.0 * kPi / cpr;
    const double lam = 30.0, rho = 2.5, gamma = 0.02;
    const double keq = 50.0 * (1.041e-3 - lam * 6.87e-5) / 0.21;
    const double eps = std::ldexp(1.0, -24);

    const double refs_rad[] = {0.0, 1.0, -3.7, 25.0, 100.0, -10000.0};
    const double errs_rad[] = {0.0, 7e-5, -2e-4, 1e-3, -6e-3, 3e-2, 0.3, -1.5};
    const double ws[] = {0.0, 0.01, -0.07, 0.4, -1.9, 8.0, -40.0};
    const double wrs[] = {0.0, 0.5, -1.875};
    double worst_q_lsb = 0.0, worst_f_lsb = 0.0, worst_q_ratio = 0.0, worst_f_ratio = 0.0;
    int cases = 0;
    for (double r0 : refs_rad) {
        for (double e0 : errs_rad) {
            for (double w0 : ws) {
                for (double wr0 : wrs) {
                    for (int nudge = -2; nudge <= 2; ++nudge) {
                        // theta* in Q16 counts; theta in whole counts; the
                        // nudge walks omega through s = 0, where du/ds peaks.
                        const int64_t ref_q16 = std::llround(r0 / rpc * 65536.0 + 12345.0);
                        const int32_t meas = static_cast<int32_t>(
                            std::llround((r0 + e0) / rpc));
                        const int32_t wr_q8 = static_cast<int32_t>(std::llround(wr0 / rpc * 256.0));
                        const double e_rad = (meas - ref_q16 / 65536.0) * rpc;
                        double w_target = w0;
                        if (nudge != 0) { // land s near 0: omega = omega* - lambda e + tiny
                            w_target = wr0 - lam * e_rad + nudge * 0.003 * gamma;
                        }
                        const int32_t w_q8 =
                            static_cast<int32_t>(std::llround(w_target / rpc * 256.0));
                        const double th = meas * rpc, thr = ref_q16 / 65536.0 * rpc;
                        const double w = w_q8 / 256.0 * rpc, wr = wr_q8 / 256.0 * rpc;
                        const double s = lam * (th - thr) + (w - wr);
                        const double u = keq * w - rho * s / (std::fabs(s) + gamma);

                        // Fixed.
                        mcq_ctrl_in_t qi;
                        qi.theta_ref_q16 = ref_q16;
                        qi.omega_ref_q8 = wr_q8;
                        qi.theta_meas_counts = meas;
                        qi.omega_est_q8 = w_q8;
                        const mcq_ctrl_out_t qo = mcq_smc_step(&q, &qi);
                        const double uq = qo.u_q24 / 16777216.0;
                        // mcq_smc.h: 0.01 LSB + (rho/gamma) * s rounding
                        // (2^-16 counts/s; lambda is exact in Q20 here).
                        const double bq = 0.01 * kLsb + rho / gamma * (std::ldexp(1.0, -16) * rpc);
                        const double dq = std::fabs(uq - u);
                        if (std::fabs(u) < 128.0) {
                            worst_q_lsb = std::max(worst_q_lsb, dq / kLsb);
                            worst_q_ratio = std::max(worst_q_ratio, dq / bq);
                            check(dq <= bq, "fixed u vs double", dq / kLsb, bq / kLsb);
                        }

                        // Float, from the float images of the same inputs.
                        mc_ctrl_in_t fi;
                        fi.theta_ref_rad = static_cast<float>(thr);
                        fi.omega_ref_rad_s = static_cast<float>(wr);
                        fi.alpha_ref_rad_s2 = 0.0f;
                        fi.theta_meas_rad = static_cast<float>(th);
                        fi.omega_est_rad_s = static_cast<float>(w);
                        const mc_ctrl_out_t fo = mc_smc_step(&f, &fi);
                        const double ef = std::fabs(th - thr), def = std::fabs(w - wr);
                        // mc_smc.h budget.
                        const double ds = eps * (lam * (std::fabs(th) + std::fabs(thr) + 2.0 * ef) +
                                                 std::fabs(w) + std::fabs(wr) + def +
                                                 std::fabs(s));
                        const double bf = rho / gamma * ds +
                                          eps * (3.0 * rho + 5.0 * std::fabs(keq * w) +
                                                 std::fabs(u));
                        const double df = std::fabs(static_cast<double>(fo.u_v) - u);
                        worst_f_lsb = std::max(worst_f_lsb, df / kLsb);
                        worst_f_ratio = std::max(worst_f_ratio, df / bf);
                        check(df <= bf, "float u vs double", df / kLsb, bf / kLsb);
                        ++cases;
                    }
                }
            }
        }
    }
    std::printf("controller: %d states (|theta*| to 1e4 rad, |e| to 1.5 rad, |omega| to 40 rad/s, "
                "s through 0): fixed max |du| %.4f LSB (%.2f of its budget), float max |du| "
                "%.3f LSB (%.2f of its budget)\n",
                cases, worst_q_lsb, worst_q_ratio, worst_f_lsb, worst_f_ratio);
    return g_failures == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: test_eigen_ref surface|plant|controller\n");
        return 2;
    }
    if (std::strcmp(argv[1], "surface") == 0) {
        return part_surface();
    }
    if (std::strcmp(argv[1], "plant") == 0) {
        return part_plant();
    }
    if (std::strcmp(argv[1], "controller") == 0) {
        return part_controller();
    }
    std::fprintf(stderr, "unknown part '%s'\n", argv[1]);
    return 2;
}
