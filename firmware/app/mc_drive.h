/* SPDX-License-Identifier: MIT */
/*
 * mc_drive.h - the drive application: the 1 ms control tick, once, over
 * either arithmetic.
 *
 * One tick takes one input sample (encoder count, amplifier fault line,
 * overrun count, "the host was heard") and gives one output (DAC code,
 * amplifier on):
 *     sample -> arithmetic kernel (velocity estimate -> reference ->
 *     control law -> numeric checks) -> supervisor (shared checks, one
 *     drive state, the fault reaction) -> output (clamp, or the fault
 *     ramp, or 0 V -> DAC code)
 * The arithmetic kernels are the only float/fixed variants: mc_pipe.h
 * (float32) and mcq_pipe.h (fixed point), each an instance with its gains
 * converted once. An MCU image has one (MC_ARITH=float|fixed in CMake,
 * MC_HAVE_FLOAT / MC_HAVE_FIXED here); the host build has both and picks
 * one per drive at run time (host_sim --arith).
 *
 * The drive state is the supervisor's (mc_supsm.h): DISABLED, READY,
 * RUNNING, RAMPING (fault latched, output ramping to 0 V after a command
 * timeout alone, at fault_ramp_v_per_tick), FAULT. A fault found by the
 * tick's checks is reacted to in the same tick, before the DAC is
 * written. The estimator and the checks run in every state; the control
 * law only in RUNNING. A fault latches until mc_drive_clear_fault().
 *
 * Nothing is built in the tick. A new configuration is prepared outside
 * it (mc_drive_prepare, main loop: validation and every kernel's gains,
 * into a spare kernel) and taken at the start of a tick: stopped, the
 * spare replaces the running kernel (a pointer swap); running, only the
 * live parameters (the paper law's gains, the clamp) are copied, and the
 * spare replaces the kernel at the first tick the drive is stopped.
 * No heap, no stdio, no data-dependent loops in the tick; all state lives
 * in mc_drive_t, so tests may run several.
 */
#ifndef MC_DRIVE_H
#define MC_DRIVE_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_status.h"
#include "mc_sup.h"
#include "mc_tel.h"

#if !defined(MC_HAVE_FLOAT) || !defined(MC_HAVE_FIXED)
#error "MC_HAVE_FLOAT and MC_HAVE_FIXED must be 0 or 1 (link the mc_drive CMake target)"
#endif
#if !MC_HAVE_FLOAT && !MC_HAVE_FIXED
#error "the drive needs at least one arithmetic"
#endif

#if MC_HAVE_FLOAT
#include "mc_config.h"
#include "mc_pipe.h"
#endif
#if MC_HAVE_FIXED
#include "mcq_config.h"
#include "mcq_pipe.h"
#endif

typedef enum {
    MC_ARITH_FLOAT = 0,
    MC_ARITH_FIXED = 1
} mc_arith_t;

/* A configuration in the arithmetic of a drive: f for MC_ARITH_FLOAT, q
 * for MC_ARITH_FIXED (the other member is not read). */
typedef struct {
    mc_arith_t arith;
#if MC_HAVE_FLOAT
    mc_config_t f;
#endif
#if MC_HAVE_FIXED
    mcq_config_t q;
#endif
} mc_drive_cfg_t;

/* The arithmetic kernel a drive runs: f or q (a struct, not a union: an
 * MCU image has one member; the host, which has both, can spare the RAM). */
typedef struct {
#if MC_HAVE_FLOAT
    mc_pipe_t f;
#endif
#if MC_HAVE_FIXED
    mcq_pipe_t q;
#endif
} mc_kernel_t;

/* One tick's input sample and output. */
typedef struct {
    int32_t enc_counts;
    bool amp_fault_line;
    uint32_t overruns;
    bool host_alive;
} mc_drive_in_t;

typedef struct {
    uint16_t dac_code;
    bool amp_on;
} mc_drive_out_t;

/* The spare kernel's hand-over between main loop and tick. */
#define MC_DRIVE_SPARE_FREE 0u
#define MC_DRIVE_SPARE_BUILDING 1u
#define MC_DRIVE_SPARE_READY 2u
#define MC_DRIVE_SPARE_LIVE 3u  /* live part taken; whole swap at the next stop */

