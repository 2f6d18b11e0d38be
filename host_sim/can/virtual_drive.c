/* SPDX-License-Identifier: MIT */
/*
 * virtual_drive - the drive firmware (mc_drive + mc_app_can) built for the
 * host on the HIL-over-CAN port, as its own process. Each HIL_ENC frame
 * from the plant (host_sim hil) is the tick interrupt: the port sets the
 * encoder, runs the tick and answers with the HIL_DAC frame. Commands from
 * tools arrive on the same bus.
 *
 * usage: virtual_drive --can IFACE [--node N] [--store FILE] [--arith float|fixed]
 *                      [--force-overwrite] [--idle-exit S] [--max-s S]
 * The transport passes only this node's ids and the broadcast disable
 * (mc_tp_filter_node, re-set when node_id changes), and the plant's encoder
 * frames on the starting node. A store that exists but
 * cannot be read starts the drive in fault (param_src unreadable) and SAVE
 * is refused, so the record is not lost, unless --force-overwrite is given.
 * A --store path that is too long or not a regular file is refused (exit 2).
 * Exits 0 after --idle-exit seconds (default 10) without any frame, or
 * after --max-s seconds (default 600) in any case; 1 on a transport error,
 * 2 on bad usage, 77 when the interface needs AF_CAN and the kernel has none.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hal_can_hil.h"
#include "mc_app_can.h"
#include "mc_tp.h"
#include "store_file.h"

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
    (void)sig;
    stop_flag = 1;
}

static int bus_send(void *ctx, const hal_can_frame_t *f)
{
    return mc_tp_send((mc_tp_t *)ctx, f);
}

static uint32_t bus_time_us(void *ctx)
{
    (void)ctx;
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint32_t)((uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u);
}

static double mono_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int parse_pos(const char *opt, const char *v, double lo, double hi, double *out)
{
    char *end = NULL;
    if (v == NULL) {
        fprintf(stderr, "virtual_drive: %s needs a value\n", opt);
        return -1;
    }
    const double d = strtod(v, &end);
    if (end == v || *end != '\0' || !(d >= lo && d <= hi)) {
        fprintf(stderr, "virtual_drive: %s must be a number in [%g, %g], not '%s'\n", opt, lo, hi,
                v);
        return -1;
    }
    *out = d;
    return 0;
}

/* This node's ids and the broadcast disable (mc_tp_filter_node), plus the
 * plant's encoder frames: the HIL bus stays on the node the drive started
 * with (hal_can_hil_setup) when node_id changes, so the tick keeps coming. */
static int filter_drive(mc_tp_t *tp, uint32_t node, uint32_t plant_node)
{
    if (mc_tp_filter_node(tp, node) != 0) {
        return -1;
    }
    if (plant_node == node) {
        return 0;
    }
    return mc_tp_add_filter(tp, mc_can_id(MC_CAN_MSG_HIL_ENC, plant_node), 0x7FFu);
}

