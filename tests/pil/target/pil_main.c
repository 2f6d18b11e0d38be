/* SPDX-License-Identifier: MIT */
/*
 * pil_main.c - processor-in-the-loop run (a test harness, not a port): the
 * firmware's drive and control core on the target ISA over the qemu_mps2
 * port, the RH-8D plant library (host_sim/plant) as the board's hardware
 * (hal_qemu_board_t), one experiment per QEMU run, result as one JSON line
 * on the semihosting console, then exit.
 *
 * Arguments (QEMU: -semihosting-config enable=on,target=native,arg=pil,
 * arg=delta=1/20,...), the same meaning as host_sim run's options:
 *   delta=D      J_a/J, a decimal or a fraction N/M (1)
 *   vary=design|payload (design)
 *   duration=S   run length in seconds (8)
 *   traj=move|sine  quintic move of 1 rad in 1 s, or the raised-cosine sine
 *                of period 2 s (host_sim's --trajectory defaults) (move)
 *   bench=1      also time every tick (see below)
 *   ctrl=paper|robust|pid  controller mode (paper)
 * The run is scored by the simulator's own metrics module (host_sim/metrics,
 * portable C linked into this image): the same E%, final error, settled,
 * bounded and chatter definitions as host_sim and host_sim hil, against
 * the commanded trajectory (the drive's trajectory law in its arithmetic,
 * stepped by its own instance, as host_sim's command generator), and
 * stable = bounded and settled and no supervisor fault.
 *
 * Bench: with QEMU's -icount shift=0 one instruction is one nanosecond of
 * virtual time, and SysTick counts the 25 MHz clock, so one SysTick count
 * is 40 instructions (62.5 on the microbit's 16 MHz). To resolve single
 * instructions each tick is run BENCH_REPS times from the same saved state (the tick is a deterministic
 * function of its state and the latched encoder count; the HAL calls it
 * makes are idempotent), and the copy loop alone, timed once at start, is
 * subtracted: resolution 40 / BENCH_REPS = 1 instruction (62.5 / 64 on
 * the microbit). The printed
 * figures are instructions of mc_drive_tick including its HAL calls.
 * Exit status: 0 when the run completed, 2 on bad arguments or set-up.
 */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "cm_startup.h"
#include "hal.h"
#include "hal_main.h"
/* The board: mps2 (default) or microbit (hal/qemu_microbit sets this). */
#if defined(HAL_QEMU_MICROBIT)
#include "hal_qemu_microbit.h"
#else
#include "hal_qemu_mps2.h"
#endif
#include "encoder.h"
#include "mc_config.h"
#include "mc_drive.h"
#include "mcq_config.h"
#include "metrics.h"
#include "rh8d_plant.h"
#include "semihost.h"

/* Bench sizing; a board with little RAM or another clock sets its own. */
#if defined(HAL_QEMU_BENCH_REPS)
#define BENCH_REPS HAL_QEMU_BENCH_REPS
#else
#define BENCH_REPS 40u
#endif
#if defined(HAL_QEMU_BENCH_HIST_BINS)
#define BENCH_HIST HAL_QEMU_BENCH_HIST_BINS
#define BENCH_BIN HAL_QEMU_BENCH_BIN_INSTR
#else
#define BENCH_HIST 8192u
#define BENCH_BIN 1u
#endif

/* The image links mc_drive in the arithmetic MC_ARITH chose; the JSON
 * says which. */

#if defined(__ARM_ARCH_7EM__)
#define PIL_CPU "cortex-m4"
#elif defined(__ARM_ARCH_7M__)
#define PIL_CPU "cortex-m3"
#elif defined(__ARM_ARCH_6M__)
#define PIL_CPU "cortex-m0"
#else
#define PIL_CPU "cortex-m"
#endif

typedef struct {
    double delta;
    bool vary_payload;
    double duration_s;
    bool sine;
    bool bench;
    mc_ctrl_mode_t ctrl;
} pil_args_t;

/* The board's hardware: the plant and its encoder. */
typedef struct {
    plant_t plant;
    encoder_t enc;
} pil_board_t;

