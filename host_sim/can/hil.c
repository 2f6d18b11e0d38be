/* SPDX-License-Identifier: MIT */
/* hil.c - host_sim's CAN commands: "hil" (the RH-8D plant served over CAN to a drive) and
 * "busload" (bus load figures at 1 kHz); contract in hil.h. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "encoder.h"
#include "hil.h"
#include "fault.h"
#include "hal_can_hil_frame.h"
#include "mc_can.h"
#include "mc_config.h"
#include "mc_out.h"
#include "mc_tp.h"
#include "rh8d_plant.h"
#include "metrics.h"
#include "sim.h"

#define HIL_TICK_US 1000
#define HIL_RESEND_US 20000     /* lockstep: re-send the encoder frame after 20 ms */
#define HIL_STALL_US 10000000   /* lockstep: give up after 10 s without an answer */
#define HIL_MOVE_RUN 3u         /* reference changed on this many samples in a row: a move */

typedef enum { HIL_LOCKSTEP = 0, HIL_FREE = 1 } hil_sync_t;

void hil_usage(FILE *f)
{
    fputs("hil options (plays the plant over CAN; see docs/can.md):\n"
          "  --can IFACE          can0, vcan0 (SocketCAN) or udp:PORT (loopback bus)\n"
          "  --node N             drive node id, 1..15 (1)\n"
          "  --sync lockstep|free lockstep: each step waits for the drive's DAC frame of\n"
          "                       that tick (deterministic); free: steps every 1 ms and\n"
          "                       holds the last DAC value when a frame is late (lockstep)\n"
          "  --delta D --vary design|payload --noise-counts RMS --noise-seed N\n"
          "  --counts-per-rev N --substeps N   plant options as for run; with --vary\n"
          "                       design the plant is nominal and the drive's j_a must be\n"
          "                       set to delta*J over CAN (mcdrive set j_a ...)\n"
          "  --duration S         plant time to run (8); with --after-move the most\n"
          "                       plant time to wait for the move (a run without one fails)\n"
          "  --after-move S       end S s of plant time after the drive's reference\n"
          "                       starts to move (telemetry on): the run is judged by\n"
          "                       plant ticks, however late the host's MOVE arrives\n"
          "  --amplitude RAD      Theta that E% is relative to (1)\n"
          "  --start-timeout S    wait this long for the drive's first answer (10)\n"
          "  --inject-loss N      fault injection: lose the encoder frame of every N-th\n"
          "                       tick and a DAC frame in between (0 = off)\n"
          "  --inject-spoof T:AHEAD  fault injection: at T s (from the move's start with\n"
          "                       --after-move) one extra encoder frame with the tick\n"
          "                       AHEAD ticks in the future (a forged or stray frame)\n"
          "  --fault KIND@T:N     (repeatable) N encoder frames from T s (from the move's\n"
          "                       start with --after-move): can_lost (first\n"
          "                       copy lost), can_late (sent one tick late), can_dup\n"
          "                       (sent twice), can_reorder (the previous tick's frame\n"
          "                       re-delivered after this one) (docs/safety.md)\n"
          "  --json               print the result as one JSON object on stdout\n"
          "busload options: --bitrate BPS (1000000) --tel-rate HZ (1000)\n",
          f);
}

unsigned hil_can_frame_bits(unsigned n)
{
    const unsigned g = 34u + 8u * n;   /* SOF..CRC: the stuffed region */
    return g + 13u + (g - 1u) / 4u;    /* + CRC delim, ACK, EOF, IFS; worst stuffing */
}

static uint64_t mono_us(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static void sleep_until_mono_us(uint64_t t_us)
{
    struct timespec ts = {(time_t)(t_us / 1000000u), (long)(t_us % 1000000u) * 1000L};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
    }
}