int main(int argc, char **argv)
{
    const char *iface = NULL;
    const char *store_path = NULL;
    double node_d = 1.0;
    double idle_s = 10.0;
    double max_s = 600.0;
    mc_arith_t arith = MC_ARITH_FLOAT;
    int force_overwrite = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        int rc = 0;
        if (strcmp(a, "--force-overwrite") == 0) {
            force_overwrite = 1;
            continue;
        }
        if (strcmp(a, "--can") == 0 && v != NULL) {
            iface = v;
        } else if (strcmp(a, "--arith") == 0) {
            ++i; /* value checked below */
            if (v == NULL || (strcmp(v, "float") != 0 && strcmp(v, "fixed") != 0)) {
                fprintf(stderr, "virtual_drive: --arith must be float or fixed\n");
                return 2;
            }
            arith = (strcmp(v, "fixed") == 0) ? MC_ARITH_FIXED : MC_ARITH_FLOAT;
            continue;
        } else if (strcmp(a, "--store") == 0 && v != NULL) {
            store_path = v;
        } else if (strcmp(a, "--node") == 0) {
            rc = parse_pos(a, v, 1.0, 15.0, &node_d);
        } else if (strcmp(a, "--idle-exit") == 0) {
            rc = parse_pos(a, v, 0.1, 3600.0, &idle_s);
        } else if (strcmp(a, "--max-s") == 0) {
            rc = parse_pos(a, v, 0.1, 86400.0, &max_s);
        } else {
            fprintf(stderr, "usage: virtual_drive --can IFACE [--node N] [--store FILE] "
                            "[--arith float|fixed] [--force-overwrite] [--idle-exit S] "
                            "[--max-s S]\n");
            return 2;
        }
        if (rc != 0) {
            return 2;
        }
        i++;
    }
    if (iface == NULL) {
        fprintf(stderr, "virtual_drive: --can IFACE is required (e.g. vcan0, udp:47000)\n");
        return 2;
    }
    store_file_t sf;
    mc_store_t store;
    const mc_store_t *stp = NULL;
    char err[640];
    if (store_path != NULL) {
        if (store_file_init(&sf, &store, store_path, err, sizeof err) != 0) {
            fprintf(stderr, "virtual_drive: --store: %s\n", err);
            return 2;
        }
        stp = &store;
    }
    mc_tp_t tp;
    const int orc = mc_tp_open(&tp, iface, err, sizeof err);
    if (orc != 0) {
        fprintf(stderr, "virtual_drive: %s\n", err);
        return orc == MC_TP_UNSUPPORTED ? 77 : 1;
    }
    const hal_can_hil_bus_t bus = {bus_send, bus_time_us, &tp};

    static mc_drive_t drive;
    static mc_app_can_t ac;
    static mc_drive_cfg_t cfg;
    mc_drive_cfg_default(&cfg, arith);
    /* The HIL node is the boot node id (the parameter wins if stored). */
    hal_can_hil_setup(&bus, (uint32_t)node_d);
    (void)hal_init();
    if (mc_app_can_init(&ac, &drive, &cfg, stp) != MC_OK) {
        fprintf(stderr, "virtual_drive: application init failed\n");
        return 1;
    }
    if (store_path == NULL || ac.param_src != MC_CAN_PSRC_STORED) {
        ac.node = (uint32_t)node_d;
        ac.params.v[MC_CAN_P_NODE_ID] = (float)node_d;
    }
    if (force_overwrite) {
        mc_app_can_allow_overwrite(&ac);
    }
    hal_can_hil_setup(&bus, ac.node);
    (void)hal_init();
    (void)hal_tick_start(MC_TICK_US, mc_app_can_tick, &ac);
    uint32_t filtered_node = ac.node;
    const uint32_t plant_node = ac.node; /* the HIL bus keeps the node of hal_can_hil_setup */
    if (filter_drive(&tp, filtered_node, plant_node) != 0) {
        fprintf(stderr, "virtual_drive: cannot set the receive filter for node %u\n",
                (unsigned)filtered_node);
        mc_tp_close(&tp);
        return 1;
    }
    static const char *const psrc[] = {"stored record", "no record, defaults",
                                       "corrupt record, defaults", "old record version, defaults",
                                       "store unreadable, defaults"};
    fprintf(stderr, "virtual_drive: node %u on %s, parameters: %s\n", (unsigned)ac.node, iface,
            ac.param_src <= MC_CAN_PSRC_UNREADABLE ? psrc[ac.param_src] : "unknown");
    if (ac.param_src == MC_CAN_PSRC_UNREADABLE) {
        fprintf(stderr, "virtual_drive: cannot read store '%s': drive in fault, SAVE refused %s\n",
                store_path, force_overwrite ? "(no: --force-overwrite given)"
                                            : "(start with --force-overwrite to replace it)");
    }

    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    const double t_start = mono_s();
    double t_last = t_start;
    while (!stop_flag) {
        const double now = mono_s();
        if (now - t_last > idle_s || now - t_start > max_s) {
            break;
        }
        (void)mc_tp_wait(&tp, 20000);
        hal_can_frame_t f;
        /* Bounded per wake-up so the background work still runs. */
        for (int n = 0; n < 256; ++n) {
            const int r = mc_tp_recv(&tp, &f, NULL);
            if (r < 0) {
                fprintf(stderr, "virtual_drive: receive failed\n");
                mc_tp_close(&tp);
                return 1;
            }
            if (r == 0) {
                break;
            }
            t_last = mono_s();
            if (hal_can_hil_on_frame(&f) == HAL_CAN_HIL_ENCODER) {
                (void)hal_can_hil_fire_tick();
                /* The firmware's main loop runs after every tick (WFI). */
                mc_app_can_background(&ac);
            }
            if (ac.node != filtered_node) { /* node_id changed: follow it */
                filtered_node = ac.node;
                if (filter_drive(&tp, filtered_node, plant_node) != 0) {
                    fprintf(stderr, "virtual_drive: cannot set the receive filter\n");
                    mc_tp_close(&tp);
                    return 1;
                }
            }
        }
        mc_app_can_background(&ac);
    }
    hal_can_hil_stats_t st;
    hal_can_hil_stats(&st);
    fprintf(stderr,
            "virtual_drive: %u ticks, %u encoder re-sends, %u future encoder frames dropped, "
            "%u resyncs, %u rx dropped, %u tx dropped, %u frames rejected, "
            "%llu foreign frames filtered, %llu bad datagrams\n",
            (unsigned)st.enc_frames, (unsigned)st.enc_resends, (unsigned)st.enc_future,
            (unsigned)st.enc_resync, (unsigned)st.rx_dropped,
            (unsigned)(st.tx_dropped + (uint32_t)tp.tx_fail), (unsigned)ac.rx_errors,
            (unsigned long long)tp.rx_filtered, (unsigned long long)tp.rx_bad);
    mc_tp_close(&tp);
    return 0;
}
