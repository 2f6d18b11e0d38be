/* SPDX-License-Identifier: MIT */
/*
 * The SocketCAN transport (host_sim/can/mc_tp.c) on a real kernel CAN
 * stack: vcan, natively or in the emulated Linux of tests/socketcan.
 *
 * usage: test_socketcan_tp IFACE [QUEUED_IFACE]
 *   IFACE         a vcan interface that is up
 *   QUEUED_IFACE  a vcan interface whose qdisc holds frames (tc netem with
 *                 a small limit): a burst must fill its TX queue, and the
 *                 transport must then report the drop (ENOBUFS) without
 *                 blocking
 * Cases: open (and a clear error for a missing interface), node filters,
 * non-blocking receive and send, kernel receive timestamps, frames the
 * protocol does not use (extended ids, RTR, error frames) never delivered,
 * a burst in order, the full TX queue. Exit 0 all passed, 1 a failure,
 * 77 when the kernel has no AF_CAN (the runner decides whether that is
 * allowed: in CI it is not).
 */
#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "hal_can_hil_frame.h"
#include "mc_can.h"
#include "mc_tp.h"

static int fails;
static int checks;
#define CHECK(c)                                                                   \
    do {                                                                           \
        checks++;                                                                  \
        if (!(c)) {                                                                \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #c); \
            fails++;                                                               \
        }                                                                          \
    } while (0)

/* Up to `us` for one frame: polls the transport (bounded, no busy wait). */
static int recv_wait(mc_tp_t *tp, hal_can_frame_t *f, uint64_t *ts, int64_t us)
{
    for (int i = 0; i < 20; ++i) {
        const int r = mc_tp_recv(tp, f, ts);
        if (r != 0) {
            return r;
        }
        (void)mc_tp_wait(tp, us / 20);
    }
    return mc_tp_recv(tp, f, ts);
}

/* A raw socket of our own, to put frames on the bus the transport must not
 * deliver (and to see error frames, which need CAN_RAW_ERR_FILTER). */
static int raw_open(const char *iface)
{
    const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    (void)snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface);
    struct sockaddr_can a;
    memset(&a, 0, sizeof a);
    a.can_family = AF_CAN;
    if (ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
        close(fd);
        return -1;
    }
    a.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

static int raw_send(int fd, canid_t id, uint8_t dlc)
{
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = id;
    cf.can_dlc = dlc;
    return write(fd, &cf, sizeof cf) == (ssize_t)sizeof cf ? 0 : -1;
}

static void test_open(const char *iface, mc_tp_t *a, mc_tp_t *b)
{
    char err[256];
    mc_tp_t x;
    CHECK(mc_tp_open(&x, "mcnosuch9", err, sizeof err) == -1);
    CHECK(strstr(err, "mcnosuch9") != NULL);
    CHECK(mc_tp_open(a, iface, err, sizeof err) == 0);
    CHECK(a->kind == MC_TP_SOCKETCAN);
    CHECK(mc_tp_open(b, iface, err, sizeof err) == 0);
}