static int cmp_u32(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

typedef struct {
    const char *iface;
    uint32_t node;
    hil_sync_t sync;
    double start_timeout_s;
    uint32_t inject_loss;   /* 0 off; else lose frames of every N-th tick */
    double after_move_s;    /* > 0: end this long after the move started */
    double spoof_s;         /* --inject-spoof T:AHEAD: one forged encoder frame */
    uint32_t spoof_ahead;   /* ... with a tick this far ahead (0 = off) */
    bool json;
    fault_list_t faults;    /* --fault, can_* kinds only */
} hil_cfg_t;

static int parse(int argc, char **argv, hil_cfg_t *h, sim_opts_t *o)
{
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        int rc = 0;
        if (strcmp(a, "--json") == 0) {
            h->json = true;
            continue;
        }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            hil_usage(stdout);
            exit(0);
        }
        if (v == NULL) {
            cli_error("hil: %s needs a value (see host_sim --help)", a);
            return -1;
        }
        uint32_t u32 = 0;
        if (strcmp(a, "--can") == 0) {
            h->iface = v;
        } else if (strcmp(a, "--node") == 0) {
            rc = cli_parse_u32(a, v, &u32);
            if (rc == 0 && (u32 < 1u || u32 > 15u)) {
                cli_error("--node must be 1..15");
                rc = -1;
            }
            h->node = u32;
        } else if (strcmp(a, "--sync") == 0) {
            if (strcmp(v, "lockstep") == 0) {
                h->sync = HIL_LOCKSTEP;
            } else if (strcmp(v, "free") == 0) {
                h->sync = HIL_FREE;
            } else {
                cli_error("--sync takes lockstep or free, not '%s'", v);
                rc = -1;
            }
        } else if (strcmp(a, "--delta") == 0) {
            rc = cli_parse_double(a, v, &o->delta);
            if (rc == 0 && !(o->delta > 0.0)) {
                cli_error("--delta must be > 0");
                rc = -1;
            }
        } else if (strcmp(a, "--vary") == 0) {
            if (strcmp(v, "design") == 0) {
                o->vary = SIM_VARY_DESIGN;
            } else if (strcmp(v, "payload") == 0) {
                o->vary = SIM_VARY_PAYLOAD;
            } else {
                cli_error("--vary takes design or payload, not '%s'", v);
                rc = -1;
            }
        } else if (strcmp(a, "--noise-counts") == 0) {
            rc = cli_parse_double(a, v, &o->noise_counts);
        } else if (strcmp(a, "--noise-seed") == 0) {
            rc = cli_parse_u64(a, v, &o->noise_seed);
        } else if (strcmp(a, "--counts-per-rev") == 0) {
            rc = cli_parse_u32(a, v, &o->counts_per_rev);
        } else if (strcmp(a, "--substeps") == 0) {
            rc = cli_parse_u32(a, v, &o->plant_substeps);
            if (rc == 0 && (o->plant_substeps < 1u || o->plant_substeps > 10000u)) {
                cli_error("--substeps must be between 1 and 10000");
                rc = -1;
            }
        } else if (strcmp(a, "--duration") == 0) {
            rc = cli_parse_double(a, v, &o->duration_s);
            if (rc == 0 && !(o->duration_s >= 0.2 && o->duration_s <= 3600.0)) {
                cli_error("--duration must be between 0.2 and 3600 s");
                rc = -1;
            }
        } else if (strcmp(a, "--amplitude") == 0) {
            rc = cli_parse_double(a, v, &o->amplitude_rad);
        } else if (strcmp(a, "--fault") == 0) {
            char ferr[200];
            if (fault_parse(&h->faults, v, ferr, sizeof ferr) != 0) {
                cli_error("%s", ferr);
                rc = -1;
            } else if (!fault_is_can(h->faults.f[h->faults.n - 1u].kind)) {
                cli_error("hil --fault %s: only the can_* kinds act on the HIL transport "
                          "(plant and encoder faults: host_sim run)", v);
                rc = -1;
            }
        } else if (strcmp(a, "--inject-loss") == 0) {
            rc = cli_parse_u32(a, v, &h->inject_loss);
            if (rc == 0 && h->inject_loss == 1u) {
                cli_error("--inject-loss must be 0 (off) or >= 2");
                rc = -1;
            }
        } else if (strcmp(a, "--inject-spoof") == 0) {
            char *end = NULL;
            h->spoof_s = strtod(v, &end);
            unsigned long ahead = 0ul;
            if (end != v && *end == ':') {
                char *end2 = NULL;
                ahead = strtoul(end + 1, &end2, 10);
                end = end2;
            }
            if (end == NULL || *end != '\0' || !(h->spoof_s >= 0.0 && h->spoof_s <= 3600.0) ||
                ahead < 1ul || ahead > 1000000ul) {
                cli_error("--inject-spoof takes T:AHEAD (0 <= T <= 3600 s, 1 <= AHEAD <= "
                          "1000000 ticks), not '%s'", v);
                rc = -1;
            }
            h->spoof_ahead = (uint32_t)ahead;
        } else if (strcmp(a, "--after-move") == 0) {
            rc = cli_parse_double(a, v, &h->after_move_s);
            if (rc == 0 && !(h->after_move_s >= 0.2 && h->after_move_s <= 3600.0)) {
                cli_error("--after-move must be between 0.2 and 3600 s");
                rc = -1;
            }
        } else if (strcmp(a, "--start-timeout") == 0) {
            rc = cli_parse_double(a, v, &h->start_timeout_s);
            if (rc == 0 && !(h->start_timeout_s > 0.0 && h->start_timeout_s <= 600.0)) {
                cli_error("--start-timeout must be in (0, 600] s");
                rc = -1;
            }
        } else {
            cli_error("hil: unknown option '%s' (see host_sim --help)", a);
            return -1;
        }
        if (rc != 0) {
            return -1;
        }
        i++;
    }
    if (h->iface == NULL) {
        cli_error("hil needs --can IFACE (e.g. vcan0 or udp:47000)");
        return -1;
    }
    return 0;
}

