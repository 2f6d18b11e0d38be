/* SPDX-License-Identifier: MIT */
/*
 * Transport test: two endpoints on one bus exchange frames; a filter keeps
 * frames for other nodes out; a sender does not hear itself; receive
 * timestamps are present and close to now.
 * usage: test_mc_tp IFACE   (udp:PORT, or vcan0: exits 77 = skipped when
 * the kernel has no AF_CAN or the interface is not up)
 */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hal_can_hil_frame.h"
#include "mc_can.h"
#include "mc_tp.h"
#include "udp_free_base.h"

static int fails;
#define CHECK(c)                                                       \
    do {                                                               \
        if (!(c)) {                                                    \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #c); \
            fails++;                                                   \
        }                                                              \
    } while (0)

static int free_base(void)
{
    return udp_free_base(40000, 2400u);
}

static int recv_wait(mc_tp_t *tp, hal_can_frame_t *f, uint64_t *ts, int64_t us)
{
    for (int i = 0; i < 10; ++i) {
        const int r = mc_tp_recv(tp, f, ts);
        if (r != 0) {
            return r;
        }
        (void)mc_tp_wait(tp, us / 10);
    }
    return mc_tp_recv(tp, f, ts);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_mc_tp IFACE\n");
        return 2;
    }
    const char *iface = argv[1];
    char iface_buf[32];
    if (strcmp(iface, "udp:auto") == 0) {
        const int base = free_base();
        if (base < 0) {
            fprintf(stderr, "no free loopback port range\n");
            return 1;
        }
        (void)snprintf(iface_buf, sizeof iface_buf, "udp:%d", base);
        iface = iface_buf;
    }
    mc_tp_t a, b;
    char err[256];
    int rc = mc_tp_open(&a, iface, err, sizeof err);
    if (rc == MC_TP_UNSUPPORTED) {
        printf("SKIP: %s (this kernel has no AF_CAN; SocketCAN tests need can/vcan)\n", err);
        return 77;
    }
    if (rc != 0) {
        if (strncmp(iface, "udp:", 4) != 0) {
            printf("SKIP: %s (bring it up with tools/vcan_up.sh)\n", err);
            return 77;
        }
        fprintf(stderr, "open: %s\n", err);
        return 1;
    }
    if (mc_tp_open(&b, iface, err, sizeof err) != 0) {
        fprintf(stderr, "open second endpoint: %s\n", err);
        return 1;
    }
    CHECK(mc_tp_add_filter(&b, 3u, MC_CAN_NODE_MASK) == 0); /* node 3 only */

    hal_can_frame_t f, g;
    const mc_can_move_t mv = {-777, 321u};
    mc_can_enc_move(&f, 3u, &mv);
    CHECK(mc_tp_send(&a, &f) == 0);
    uint64_t ts = 0;
    const uint64_t t_send = mc_tp_now_us();
    CHECK(recv_wait(&b, &g, &ts, 500000) == 1);
    CHECK(g.id == f.id && g.dlc == f.dlc && memcmp(g.data, f.data, 8) == 0);
    CHECK(ts + 1000000u > t_send && ts < t_send + 1000000u);
    /* Own frames are not received. */
    CHECK(recv_wait(&a, &g, NULL, 50000) == 0);
    /* Filtered: a frame for node 4 does not reach b; node 3 again does. */
    mc_can_enc_empty(&f, MC_CAN_MSG_ENABLE, 4u);
    CHECK(mc_tp_send(&a, &f) == 0);
    mc_can_enc_empty(&f, MC_CAN_MSG_DISABLE, 3u);
    CHECK(mc_tp_send(&a, &f) == 0);
    CHECK(recv_wait(&b, &g, NULL, 500000) == 1);
    CHECK(g.id == mc_can_id(MC_CAN_MSG_DISABLE, 3u) && g.dlc == 0u);
    /* b -> a direction, a burst of 200 frames arrives complete and in order. */
    for (uint32_t i = 0; i < 200u; ++i) {
        const hal_can_hil_enc_t e = {i, (int32_t)i};
        hal_can_hil_enc_encode(&f, 1u, &e);
        CHECK(mc_tp_send(&b, &f) == 0);
    }
    /* Judged by what arrives, not by how fast: each frame may take up to
     * 10 s (a hang guard; a loaded machine defers delivery), then none more. */
    uint32_t got = 0;
    while (got < 200u && recv_wait(&a, &g, NULL, 10000000) == 1) {
        hal_can_hil_enc_t e;
        CHECK(hal_can_hil_enc_decode(&g, &e) && e.tick == got);
        got++;
    }
    CHECK(got == 200u);
    CHECK(recv_wait(&a, &g, NULL, 200000) == 0);
    mc_tp_close(&a);
    mc_tp_close(&b);
    printf("%s: %s\n", iface, fails ? "FAILED" : "ok");
    return fails ? 1 : 0;
}