static void test_filters_and_timestamps(mc_tp_t *a, mc_tp_t *b)
{
    CHECK(mc_tp_add_filter(b, 3u, MC_CAN_NODE_MASK) == 0); /* node 3 only */
    hal_can_frame_t f, g;
    /* Non-blocking: nothing there, the call returns at once with 0. */
    CHECK(mc_tp_recv(b, &g, NULL) == 0);
    const mc_can_move_t mv = {-777, 321u};
    mc_can_enc_move(&f, 3u, &mv);
    /* Read well after it was sent: the kernel's timestamp is the arrival
     * on the bus, not when we read it. Judged by order, not by a latency
     * bound: on a loaded (emulated) machine the loopback delivery itself
     * can come late, so only what must hold on any machine is asserted:
     * not before the send began, not after we held the frame, and, on one
     * of up to five tries, before the clock read just ahead of a read that
     * found it queued. One try is not enough: a frame delivered between
     * that clock read and the read is queued with a later stamp (seen once
     * at load ~20). A stamp taken at read time is late on every try, so two
     * queued tries, none early, fail; one alone is ambiguous (load). */
    int early = 0;
    int tries_queued = 0;
    for (int attempt = 0; (attempt < 5) && (early == 0); attempt++) {
        const uint64_t t_before = mc_tp_now_us();
        CHECK(mc_tp_send(a, &f) == 0);
        const struct timespec nap = {0, 200000000L};
        (void)nanosleep(&nap, NULL);
        const uint64_t t_read = mc_tp_now_us();
        uint64_t ts = 0;
        const int queued = mc_tp_recv(b, &g, &ts);
        CHECK(queued >= 0);
        if (queued == 0) {
            CHECK(recv_wait(b, &g, &ts, 2000000) == 1);
        }
        const uint64_t t_got = mc_tp_now_us();
        CHECK(g.id == f.id && g.dlc == f.dlc && memcmp(g.data, f.data, 8) == 0);
        CHECK(ts + 1000u >= t_before && ts <= t_got + 1000u);
        if (queued == 1) {
            tries_queued++;
            early = (ts < t_read) ? 1 : 0;
        }
    }
    if (tries_queued >= 2) {
        CHECK(early == 1);
    } else if (early == 0) {
        (void)fprintf(stderr, "  (%d of 5 tries found the frame queued after the 200 ms nap: load)\n",
                      tries_queued);
    }
    /* A sender does not hear itself (CAN_RAW_RECV_OWN_MSGS is off). */
    CHECK(recv_wait(a, &g, NULL, 100000) == 0);
    /* Filtered: node 4 does not reach b; node 3 does. */
    mc_can_enc_empty(&f, MC_CAN_MSG_ENABLE, 4u);
    CHECK(mc_tp_send(a, &f) == 0);
    mc_can_enc_empty(&f, MC_CAN_MSG_DISABLE, 3u);
    CHECK(mc_tp_send(a, &f) == 0);
    CHECK(recv_wait(b, &g, NULL, 2000000) == 1);
    CHECK(g.id == mc_can_id(MC_CAN_MSG_DISABLE, 3u) && g.dlc == 0u);
    CHECK(recv_wait(b, &g, NULL, 100000) == 0);
}

/* Extended ids, remote frames and error frames are not the protocol's:
 * never delivered; the data frame after them is. */
static void test_foreign_frames(const char *iface, mc_tp_t *a)
{
    const int raw = raw_open(iface);
    CHECK(raw >= 0);
    if (raw < 0) {
        return;
    }
    const int rx = raw_open(iface);
    const can_err_mask_t all = CAN_ERR_MASK;
    CHECK(rx >= 0 && setsockopt(rx, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all, sizeof all) == 0);
    CHECK(raw_send(raw, 0x123u | CAN_EFF_FLAG, 8u) == 0);
    CHECK(raw_send(raw, 0x051u | CAN_RTR_FLAG, 0u) == 0);
    /* An error frame (vcan passes it as any other frame): a receiver that
     * asks for them sees it; the transport must not hand it on. */
    CHECK(raw_send(raw, CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC) == 0);
    CHECK(raw_send(raw, 0x051u, 8u) == 0);
    hal_can_frame_t g;
    CHECK(recv_wait(a, &g, NULL, 2000000) == 1);
    CHECK(g.id == 0x051u && g.dlc == 8u);
    CHECK(recv_wait(a, &g, NULL, 100000) == 0);
    if (rx >= 0) {
        int seen_err = 0;
        for (int i = 0; i < 8; ++i) {
            struct can_frame cf;
            const ssize_t r = recv(rx, &cf, sizeof cf, MSG_DONTWAIT);
            if (r == (ssize_t)sizeof cf && (cf.can_id & CAN_ERR_FLAG) != 0u) {
                seen_err = 1;
            }
        }
        CHECK(seen_err == 1); /* the error frame was on the bus */
        close(rx);
    }
    close(raw);
}