typedef struct {
    uint32_t late;          /* free: DAC frame not there when the step was due */
    uint32_t stale;         /* DAC frames for an older tick, discarded */
    uint32_t resends;       /* lockstep: encoder frames sent again */
    uint32_t ref_samples;   /* ticks with a TEL_REF frame from the drive */
    uint32_t injected;      /* frames lost on purpose (--inject-loss) */
    uint32_t spoofed;       /* forged encoder frames sent (--inject-spoof) */
    uint32_t can_fault[4];  /* --fault frames lost, late, duplicated, reordered */
    uint32_t n_lat;
    uint32_t *lat_us;       /* encoder sent -> DAC received (kernel timestamp) */
    double period_sum, period_sq, period_max_abs;
    uint32_t n_period;
    uint32_t enc_sent;
} hil_stats_t;

int hil_main(int argc, char **argv)
{
    static hil_cfg_t h;
    h.iface = NULL;
    h.node = 1u;
    h.sync = HIL_LOCKSTEP;
    h.start_timeout_s = 10.0;
    h.inject_loss = 0u;
    h.after_move_s = 0.0;
    h.spoof_s = 0.0;
    h.spoof_ahead = 0u;
    h.json = false;
    h.faults.n = 0u;
    sim_opts_t o;
    sim_opts_default(&o);
    if (parse(argc, argv, &h, &o) != 0) {
        return 2;
    }
    plant_params_t pp;
    plant_params_default(&pp);
    pp.substeps = o.plant_substeps;
    if (o.vary == SIM_VARY_PAYLOAD) {
        pp.j_kg_m2 /= o.delta;
    }
    plant_t plant;
    encoder_t enc;
    if (plant_init(&plant, &pp) != 0 ||
        encoder_init(&enc, o.counts_per_rev, o.noise_counts, o.noise_seed) != 0) {
        cli_error("invalid plant or encoder options");
        return 2;
    }
    mc_tp_t tp;
    char err[256];
    const int orc = mc_tp_open(&tp, h.iface, err, sizeof err);
    if (orc != 0) {
        cli_error("%s", err);
        return orc == MC_TP_UNSUPPORTED ? 77 : 1;
    }
    const uint32_t id_dac = hal_can_hil_id(HAL_CAN_HIL_MSG_DAC, h.node);
    const uint32_t id_ref = mc_can_id(MC_CAN_MSG_TEL_REF, h.node);
    (void)mc_tp_add_filter(&tp, id_dac, 0x7FFu);
    (void)mc_tp_add_filter(&tp, id_ref, 0x7FFu);

    const uint32_t n = (uint32_t)llround(o.duration_s * 1000.0);
    hil_stats_t s;
    memset(&s, 0, sizeof s);
    s.lat_us = calloc(n, sizeof(uint32_t));
    if (s.lat_us == NULL) {
        cli_error("out of memory");
        free(s.lat_us);
        mc_tp_close(&tp);
        return 1;
    }

    /* Scored by the simulator's metrics module (host_sim/src/metrics.h). The
     * plant side of HIL knows no command: the reference is the drive's own
     * (telemetry), held between frames. */
    metrics_t met;
    const metrics_cfg_t mcfg = {o.amplitude_rad, enc.rad_per_count, n, 0u};
    metrics_init(&met, &mcfg);
    double ref_held = 0.0;
    double u_hold = 0.0;
    uint64_t t0 = 0, prev_send = 0;
    int32_t prev_counts = 0;
    int rc = 0;

    /* --after-move: the run ends after_ticks plant ticks after the move
     * started, however long the host took to send it (wall time is not a
     * measure of anything here). n stays the upper bound. */
    const uint32_t after_ticks = (uint32_t)llround(h.after_move_s * 1000.0);
    uint32_t n_end = n, move_tick = UINT32_MAX, ref_run = 0, k_done = 0;
    double prev_ref = 0.0;
    bool have_prev_ref = false;
    for (uint32_t k = 0; k < n_end && rc == 0; ++k) {
        const double theta = plant.theta_rad;
        const int32_t counts = encoder_read(&enc, theta);
        const hal_can_hil_enc_t e = {k, counts};
        hal_can_frame_t ef;
        hal_can_hil_enc_encode(&ef, h.node, &e);
        /* --fault can_*: which kind acts on this tick's encoder frame. */
        bool f_lost = false, f_late = false, f_dup = false, f_reorder = false;
        /* With --after-move the fault times count from the move's start. */
        const bool f_clock = after_ticks == 0u || move_tick != UINT32_MAX;
        const uint32_t kf = (after_ticks == 0u || move_tick == UINT32_MAX) ? k : k - move_tick;
        for (size_t fi = 0; fi < h.faults.n && f_clock; ++fi) {
            const fault_t *ft = &h.faults.f[fi];
            if (kf < ft->tick || (double)(kf - ft->tick) >= ft->arg) {
                continue;
            }
            f_lost = f_lost || ft->kind == FAULT_CAN_LOST;
            f_late = f_late || ft->kind == FAULT_CAN_LATE;
            f_dup = f_dup || ft->kind == FAULT_CAN_DUP;
            f_reorder = f_reorder || (ft->kind == FAULT_CAN_REORDER && k > 0u);
        }
        if (k > 0u) {
            if (h.sync == HIL_LOCKSTEP) {
                /* Behind by more than a tick (this process or the drive was
                 * descheduled): go on from now, never catch up in a burst.
                 * A burst runs the drive's clock faster than the wall clock,
                 * so a host streaming heartbeats in wall time would miss the
                 * command timeout in drive time (mcdrive.cli under load). */
                const uint64_t due = t0 + (uint64_t)k * HIL_TICK_US;
                const uint64_t now_us = mono_us();
                if (now_us > due + HIL_TICK_US) {
                    t0 += now_us - due;
                }
            }
            /* late: the frame leaves one tick period after it was due */
            sleep_until_mono_us(t0 + (uint64_t)k * HIL_TICK_US + (f_late ? HIL_TICK_US : 0u));
        }
        const uint64_t sent_mono = mono_us();
        const uint64_t sent_real = mc_tp_now_us();
        if (k == 0u) {
            t0 = sent_mono;
        } else {
            const double d = (double)(sent_mono - prev_send) - (double)HIL_TICK_US;
            s.period_sum += d;
            s.period_sq += d * d;
            s.period_max_abs = fabs(d) > s.period_max_abs ? fabs(d) : s.period_max_abs;
            s.n_period++;
        }
        prev_send = sent_mono;
        /* Fault injection: on every N-th tick lose the encoder frame, and
         * half a cycle later the drive's DAC frame (first copies only). */
        const bool lose_enc = h.inject_loss > 0u && k % h.inject_loss == h.inject_loss - 1u;
        bool lose_dac = h.inject_loss > 0u && k % h.inject_loss == h.inject_loss / 2u - 1u;
        if (lose_enc) {
            s.injected++;
        } else if (f_lost) {
            s.can_fault[0]++; /* first copy lost; lockstep re-sends it after 20 ms */
        } else {
            (void)mc_tp_send(&tp, &ef);
            if (f_dup) {
                (void)mc_tp_send(&tp, &ef);
                s.can_fault[2]++;
            }
            if (f_reorder) {
                /* the previous tick's frame arrives after this one */
                const hal_can_hil_enc_t old = {k - 1u, prev_counts};
                hal_can_frame_t of;
                hal_can_hil_enc_encode(&of, h.node, &old);
                (void)mc_tp_send(&tp, &of);
                s.can_fault[3]++;
            }
        }
        if (f_late) {
            s.can_fault[1]++;
        }
        if (h.spoof_ahead > 0u && f_clock && kf == (uint32_t)llround(h.spoof_s * 1000.0)) {
            const hal_can_hil_enc_t sp = {k + h.spoof_ahead, counts};
            hal_can_frame_t sf;
            hal_can_hil_enc_encode(&sf, h.node, &sp);
            (void)mc_tp_send(&tp, &sf);
            s.spoofed++;
        }
        prev_counts = counts;
        s.enc_sent++;

        bool got = false, have_ref = false;
        double ref = 0.0;
        uint64_t last_tx = sent_mono;
        const uint64_t wait_limit = (k == 0u) ? (uint64_t)(h.start_timeout_s * 1e6) : HIL_STALL_US;
        for (;;) {
            const uint64_t now = mono_us();
            int64_t budget;
            if (h.sync == HIL_FREE) {
                budget = (int64_t)(t0 + (uint64_t)(k + 1u) * HIL_TICK_US) - (int64_t)now;
                if (k == 0u) {
                    budget = (int64_t)(sent_mono + wait_limit) - (int64_t)now;
                }
            } else {
                if (now - sent_mono > wait_limit) {
                    cli_error("hil: no DAC frame from node %u for tick %u within %.1f s", h.node,
                              k, (double)wait_limit * 1e-6);
                    rc = 1;
                    break;
                }
                if (now - last_tx > HIL_RESEND_US) {
                    (void)mc_tp_send(&tp, &ef);
                    s.resends++;
                    last_tx = now;
                }
                budget = (int64_t)(last_tx + HIL_RESEND_US) - (int64_t)now;
            }
            if (budget <= 0) {
                if (h.sync == HIL_FREE && k == 0u) {
                    cli_error("hil: no DAC frame from node %u within %.1f s", h.node,
                              h.start_timeout_s);
                    rc = 1;
                }
                break; /* free: late */
            }
            if (mc_tp_wait(&tp, budget) == 0) {
                continue;
            }
            hal_can_frame_t f;
            uint64_t ts = 0;
            int r;
            while (!got && (r = mc_tp_recv(&tp, &f, &ts)) == 1) {
                if (f.id == id_ref) {
                    mc_can_tel_t t;
                    if (mc_can_dec_tel(&f, &t) == MC_CAN_ERR_NONE) {
                        ref = (double)t.theta_ref_urad * 1e-6;
                        have_ref = true;
                    }
                } else if (f.id == id_dac) {
                    hal_can_hil_dac_t d;
                    if (!hal_can_hil_dac_decode(&f, &d) || d.tick != k) {
                        s.stale++;
                        continue;
                    }
                    if (lose_dac) {
                        lose_dac = false;
                        s.injected++;
                        continue;
                    }
                    got = true;
                    u_hold = d.amp_on ? (double)mc_out_dac_volts(d.dac_code) : 0.0;
                    s.lat_us[s.n_lat++] = ts > sent_real ? (uint32_t)(ts - sent_real) : 0u;
                }
            }
            if (got) {
                break;
            }
        }
        if (rc != 0) {
            break;
        }
        if (!got) {
            s.late++; /* free-running: hold the last DAC value */
        }
        if (have_ref) {
            /* A move (or a setpoint stream) changes the reference on
             * consecutive ticks; an enable or a single setpoint does not. */
            ref_run = (have_prev_ref && ref != prev_ref) ? ref_run + 1u : 0u;
            prev_ref = ref;
            have_prev_ref = true;
            if (after_ticks > 0u && move_tick == UINT32_MAX && ref_run >= HIL_MOVE_RUN) {
                move_tick = k;
                n_end = (n - k > after_ticks) ? k + after_ticks : n;
                /* The run now ends at n_end: the metrics' final window is
                 * its last 100 ticks (after_ticks >= 200, so still ahead). */
                met.c.ticks = n_end;
            }
            s.ref_samples++;
            ref_held = ref;
        }
        metrics_tick(&met, ref_held, theta, (double)counts * enc.rad_per_count,
                     plant.omega_rad_s, u_hold);
        plant_step(&plant, u_hold, 1.0e-3);
        k_done = k + 1u;
    }
    if (rc == 0 && after_ticks > 0u && move_tick == UINT32_MAX) {
        cli_error("hil: the drive's reference did not move within --duration %.1f s of plant "
                  "time (is telemetry on: set tel_rate > 0?)", o.duration_s);
        rc = 1;
    } else if (rc == 0 && after_ticks > 0u && n_end - move_tick < after_ticks) {
        cli_error("hil: the move started at plant tick %u: only %u of the %u ticks of "
                  "--after-move fit in --duration %.1f s", move_tick, n_end - move_tick,
                  after_ticks, o.duration_s);
        rc = 1;
    } else {
        /* ran to the end */
    }
    /* Tell the drive the plant stopped: an encoder frame is not sent, so
     * the drive's ticks stop; its command timeout does the rest. */
    mc_tp_close(&tp);
    if (rc != 0) {
        free(s.lat_us);
        return rc;
    }

    sim_result_t r;
    memset(&r, 0, sizeof r);
    metrics_result_t mr;
    metrics_finish(&met, &mr);
    r.max_error_pct = mr.max_error_pct;
    r.final_error_counts = mr.final_error_counts;
    r.bounded = mr.bounded;
    r.settled = mr.settled && s.ref_samples > 0u;
    r.stable = r.bounded && r.settled;
    r.u_max_abs_v = mr.u_max_abs_v;
    r.chatter_rms_v = mr.chatter_rms_v;
    r.max_abs_theta_rad = mr.max_abs_theta_rad;
    r.nonfinite = mr.nonfinite;
    r.final_theta_rad = plant.theta_rad;
    r.ticks = k_done;

    uint32_t lmin = 0, lp50 = 0, lp99 = 0, lmax = 0;
    double lmean = 0.0;
    if (s.n_lat > 0u) {
        for (uint32_t i = 0; i < s.n_lat; ++i) {
            lmean += s.lat_us[i];
        }
        lmean /= (double)s.n_lat;
        qsort(s.lat_us, s.n_lat, sizeof s.lat_us[0], cmp_u32);
        lmin = s.lat_us[0];
        lp50 = s.lat_us[s.n_lat / 2u];
        lp99 = s.lat_us[(uint32_t)((double)(s.n_lat - 1u) * 0.99)];
        lmax = s.lat_us[s.n_lat - 1u];
    }
    const double pn = s.n_period > 0u ? (double)s.n_period : 1.0;
    const double pmean = s.period_sum / pn;
    const double pstd = sqrt(fmax(0.0, s.period_sq / pn - pmean * pmean));
    char extra[768];
    (void)snprintf(extra, sizeof extra,
                   ", \"hil\": {\"iface\": \"%.64s\", \"sync\": \"%s\", \"ticks\": %u, "
                   "\"move_start_tick\": %d, \"ticks_after_move\": %u, "
                   "\"ref_samples\": %u, \"late\": %u, \"stale\": %u, \"resends\": %u, "
                   "\"injected_losses\": %u, \"spoofed\": %u, "
                   "\"can_faults\": {\"lost\": %u, \"late\": %u, \"duplicated\": %u, "
                   "\"reordered\": %u}, "
                   "\"latency_us\": {\"min\": %u, \"mean\": %.1f, \"p50\": %u, \"p99\": %u, "
                   "\"max\": %u}, \"period_jitter_us\": {\"std\": %.1f, \"max_abs\": %.1f}}",
                   h.iface, h.sync == HIL_FREE ? "free" : "lockstep", k_done,
                   move_tick == UINT32_MAX ? -1 : (int)move_tick,
                   move_tick == UINT32_MAX ? 0u : k_done - move_tick, s.ref_samples, s.late,
                   s.stale, s.resends, s.injected, s.spoofed, s.can_fault[0], s.can_fault[1], s.can_fault[2],
                   s.can_fault[3], lmin, lmean, lp50, lp99, lmax, pstd, s.period_max_abs);
    if (h.json) {
        sim_print_json(stdout, &o, &r, extra);
        fputc('\n', stdout);
    } else {
        printf("hil on %s (%s), delta %.6g (vary %s)%s\n", h.iface,
               h.sync == HIL_FREE ? "free-running" : "lockstep", o.delta, sim_vary_name(o.vary),
               o.vary == SIM_VARY_DESIGN ? ": plant nominal" : "");
        printf("  max tracking error  E%% = %.3f %%  (%u ticks with a reference)\n",
               r.max_error_pct, s.ref_samples);
        if (move_tick != UINT32_MAX) {
            printf("  move                from plant tick %u, %u ticks judged after it\n",
                   move_tick, k_done - move_tick);
        }
        printf("  final error         %.2f counts\n", r.final_error_counts);
        printf("  stable              %s\n", r.stable ? "yes" : "no");
        printf("  |u| max             %.3f V\n", r.u_max_abs_v);
        printf("  loop latency        min %u, mean %.1f, p50 %u, p99 %u, max %u us\n", lmin,
               lmean, lp50, lp99, lmax);
        printf("  1 ms period jitter  std %.1f us, max |dev| %.1f us\n", pstd, s.period_max_abs);
        printf("  late (held) %u, stale discarded %u, encoder re-sends %u, injected losses %u\n",
               s.late, s.stale, s.resends, s.injected);
    }
    free(s.lat_us);
    return 0;
}