typedef struct {
    mc_arith_t arith;
    mc_sup_limits_t lim;
    mc_sup_t sup;
    mc_kernel_t kbuf[2];
    volatile uint8_t active;        /* kbuf[active] is the kernel the tick runs (an
                                     * index, not a pointer: a copy of the drive works) */
    volatile uint8_t spare;         /* MC_DRIVE_SPARE_* */
    bool ramp_ok;                   /* the running kernel has a fault ramp */
    bool amp_on;
    bool host_alive;    /* set by the caller: the host was heard this tick (consumed by the tick) */
    uint16_t faults_new;            /* faults the last tick found */
    uint32_t fault_tick;            /* value of ticks at the last fault reaction */
    uint32_t ticks;
    mc_drive_out_t out;
    /* Per-tick scratch, here rather than on the tick stack (the tick's
     * inputs go straight into the supervisor's). */
    mc_sup_in_t sup_in;
} mc_drive_t;

/* The kernel the tick runs (its telemetry, for tests and the harness). */
#define MC_DRIVE_KERNEL(d) (&(d)->kbuf[(d)->active])

/* "float" or "fixed". */
const char *mc_arith_name(mc_arith_t a);
/* The defaults of the schema in this build's arithmetic (the fixed one if
 * the build has both only when arith says so). */
void mc_drive_cfg_default(mc_drive_cfg_t *cfg, mc_arith_t arith);

/* Validate cfg and build the drive: DISABLED, 0 V, the supervisor limits
 * of mc_sup_limits_default for its encoder. Not from the tick. */
mc_status_t mc_drive_init(mc_drive_t *d, const mc_drive_cfg_t *cfg);
/* Validate cfg (same arithmetic) and build it into the spare kernel, for
 * the next tick to take. Main loop or any context the tick interrupts;
 * never the tick. */
mc_status_t mc_drive_prepare(mc_drive_t *d, const mc_drive_cfg_t *cfg);
/* True while a prepare is under way (the spare is being built). */
bool mc_drive_busy(const mc_drive_t *d);
/* Take a prepared kernel now (what every tick does first). */
void mc_drive_commit(mc_drive_t *d);

/* Replace the supervisor limits (checked as mc_sup_limits_check), state
 * and latched faults kept. Rebuilds the numeric checks of the running
 * kernel: not while the tick runs (set-up, tests). */
mc_status_t mc_drive_set_limits(mc_drive_t *d, const mc_sup_limits_t *lim);
/* The command timeout alone (any context). */
void mc_drive_set_cmd_timeout(mc_drive_t *d, uint32_t ticks);

/* Start the configured trajectory from the present encoder position,
 * supervisor to RUNNING, amplifier on. MC_ERR_STATE in FAULT or RAMPING. */
mc_status_t mc_drive_start(mc_drive_t *d);
/* Supervisor to DISABLED (a FAULT stays latched; RAMPING ends in FAULT at
 * once), amplifier off, 0 V. */
void mc_drive_stop(mc_drive_t *d);
/* Leave FAULT for DISABLED: MC_OK, or MC_ERR_STATE while a fault
 * condition is still present, during the fault ramp, or not in FAULT. */
mc_status_t mc_drive_clear_fault(mc_drive_t *d);
/* Latch a fault found outside the checks (a corrupt parameter record). */
void mc_drive_raise(mc_drive_t *d, uint16_t faults);

/* Commands (RUNNING): a quintic move from where the reference stands to
 * target_urad in duration_ms; hold at theta_urad; hold where the drive
 * started. MC_ERR_RANGE if the kernel cannot represent the move. */
mc_status_t mc_drive_move(mc_drive_t *d, int32_t target_urad, uint32_t duration_ms);
mc_status_t mc_drive_hold(mc_drive_t *d, int32_t theta_urad);
void mc_drive_hold_start(mc_drive_t *d);

/* One tick without the HAL: the sample in, the output out. */
mc_drive_out_t mc_drive_step(mc_drive_t *d, const mc_drive_in_t *in);
/* The control tick (hal_tick_fn_t; ctx is the mc_drive_t): reads the HAL
 * sample, runs mc_drive_step, writes amplifier and DAC. */
void mc_drive_tick(void *ctx);

mc_sup_state_t mc_drive_state(const mc_drive_t *d);
uint16_t mc_drive_latched(const mc_drive_t *d);
/* The last DAC code the tick wrote. */
uint16_t mc_drive_dac_code(const mc_drive_t *d);

/* fcall for a float drive, qcall for a fixed one; in an image with one
 * arithmetic only that one's call is compiled. */
#if MC_HAVE_FLOAT && MC_HAVE_FIXED
#define MC_ARITH_CALL(d, fcall, qcall) (((d)->arith == MC_ARITH_FIXED) ? (qcall) : (fcall))
#elif MC_HAVE_FIXED
#define MC_ARITH_CALL(d, fcall, qcall) (qcall)
#else
#define MC_ARITH_CALL(d, fcall, qcall) (fcall)
#endif

#endif /* MC_DRIVE_H */
