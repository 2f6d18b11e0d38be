/* SPDX-License-Identifier: MIT */
/*
 * mc_status.h - status codes shared by the portable control core.
 *
 * Outside input (configuration, commands) is validated and rejected with a
 * specific negative code; MC_OK is zero so "if (st != MC_OK)" reads naturally.
 */
#ifndef MC_STATUS_H
#define MC_STATUS_H

/* The core's non-finite checks (isfinite, and the x - x tests of the tick:
 * mc_supchk.c, mc_rsmc.c) need IEEE infinities and NaNs; -ffast-math or
 * -ffinite-math-only lets the compiler fold them to "finite", which would
 * silently drop MC_FAULT_NONFINITE and MC_ERR_NONFINITE. */
#if defined(__FINITE_MATH_ONLY__) && (__FINITE_MATH_ONLY__ != 0)
#error "firmware/core must not be built with -ffast-math / -ffinite-math-only (its NaN checks would fold away)"
#endif

typedef enum {
    MC_OK = 0,
    MC_ERR_NULL = -1,       /* a required pointer was NULL */
    MC_ERR_RANGE = -2,      /* a value is outside its documented range */
    MC_ERR_NONFINITE = -3,  /* NaN or infinity where a finite value is needed */
    MC_ERR_STATE = -4       /* the call is not valid in the current state */
} mc_status_t;

/* Human-readable name of a status code, for tools and test messages. */
const char *mc_status_name(mc_status_t st);

#endif /* MC_STATUS_H */