int busload_main(int argc, char **argv)
{
    uint32_t bitrate = 1000000u, tel_rate = 1000u;
    for (int i = 0; i < argc; ++i) {
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(argv[i], "--bitrate") == 0) {
            if (cli_parse_u32(argv[i], v, &bitrate) != 0 || bitrate < 10000u) {
                return 2;
            }
        } else if (strcmp(argv[i], "--tel-rate") == 0) {
            if (cli_parse_u32(argv[i], v, &tel_rate) != 0 || tel_rate > 1000u) {
                cli_error("--tel-rate must be 0..1000");
                return 2;
            }
        } else {
            cli_error("busload: unknown option '%s'", argv[i]);
            return 2;
        }
        i++;
    }
    const double bit_us = 1.0e6 / (double)bitrate;
    printf("busload: classic CAN, 11-bit ids, %u bit/s (%.3f us/bit), worst-case bit stuffing\n",
           bitrate, bit_us);
    printf("  frame bits = 55 + 10 n for n data bytes (47 fixed + 8n + floor((34+8n-1)/4))\n");
    struct {
        const char *what;
        unsigned dlc;
        double rate_hz;
    } rows[] = {
        {"HIL encoder    (plant -> drive)", 8u, 1000.0},
        {"HIL DAC        (drive -> plant)", 7u, 1000.0},
        {"telemetry ref  (drive -> host)", 8u, (double)tel_rate},
        {"telemetry meas (drive -> host)", 8u, (double)tel_rate},
        {"telemetry est  (drive -> host)", 8u, (double)tel_rate},
        {"heartbeat      (drive -> host)", 8u, 10.0},
        {"host heartbeat (host -> drive)", 0u, 10.0},
    };
    double hil = 0.0, tel = 0.0, total = 0.0;
    printf("  %-32s %4s %5s %8s %9s\n", "message", "dlc", "bits", "rate Hz", "load %");
    for (unsigned i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        const unsigned bits = hil_can_frame_bits(rows[i].dlc);
        const double load = 100.0 * (double)bits * rows[i].rate_hz / (double)bitrate;
        printf("  %-32s %4u %5u %8.0f %8.2f%%\n", rows[i].what, rows[i].dlc, bits, rows[i].rate_hz,
               load);
        total += load;
        if (i < 2u) {
            hil += load;
        } else if (i < 5u) {
            tel += load;
        }
    }
    printf("  HIL loop at 1 kHz:           %6.2f %%  (%.0f us of every 1 ms)\n", hil, hil * 10.0);
    printf("  telemetry at %4u Hz:         %6.2f %%\n", tel_rate, tel);
    printf("  everything together:         %6.2f %%\n", total);
    return 0;
}