static int32_t board_encoder(void *ctx)
{
    pil_board_t *b = (pil_board_t *)ctx;
    return encoder_read(&b->enc, b->plant.theta_rad);
}

static void board_apply(void *ctx, double u_v, double dt_s)
{
    pil_board_t *b = (pil_board_t *)ctx;
    plant_step(&b->plant, u_v, dt_s);
}

typedef struct {
    pil_board_t board;
    mc_drive_t app;
    mc_drive_t snap;
    bool bench;
    uint32_t n;
    uint32_t k;                     /* ticks observed */
    /* The commanded trajectory (host_sim's sim_cmd_t): the drive's law in
     * its arithmetic, not frozen when the drive faults. */
#if MC_HAVE_FIXED
    mcq_traj_t cmd;
#else
    mc_traj_t cmd;
#endif
    double rad_per_count;
    metrics_t met;
    uint32_t copy_clocks;           /* BENCH_REPS state copies alone */
    uint32_t nop1000_instr;         /* time base check, see bench_nops */
    uint32_t instr_min;
    uint32_t instr_max;
    uint16_t hist[BENCH_HIST];      /* per-tick instructions / BENCH_BIN, saturating */
#if MC_HAVE_FIXED
    uint32_t combo_instr;           /* mcq_config_combination_rule, every rule evaluated */
    uint32_t move_instr;            /* mcq_config_check_move through its 16 points */
#endif
} pil_t;

/* ---- argument parsing (no libc number parsing: strtod may allocate) ---- */

static bool parse_decimal(const char *s, size_t len, double *out)
{
    /* [digits][.digits], up to 15 significant digits: mantissa and power
     * of ten are exact doubles, so the quotient is correctly rounded, the
     * same value strtod gives on the host. */
    uint64_t mant = 0u;
    uint32_t digits = 0u;
    uint32_t frac = 0u;
    bool dot = false;
    for (size_t i = 0; i < len; ++i) {
        const char c = s[i];
        if ((c == '.') && !dot) {
            dot = true;
        } else if ((c >= '0') && (c <= '9')) {
            ++digits;
            if (digits > 15u) {
                return false;
            }
            const uint32_t digit = (uint32_t)c - (uint32_t)'0';
            mant = (mant * 10u) + digit;
            if (dot) {
                frac++;
            }
        } else {
            return false;
        }
    }
    if (digits == 0u) {
        return false;
    }
    double p10 = 1.0;
    for (uint32_t i = 0; i < frac; ++i) {
        p10 *= 10.0;
    }
    *out = (double)mant / p10;
    return true;
}

static bool parse_number(const char *s, size_t len, double *out)
{
    for (size_t i = 0; i < len; ++i) {
        if (s[i] == '/') {
            double num;
            double den;
            if (!parse_decimal(s, i, &num) || !parse_decimal(&s[i + 1u], (len - i) - 1u, &den) ||
                !(den > 0.0)) {
                return false;
            }
            *out = num / den;
            return true;
        }
    }
    return parse_decimal(s, len, out);
}

static bool word_is(const char *w, size_t len, const char *lit)
{
    const size_t n = strlen(lit);
    if (len != n) {
        return false;
    }
    for (size_t i = 0u; i < n; ++i) {
        if (w[i] != lit[i]) {
            return false;
        }
    }
    return true;
}