static void test_burst(mc_tp_t *a, mc_tp_t *b)
{
    hal_can_frame_t f, g;
    for (uint32_t i = 0; i < 200u; ++i) {
        const hal_can_hil_enc_t e = {i, (int32_t)i};
        hal_can_hil_enc_encode(&f, 1u, &e);
        CHECK(mc_tp_send(b, &f) == 0);
    }
    uint32_t got = 0;
    uint64_t prev_ts = 0;
    uint64_t ts = 0;
    /* Each frame may take up to 10 s (a hang guard: a loaded or emulated
     * machine defers the loopback delivery), then none more may come. */
    while (got < 200u && recv_wait(a, &g, &ts, 10000000) == 1) {
        hal_can_hil_enc_t e;
        CHECK(hal_can_hil_enc_decode(&g, &e) && e.tick == got);
        CHECK(ts >= prev_ts);
        prev_ts = ts;
        got++;
    }
    CHECK(got == 200u);
    CHECK(recv_wait(a, &g, &ts, 200000) == 0);
}

/* The queued interface holds frames in its qdisc: a burst fills it and the
 * kernel refuses more (ENOBUFS). The transport must return -1 at once
 * (non-blocking), count it, and deliver what was queued. */
static void test_full_tx_queue(const char *qiface)
{
    char err[256];
    mc_tp_t q, r;
    CHECK(mc_tp_open(&q, qiface, err, sizeof err) == 0);
    CHECK(mc_tp_open(&r, qiface, err, sizeof err) == 0);
    hal_can_frame_t f, g;
    uint32_t sent = 0, refused = 0, enobufs = 0;
    for (uint32_t i = 0; i < 64u; ++i) {
        const hal_can_hil_enc_t e = {i, 0};
        hal_can_hil_enc_encode(&f, 1u, &e);
        errno = 0;
        if (mc_tp_send(&q, &f) == 0) {
            sent++;
        } else {
            refused++;
            enobufs += (errno == ENOBUFS || errno == EAGAIN) ? 1u : 0u;
        }
    }
    printf("  %s: %u frames queued, %u refused (%u ENOBUFS/EAGAIN), tx_fail %llu\n", qiface,
           sent, refused, enobufs, (unsigned long long)q.tx_fail);
    CHECK(sent >= 1u && refused >= 1u);
    CHECK(enobufs == refused);
    CHECK(q.tx_fail == refused);
    uint32_t got = 0;
    while (got < sent && recv_wait(&r, &g, NULL, 10000000) == 1) { /* 10 s: a hang guard */
        got++;
    }
    CHECK(got == sent); /* the queued ones arrive, */
    CHECK(recv_wait(&r, &g, NULL, 500000) == 0); /* none twice */
    mc_tp_close(&q);
    mc_tp_close(&r);
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: test_socketcan_tp IFACE [QUEUED_IFACE]\n");
        return 2;
    }
    const char *iface = argv[1];
    const int probe = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (probe < 0) {
        printf("SKIP: socket(AF_CAN): %s\n", strerror(errno));
        return 77;
    }
    close(probe);
    mc_tp_t a, b;
    test_open(iface, &a, &b);
    if (fails == 0) {
        test_filters_and_timestamps(&a, &b);
        test_foreign_frames(iface, &a);
        test_burst(&a, &b);
        mc_tp_close(&a);
        mc_tp_close(&b);
    }
    if (argc == 3) {
        test_full_tx_queue(argv[2]);
    }
    printf("socketcan transport on %s%s%s: %d checks, %s\n", iface, argc == 3 ? " + " : "",
           argc == 3 ? argv[2] : "", checks, fails ? "FAILED" : "ok");
    return fails ? 1 : 0;
}
