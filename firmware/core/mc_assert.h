/* SPDX-License-Identifier: MIT */
/*
 * mc_assert.h - contract checks (broken invariants, not outside input).
 *
 * MC_ASSERT(cond) calls mc_assert_failed(file, line) when cond is false.
 * Overridable as libcanard's CANARD_ASSERT: a build may define MC_ASSERT
 * itself (e.g. -DMC_ASSERT(x)=assert(x)), or supply mc_assert_failed: each
 * MCU port puts the drive in its safe state (0 V, amplifier off) and
 * halts (hal/cortex_m/cm_startup.c); the host port fails the test (abort,
 * hal/host/hal_host.c). Outside input is validated and rejected with a
 * status code instead (mc_status.h): an assert never fires on bad input.
 */
#ifndef MC_ASSERT_H
#define MC_ASSERT_H

/* Never returns on a target; the host harness aborts. */
void mc_assert_failed(const char *file, int line);

#ifndef MC_ASSERT
#define MC_ASSERT(cond)                             \
    do {                                            \
        if (!(cond)) {                              \
            mc_assert_failed(__FILE__, __LINE__);   \
        }                                           \
    } while (0)
#endif

#endif /* MC_ASSERT_H */