static bool parse_args(pil_args_t *a)
{
    static char line[256];
    a->delta = 1.0;
    a->vary_payload = false;
    a->duration_s = 8.0;
    a->sine = false;
    a->bench = false;
    a->ctrl = MC_CTRL_PAPER;
    const int len = semihost_cmdline(line, sizeof line);
    if (len < 0) {
        return true; /* no command line: defaults */
    }
    size_t i = 0;
    bool first = true;
    while ((i < (size_t)len) && (line[i] != '\0')) {
        while ((i < (size_t)len) && (line[i] == ' ')) {
            i++;
        }
        const size_t start = i;
        while ((i < (size_t)len) && (line[i] != ' ') && (line[i] != '\0')) {
            i++;
        }
        const size_t wlen = i - start;
        const char *w = &line[start];
        if (wlen == 0u) {
            break;
        }
        if (first) { /* the program name */
            first = false;
            continue;
        }
        size_t eq = 0;
        while ((eq < wlen) && (w[eq] != '=')) {
            eq++;
        }
        if (eq == wlen) {
            return false;
        }
        const char *v = &w[eq + 1u];
        const size_t vlen = (wlen - eq) - 1u;
        if (word_is(w, eq, "delta")) {
            if (!parse_number(v, vlen, &a->delta) || !(a->delta > 0.0)) {
                return false;
            }
        } else if (word_is(w, eq, "duration")) {
            if (!parse_number(v, vlen, &a->duration_s) || (a->duration_s < 0.2) ||
                (a->duration_s > 1000.0)) {
                return false;
            }
        } else if (word_is(w, eq, "vary")) {
            if (word_is(v, vlen, "design")) {
                a->vary_payload = false;
            } else if (word_is(v, vlen, "payload")) {
                a->vary_payload = true;
            } else {
                return false;
            }
        } else if (word_is(w, eq, "traj")) {
            if (word_is(v, vlen, "move")) {
                a->sine = false;
            } else if (word_is(v, vlen, "sine")) {
                a->sine = true;
            } else {
                return false;
            }
        } else if (word_is(w, eq, "bench")) {
            a->bench = word_is(v, vlen, "1");
        } else if (word_is(w, eq, "ctrl")) {
            if (word_is(v, vlen, "paper")) {
                a->ctrl = MC_CTRL_PAPER;
            } else if (word_is(v, vlen, "robust")) {
                a->ctrl = MC_CTRL_ROBUST;
            } else if (word_is(v, vlen, "pid")) {
                a->ctrl = MC_CTRL_PID;
            } else {
                return false;
            }
        } else {
            return false;
        }
    }
    return true;
}

/* ---- output (no stdio) -------------------------------------------------- */

static char out_buf[768];

static void out_str(const char *s)
{
    static size_t out_len;
    size_t i = 0u;
    while ((s[i] != '\0') && ((out_len + 1u) < sizeof(out_buf))) {
        out_buf[out_len] = s[i];
        out_len++;
        i++;
    }
    out_buf[out_len] = '\0';
}

static void out_u64(uint64_t v_in)
{
    static const char digit_chars[10] = {'0', '1', '2', '3', '4', '5', '6', '7', '8', '9'};
    uint64_t v = v_in;
    char tmp[21];
    size_t n = 0;
    do {
        tmp[n] = digit_chars[v % 10u];
        n++;
        v /= 10u;
    } while ((v != 0u) && (n < sizeof(tmp)));
    char rev[22];
    for (size_t i = 0; i < n; ++i) {
        rev[i] = tmp[n - 1u - i];
    }
    rev[n] = '\0';
    out_str(rev);
}

/* Fixed-point decimal with 'decimals' digits, rounded half away from
 * zero; JSON null for NaN, infinity or |v| >= 1e12. */
static void out_fixed(double v_in, uint32_t decimals)
{
    double v = v_in;
    if (!isfinite(v) || (fabs(v) >= 1.0e12)) {
        out_str("null");
        return;
    }
    uint64_t scale = 1u;
    for (uint32_t i = 0; i < decimals; ++i) {
        scale *= 10u;
    }
    if (v < 0.0) {
        out_str("-");
        v = -v;
    }
    const double q_d = (v * (double)scale) + 0.5;
    const uint64_t q = (uint64_t)q_d;
    out_u64(q / scale);
    if (decimals > 0u) {
        out_str(".");
        uint64_t f = q % scale;
        for (uint64_t d = scale / 10u; d > 0u; d /= 10u) {
            out_u64(f / d);
            f %= d;
        }
    }
}

/* ---- the tick wrapper and the observer ----------------------------------- */

__attribute__((noinline)) static uint32_t bench_reps(pil_t *p, bool run_tick)
{
    const uint32_t t0 = hal_qemu_systick_now();
    for (uint32_t i = 0; i < BENCH_REPS; ++i) {
        p->app = p->snap;
        if (run_tick) {
            mc_drive_tick(&p->app);
        }
        __asm volatile("" ::: "memory");
    }
    return hal_qemu_systick_elapsed(t0, hal_qemu_systick_now());
}

