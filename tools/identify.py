#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Identify J, v and xi of the RH-8D load-side model from a logged move.

Model (eq. (1) of the paper in the load-side form the plant uses):

    J theta'' + v theta' + (xi/n) sign(theta') = (k/n) u

with k and n known. Input: a CSV with a header naming at least the columns
t_s, theta_meas_rad and u_v (a host_sim --csv file, or a CAN telemetry log
exported with those column names; other columns are ignored). Only the
measured angle and the commanded voltage are used: what a real log has.

Method: every term is passed through the same linear filter, a Gaussian
kernel h of width --sigma-ms. Because convolution commutes with
differentiation, h * theta'' = h'' * theta and h * theta' = h' * theta, so the
filtered equation J (h''*theta) + v (h'*theta) + (xi/n) (h*sign) = (k/n)(h*u)
holds exactly (up to the kernel's sampling) with no derivative of the noisy
angle ever taken by differences. u is a zero-order hold held over the sample
after it is logged, so its filtered value at t_i uses the hold average
(u_{i-1} + u_i)/2. Friction is only sign(theta') while sliding; samples
whose kernel support (+/- 5 sigma) contains a slow or reversing stretch,
where the shaft may stick, are excluded. Then the three parameters are the
least-squares solution of the stacked equations.
"""
import argparse
import json
import sys

import numpy as np

J_NOMINAL = 6.87e-5  # kg m^2, the paper's Sec. 5 value


def load_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    if "theta_meas_rad" not in header and "theta_rad" in header:  # an mcdrive log
        header[header.index("theta_rad")] = "theta_meas_rad"
    need = ("t_s", "theta_meas_rad", "u_v")
    missing = [c for c in need if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)} "
                         f"(need {', '.join(need)})")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    cols = {name: data[:, header.index(name)] for name in need}
    return cols["t_s"], cols["theta_meas_rad"], cols["u_v"]


def gauss_kernels(sigma_s, dt):
    half = int(np.ceil(5.0 * sigma_s / dt))
    t = np.arange(-half, half + 1) * dt
    g = np.exp(-0.5 * (t / sigma_s) ** 2)
    g /= g.sum()
    # Derivatives of the normalised kernel: d/dt g = -t/s^2 g, d2 = (t^2/s^4 - 1/s^2) g.
    g1 = -t / sigma_s ** 2 * g
    g2 = (t ** 2 / sigma_s ** 4 - 1.0 / sigma_s ** 2) * g
    # The sampled, truncated kernels must differentiate polynomials exactly:
    # a residual sum of g2 would turn the angle's offset (radians, large) into
    # a false acceleration. So force sum g2 = 0, sum g2 t^2 = 2, sum g1 t = -1.
    g2 -= g * g2.sum()
    g2 *= 2.0 / np.sum(g2 * t ** 2)
    g1 *= -1.0 / np.sum(g1 * t)
    return g, g1, g2, half


def identify(t, theta, u, k, n, sigma_ms=20.0, min_speed_frac=0.05, u_sat=10.0, series=False,
             filled=None):
    """Least-squares J, v, xi; with series=True also the fitted equation's
    two sides over the samples used (for a plot), under "series". filled:
    a mask of samples that were not logged but interpolated (lost frames);
    a sample whose kernel support contains one is not used."""
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise ValueError("time column is not increasing")
    g, g1, g2, half = gauss_kernels(sigma_ms * 1e-3, dt)
    if len(t) <= 2 * half + 10:
        raise ValueError("log too short for the filter")
    # "valid" convolution: output j corresponds to sample j + half.
    th_d = np.convolve(theta, g1, mode="valid")
    th_dd = np.convolve(theta, g2, mode="valid")
    u_c = np.clip(u, -u_sat, u_sat)
    u_hold = np.concatenate(([u_c[0]], 0.5 * (u_c[:-1] + u_c[1:])))
    u_f = np.convolve(u_hold, g, mode="valid")
    # Sign of the velocity from the filtered velocity at every sample.
    w_all = np.convolve(theta, g1, mode="same")
    sgn = np.sign(w_all)
    s_f = np.convolve(sgn, g, mode="valid")
    # Keep samples whose whole kernel support slides in one direction, fast.
    thr = min_speed_frac * np.max(np.abs(w_all))
    fast = np.abs(w_all) > thr
    same = np.convolve((fast & (sgn > 0)).astype(float), np.ones(2 * half + 1), mode="valid")
    same_n = np.convolve((fast & (sgn < 0)).astype(float), np.ones(2 * half + 1), mode="valid")
    keep = (same == 2 * half + 1) | (same_n == 2 * half + 1)
    if filled is not None:
        holes = np.convolve(np.asarray(filled, dtype=float), np.ones(2 * half + 1), mode="valid")
        keep &= holes == 0
    # Edges of the log: the "same" velocity there sees zero padding.
    keep[:half] = False
    keep[-half:] = False
    if keep.sum() < 50:
        raise ValueError(f"only {int(keep.sum())} usable samples: the log needs moves "
                         "well above the speed threshold")
    a = np.column_stack((th_dd[keep], th_d[keep], s_f[keep] / n))
    b = (k / n) * u_f[keep]
    # Column scaling for a well-conditioned solve.
    scale = np.sqrt((a ** 2).mean(axis=0))
    x, *_ = np.linalg.lstsq(a / scale, b, rcond=None)
    x /= scale
    resid = b - a @ x
    # Standard errors as if the residuals were white (they are filtered, so
    # this understates them; it is a measure of how well the samples pin
    # each parameter: collinear columns, e.g. samples all near one speed,
    # leave v and xi confounded and their errors large).
    dof = max(int(keep.sum()) - 3, 1)
    cov = np.linalg.pinv(a.T @ a) * (float(resid @ resid) / dof)
    rel_se = np.sqrt(np.abs(np.diag(cov))) / np.maximum(np.abs(x), 1e-30)
    dirs = (int(np.sum(keep & (s_f > 0))), int(np.sum(keep & (s_f < 0))))
    out = {
        "j_kg_m2": float(x[0]), "v_nm_s": float(x[1]), "xi_nm": float(x[2]),
        "samples_used": int(keep.sum()), "samples_positive": dirs[0],
        "samples_negative": dirs[1], "residual_rms_nm": float(np.sqrt(np.mean(resid ** 2))),
        "dt_s": dt, "sigma_ms": sigma_ms,
        "rel_se": {"j": float(rel_se[0]), "v": float(rel_se[1]), "xi": float(rel_se[2])},
    }
    if series:
        out["series"] = {"t": t[half:len(t) - half][keep], "b": b, "fit": a @ x}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", help="log with columns t_s, theta_meas_rad, u_v")
    ap.add_argument("--k", type=float, default=0.21, help="k, N m/V (0.21)")
    ap.add_argument("--n", type=float, default=50.0, help="gear ratio n (50)")
    ap.add_argument("--u-sat", type=float, default=10.0, help="amplifier limit, V (10)")
    ap.add_argument("--sigma-ms", type=float, default=20.0,
                    help="Gaussian filter width, ms (20)")
    ap.add_argument("--min-speed-frac", type=float, default=0.05,
                    help="exclude speeds below this fraction of the peak (0.05)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    try:
        t, theta, u = load_csv(args.csv)
        r = identify(t, theta, u, args.k, args.n, args.sigma_ms, args.min_speed_frac,
                     args.u_sat)
    except (OSError, ValueError) as e:
        print(f"identify: error: {e}", file=sys.stderr)
        return 2
    if min(r["samples_positive"], r["samples_negative"]) == 0:
        print("identify: warning: the log moves in one direction only; xi and v are "
              "poorly separated", file=sys.stderr)
    r["suggested_j_a_kg_m2"] = r["j_kg_m2"]
    r["suggested_delta"] = r["j_kg_m2"] / J_NOMINAL
    if args.json:
        print(json.dumps(r))
    else:
        print(f"J  = {r['j_kg_m2']:.5g} kg m^2  ({r['j_kg_m2'] / J_NOMINAL:.4g} x nominal)")
        print(f"v  = {r['v_nm_s']:.5g} N m s")
        print(f"xi = {r['xi_nm']:.5g} N m")
        se = r["rel_se"]
        print(f"standard errors (white-residual, relative): J {100 * se['j']:.3f} %, "
              f"v {100 * se['v']:.3f} %, xi {100 * se['xi']:.3f} %")
        print(f"samples used {r['samples_used']} (+{r['samples_positive']} / "
              f"-{r['samples_negative']}), residual RMS {r['residual_rms_nm']:.3g} N m")
        print(f"suggested J_a = {r['j_kg_m2']:.5g} kg m^2 "
              f"(host_sim: --delta {r['suggested_delta']:.4g} with the same plant)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