/* SysTick clocks to nanoseconds (= instructions at icount shift 0) per
 * repetition, rounded: clocks 1e9 / (f reps). */
static uint32_t clocks_to_instr(uint32_t clocks, uint32_t reps)
{
    const uint64_t den = (uint64_t)HAL_QEMU_SYSCLK_HZ * reps;
    return (uint32_t)((((uint64_t)clocks * 1000000000u) + (den / 2u)) / den);
}

/* Time base check: 1000 NOPs, timed like a tick (40 counts per SysTick
 * tick at shift 0 means 1000 NOPs read as about 1000 instructions). */
__attribute__((noinline)) static uint32_t bench_nops(void)
{
    const uint32_t t0 = hal_qemu_systick_now();
    __asm volatile(".rept 1000\n\tnop\n\t.endr" ::: "memory");
    return clocks_to_instr(hal_qemu_systick_elapsed(t0, hal_qemu_systick_now()), 1u);
}

#if MC_HAVE_FIXED
/* The integer combination and move rules, the PARAM_SET and MOVE checks of
 * the CAN service, on their longest paths: the default set (accepted, so
 * every rule runs) and a 2 rad move in 0.5 s (faster than the tuning's
 * w_max: all 16 points checked, accepted). BENCH_REPS calls each, minus an
 * empty loop's clocks. */
__attribute__((noinline)) static uint32_t bench_cfg(bool move)
{
    static mcq_config_t q;
    mcq_config_default(&q);
    volatile uint32_t sink = 0u;
    const uint32_t t0 = hal_qemu_systick_now();
    for (uint32_t i = 0; i < BENCH_REPS; ++i) {
        sink += move ? (uint32_t)mcq_config_check_move(&q, 0, 2000000, 500u, 2000000u)
                     : (uint32_t)mcq_config_combination_rule(&q, 1500u);
        __asm volatile("" ::: "memory");
    }
    (void)sink;
    return hal_qemu_systick_elapsed(t0, hal_qemu_systick_now());
}
#endif

static void pil_tick(void *ctx)
{
    pil_t *p = (pil_t *)ctx;
    if (!p->bench) {
        mc_drive_tick(&p->app);
        return;
    }
    p->snap = p->app;
    if (p->k == 0u) { /* SysTick runs from here on: calibrate once */
        p->nop1000_instr = bench_nops();
        p->copy_clocks = bench_reps(p, false);
#if MC_HAVE_FIXED
        p->combo_instr = clocks_to_instr(bench_cfg(false), BENCH_REPS);
        p->move_instr = clocks_to_instr(bench_cfg(true), BENCH_REPS);
#endif
    }
    const uint32_t clocks = bench_reps(p, true);
    const uint32_t net = (clocks <= p->copy_clocks) ? 0u : (clocks - p->copy_clocks);
    /* instructions = ns at shift 0; rounded to the nearest instruction */
    const uint32_t instr = clocks_to_instr(net, BENCH_REPS);
    const uint32_t bin = instr / BENCH_BIN;
    p->hist[(bin < BENCH_HIST) ? bin : (BENCH_HIST - 1u)]++;
    if (instr < p->instr_min) {
        p->instr_min = instr;
    }
    if (instr > p->instr_max) {
        p->instr_max = instr;
    }
}

static void pil_observe(void *ctx)
{
    pil_t *p = (pil_t *)ctx;
    const double rpc = p->rad_per_count;
    const mc_kernel_t *k = MC_DRIVE_KERNEL(&p->app);
#if MC_HAVE_FIXED
    const mcq_pipe_tel_t *t = &k->q.tel;
    const double ref = (double)mcq_traj_step(&p->cmd).theta_q16 / 65536.0 * rpc;
    const double u = (double)t->u_q24 / 16777216.0;
#else
    const mc_pipe_tel_t *t = &k->f.tel;
    const double ref = (double)mc_traj_step(&p->cmd).theta_rad;
    const double u = (double)t->u_v;
#endif
    /* the plant before this tick's output acts, as host_sim scores it */
    metrics_tick(&p->met, ref, p->board.plant.theta_rad, (double)t->enc_counts * rpc,
                 p->board.plant.omega_rad_s, u);
    p->k++;
}

static uint32_t hist_median(const pil_t *p, uint32_t count)
{
    uint32_t acc = 0u;
    for (uint32_t i = 0; i < BENCH_HIST; ++i) {
        acc += p->hist[i];
        if ((2u * acc) >= count) {
            return (i * BENCH_BIN) + ((BENCH_BIN - 1u) / 2u); /* the bin's middle */
        }
    }
    return (BENCH_HIST - 1u) * BENCH_BIN;
}

/* The drive's configuration (static: it outlives drive_init, since the
 * fixed command trajectory is built from it too). */
static mc_drive_cfg_t drive_cfg;

/* Build the drive from cfg as host_sim does: the float path takes cfg
 * itself, the fixed path its conversion (mc_config_to_fixed) with the
 * exact design inertia rather than its float32 rounding. */
static mc_status_t drive_init(pil_t *p, const pil_args_t *a, const mc_config_t *cfg,
                              double j_plant)
{
#if MC_HAVE_FIXED
    drive_cfg.arith = MC_ARITH_FIXED;
    if (mc_config_to_fixed(cfg, &drive_cfg.q) != MC_OK) {
        return MC_ERR_RANGE;
    }
    if (!a->vary_payload) {
        drive_cfg.q.design_j_nkgm2 = (uint32_t)lround(a->delta * j_plant * 1e9);
    }
#else
    (void)a;
    (void)j_plant;
    drive_cfg.arith = MC_ARITH_FLOAT;
    drive_cfg.f = *cfg;
#endif
    return mc_drive_init(&p->app, &drive_cfg);
}

/* The commanded trajectory from the drive's start angle, as host_sim's
 * sim_cmd_init: the fixed law from the fixed configuration and counts0,
 * the float law from counts0 times the kernel's float rad/count. */
static mc_status_t cmd_init(pil_t *p, const mc_config_t *cfg, int32_t counts0)
{
#if MC_HAVE_FIXED
    (void)cfg;
    return mcq_traj_init(&p->cmd, &drive_cfg.q, counts0);
#else
    return mc_traj_init(&p->cmd, cfg, (float)counts0 * MC_DRIVE_KERNEL(&p->app)->f.rad_per_count);
#endif
}

static __attribute__((noreturn)) void fail(const char *msg)
{
    semihost_write0("pil: ");
    semihost_write0(msg);
    semihost_write0("\n");
    semihost_exit(2);
}

int main(void)
{
    static pil_t pil; /* large: static storage, not the main stack */
    pil_args_t a;
    if (!parse_args(&a)) {
        fail("bad arguments (delta=D vary=design|payload duration=S traj=move|sine "
             "bench=0|1 ctrl=paper|robust|pid)");
    }

    /* Same configuration as host_sim/src/sim.c sim_run(). */
    mc_config_t cfg;
    mc_config_default(&cfg);
    plant_params_t pp;
    plant_params_default(&pp);
    if (a.vary_payload) {
        pp.j_kg_m2 = pp.j_kg_m2 / a.delta;
    } else {
        cfg.design_j_kg_m2 = (float)(a.delta * pp.j_kg_m2);
    }
    cfg.ctrl_mode = a.ctrl;
    if (a.sine) {
        cfg.traj_kind = MC_TRAJ_SINE;
        cfg.traj_duration_s = 2.0f;
    }
    static const hal_qemu_board_t board = {board_encoder, board_apply, &pil.board,
                                           HAL_QEMU_SYSCLK_HZ};
    hal_qemu_set_board(&board);
    if ((mc_config_validate(&cfg) != MC_OK) || (plant_init(&pil.board.plant, &pp) != 0) ||
        (encoder_init(&pil.board.enc, cfg.enc_counts_per_rev, 0.0, 1u) != 0) ||
        (hal_init() != HAL_OK) || (drive_init(&pil, &a, &cfg, pp.j_kg_m2) != MC_OK)) {
        fail("set-up rejected");
    }

    pil.bench = a.bench;
    pil.n = (uint32_t)lround(a.duration_s / 1.0e-3);
    pil.rad_per_count = pil.board.enc.rad_per_count;
    pil.instr_min = UINT32_MAX;
    const metrics_cfg_t mcfg = {(double)cfg.traj_amplitude_rad, pil.rad_per_count, pil.n,
                                a.sine ? (uint32_t)lround((double)cfg.traj_duration_s / 1.0e-3)
                                       : 0u};
    metrics_init(&pil.met, &mcfg);

    const int32_t counts0 = encoder_read(&pil.board.enc, pil.board.plant.theta_motor_rad);
    if (mc_drive_start(&pil.app) != MC_OK) {
        fail("application failed to start");
    }
    if (cmd_init(&pil, &cfg, counts0) != MC_OK) {
        fail("command trajectory rejected");
    }
    hal_qemu_set_observer(pil_observe, &pil);
    hal_qemu_set_tick_limit(pil.n);
    if (hal_tick_start(MC_TICK_US, pil_tick, &pil) != HAL_OK) {
        fail("tick did not start");
    }
    while (!hal_qemu_done()) {
        hal_idle();
    }
    hal_tick_stop();

    metrics_result_t mr;
    metrics_finish(&pil.met, &mr);
    const uint16_t latched = mc_drive_latched(&pil.app);
    const bool stable = mr.bounded && mr.settled && (latched == 0u);

    out_str("{\"controller\": \"");
    out_str((a.ctrl == MC_CTRL_ROBUST) ? "robust" : ((a.ctrl == MC_CTRL_PID) ? "pid" : "paper"));
    out_str("\", \"arith\": \"");
    out_str(mc_arith_name(pil.app.arith));
    out_str("\", \"cpu\": \"" PIL_CPU "\", \"delta\": ");
    out_fixed(a.delta, 9);
    out_str(a.vary_payload ? ", \"vary\": \"payload\"" : ", \"vary\": \"design\"");
    out_str(a.sine ? ", \"trajectory\": \"sine\"" : ", \"trajectory\": \"move\"");
    out_str(", \"duration_s\": ");
    out_fixed(a.duration_s, 3);
    out_str(", \"max_error_pct\": ");
    out_fixed(mr.max_error_pct, 9);
    out_str(", \"final_error_counts\": ");
    out_fixed(mr.final_error_counts, 9);
    out_str(stable ? ", \"stable\": true" : ", \"stable\": false");
    out_str(mr.bounded ? ", \"bounded\": true" : ", \"bounded\": false");
    out_str(mr.settled ? ", \"settled\": true" : ", \"settled\": false");
    out_str(", \"faults_latched\": ");
    out_u64(latched);
    out_str(", \"u_max_abs_v\": ");
    out_fixed(mr.u_max_abs_v, 9);
    out_str(", \"chatter_rms_v\": ");
    out_fixed(mr.chatter_rms_v, 9);
    out_str(", \"ticks\": ");
    out_u64(hal_qemu_ticks());
    out_str(", \"overruns\": ");
    out_u64(hal_tick_overruns());
    if (pil.bench) {
        out_str(", \"tick_instr_median\": ");
        out_u64(hist_median(&pil, pil.n));
        out_str(", \"tick_instr_min\": ");
        out_u64(pil.instr_min);
        out_str(", \"tick_instr_max\": ");
        out_u64(pil.instr_max);
        out_str(", \"bench_1000_nops_instr\": ");
        out_u64(pil.nop1000_instr);
        out_str(", \"bench_copy_instr\": ");
        out_u64(clocks_to_instr(pil.copy_clocks, BENCH_REPS));
        out_str(", \"bench_resolution_instr\": ");
        out_fixed(1.0e9 / ((double)HAL_QEMU_SYSCLK_HZ * (double)BENCH_REPS), 3);
        out_str(", \"bench_median_bin_instr\": ");
        out_u64(BENCH_BIN);
#if MC_HAVE_FIXED
        out_str(", \"cfg_combo_instr\": ");
        out_u64(pil.combo_instr);
        out_str(", \"cfg_move_instr\": ");
        out_u64(pil.move_instr);
#endif
    }
    out_str("}\n");
    semihost_write0(out_buf);
    semihost_exit(0);
}
