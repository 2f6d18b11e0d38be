/* SPDX-License-Identifier: MIT */
/*
 * Abuse cases of the host transports and the file store (issue 16.1, 16.4):
 * the UDP bus's node filter under a flood, malformed datagrams, and store
 * paths that are too long, FIFOs, directories, unreadable, or that make a
 * save fail. Plain C (exit status), no timing: every wait is for data that
 * was already sent.
 * usage: test_abuse_files WORKDIR
 */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mc_can.h"
#include "mc_tp.h"
#include "udp_free_base.h"
#include "store_file.h"

static int fails;
#define CHECK(c)                                                                   \
    do {                                                                           \
        if (!(c)) {                                                                \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #c);  \
            fails++;                                                               \
        }                                                                          \
    } while (0)

static int free_base(void)
{
    return udp_free_base(50000, 1500u);
}

/* Drain everything already queued (bounded: the socket holds what was sent). */
static unsigned drain(mc_tp_t *rx, unsigned *own, uint32_t node)
{
    unsigned n = 0;
    hal_can_frame_t f;
    for (int idle = 0; idle < 3;) {
        const int r = mc_tp_recv(rx, &f, NULL);
        if (r == 1) {
            n++;
            if (mc_can_rx_for_node(node, f.id)) {
                (*own)++;
            }
            idle = 0;
        } else if (mc_tp_wait(rx, 200000) == 0) {
            idle++;
        }
    }
    return n;
}

static void test_udp_filter_and_bad_datagrams(void)
{
    const int base = free_base();
    CHECK(base > 0);
    char iface[32];
    (void)snprintf(iface, sizeof iface, "udp:%d", base);
    mc_tp_t rx, tx;
    char err[256];
    CHECK(mc_tp_open(&rx, iface, err, sizeof err) == 0);
    CHECK(mc_tp_open(&tx, iface, err, sizeof err) == 0);
    CHECK(mc_tp_filter_node(&rx, 3u) == 0);
    CHECK(mc_tp_filter_node(&rx, 0u) == -1);
    /* 2000 frames: 9 of 10 foreign (other nodes, the broadcast of other
     * messages), 1 of 10 for node 3, plus broadcast disables. */
    unsigned sent_own = 0;
    for (unsigned i = 0; i < 2000u; ++i) {
        hal_can_frame_t f;
        memset(&f, 0, sizeof f);
        if (i % 10u == 0u) {
            f.id = mc_can_id(MC_CAN_MSG_HOST_HB, 3u);
            sent_own++;
        } else if (i % 97u == 0u) {
            f.id = mc_can_id(MC_CAN_MSG_DISABLE, MC_CAN_NODE_BROADCAST);
            sent_own++;
        } else {
            f.id = ((i % 0x7Fu) << 4) | (4u + i % 12u);
            if (i % 13u == 0u) {
                f.id = mc_can_id(MC_CAN_MSG_ENABLE, MC_CAN_NODE_BROADCAST);
            }
        }
        f.dlc = 0;
        CHECK(mc_tp_send(&tx, &f) == 0);
        /* Keep the socket buffer from overflowing: read as we go. */
        if (i % 200u == 199u) {
            unsigned own = 0;
            const unsigned got = drain(&rx, &own, 3u);
            CHECK(got == own);
            sent_own -= own;
        }
    }
    unsigned own = 0;
    const unsigned got = drain(&rx, &own, 3u);
    CHECK(got == own);
    CHECK(own == sent_own);
    CHECK(rx.rx_filtered > 1500u);
    CHECK(rx.rx_bad == 0u);

    /* Malformed datagrams straight to the receiver's port. */
    const int raw = socket(AF_INET, SOCK_DGRAM, 0);
    struct sockaddr_in dst;
    memset(&dst, 0, sizeof dst);
    dst.sin_family = AF_INET;
    dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    dst.sin_port = htons(rx.udp_own);
    uint8_t w[80];
    memset(w, 0, sizeof w);
    const uint32_t id = mc_can_id(MC_CAN_MSG_DISABLE, 3u);
    w[0] = (uint8_t)id;
    w[1] = (uint8_t)(id >> 8);
    const size_t lens[] = {17u, 15u, 0u, 72u, 24u};
    for (size_t i = 0; i < sizeof lens / sizeof lens[0]; ++i) {
        CHECK(sendto(raw, w, lens[i], 0, (struct sockaddr *)&dst, sizeof dst) == (ssize_t)lens[i]);
    }
    w[4] = 9; /* dlc above 8 */
    CHECK(sendto(raw, w, 16, 0, (struct sockaddr *)&dst, sizeof dst) == 16);
    w[4] = 0;
    w[2] = 1; /* id above 0x7FF */
    CHECK(sendto(raw, w, 16, 0, (struct sockaddr *)&dst, sizeof dst) == 16);
    w[2] = 0; /* and one good frame last */
    CHECK(sendto(raw, w, 16, 0, (struct sockaddr *)&dst, sizeof dst) == 16);
    own = 0;
    CHECK(drain(&rx, &own, 3u) == 1u);
    CHECK(rx.rx_bad == 7u);
    close(raw);
    mc_tp_close(&rx);
    mc_tp_close(&tx);
}

static void test_store_paths(const char *dir)
{
    store_file_t sf;
    mc_store_t st;
    char err[700];
    char path[1200];
    /* Too long: refused with the limit, never cut. */
    memset(path, 'a', sizeof path);
    path[600] = '\0';
    CHECK(store_file_init(&sf, &st, path, err, sizeof err) == -1);
    CHECK(strstr(err, "507") != NULL);
    /* Exactly the limit is fine (the file need not exist). */
    const size_t dl = strlen(dir);
    memset(path, 'b', sizeof path);
    memcpy(path, dir, dl);
    path[dl] = '/';
    path[STORE_FILE_PATH_MAX] = '\0';
    CHECK(store_file_init(&sf, &st, path, err, sizeof err) == 0);
    /* A FIFO, a directory and a device are refused at once. */
    (void)snprintf(path, sizeof path, "%s/fifo", dir);
    (void)unlink(path);
    CHECK(mkfifo(path, 0600) == 0);
    CHECK(store_file_init(&sf, &st, path, err, sizeof err) == -1);
    CHECK(strstr(err, "FIFO") != NULL);
    CHECK(store_file_init(&sf, &st, dir, err, sizeof err) == -1);
    CHECK(strstr(err, "directory") != NULL);
    CHECK(store_file_init(&sf, &st, "/dev/null", err, sizeof err) == -1);
    CHECK(strstr(err, "device") != NULL);

    /* A regular store: save, load. */
    (void)snprintf(path, sizeof path, "%s/params.bin", dir);
    (void)unlink(path);
    CHECK(store_file_init(&sf, &st, path, err, sizeof err) == 0);
    mc_params_t p, q;
    mc_params_default(&p);
    CHECK(mc_params_load(&st, &q) == MC_CAN_PSRC_EMPTY);
    CHECK(mc_params_save(&st, &p) == 0);
    CHECK(mc_params_load(&st, &q) == MC_CAN_PSRC_STORED);

    /* The store path turns into a directory: SAVE fails, PATH.tmp is gone,
     * and the next read reports the store unreadable (not "no record"). */
    CHECK(unlink(path) == 0);
    CHECK(mkdir(path, 0700) == 0);
    CHECK(mc_params_save(&st, &p) == -1);
    char tmp[1300];
    (void)snprintf(tmp, sizeof tmp, "%s.tmp", path);
    struct stat sb;
    CHECK(stat(tmp, &sb) != 0 && errno == ENOENT);
    CHECK(mc_params_load(&st, &q) == MC_CAN_PSRC_UNREADABLE);
    CHECK(rmdir(path) == 0);

    /* A FIFO put there after start-up: read does not hang, reports unreadable. */
    CHECK(mkfifo(path, 0600) == 0);
    CHECK(mc_params_load(&st, &q) == MC_CAN_PSRC_UNREADABLE);
    CHECK(mc_params_save(&st, &p) == -1);
    CHECK(stat(tmp, &sb) != 0);
    CHECK(unlink(path) == 0);

    /* A path through a regular file (ENOTDIR): unreadable, and save fails clean. */
    (void)snprintf(path, sizeof path, "%s/params.bin", dir);
    CHECK(mc_params_save(&st, &p) == 0);
    char sub[1300];
    (void)snprintf(sub, sizeof sub, "%s/x", path);
    store_file_t sf2;
    mc_store_t st2;
    CHECK(store_file_init(&sf2, &st2, sub, err, sizeof err) == 0);
    CHECK(mc_params_load(&st2, &q) == MC_CAN_PSRC_UNREADABLE);
    CHECK(mc_params_save(&st2, &p) == -1);
    /* A damaged record is corrupt, not unreadable. */
    FILE *f = fopen(path, "r+b");
    CHECK(f != NULL);
    if (f != NULL) {
        (void)fseek(f, 10, SEEK_SET);
        (void)fputc(0x5A, f);
        (void)fclose(f);
    }
    CHECK(mc_params_load(&st, &q) == MC_CAN_PSRC_CORRUPT);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_abuse_files WORKDIR\n");
        return 2;
    }
    (void)mkdir(argv[1], 0700);
    test_udp_filter_and_bad_datagrams();
    test_store_paths(argv[1]);
    if (fails != 0) {
        fprintf(stderr, "test_abuse_files: %d checks failed\n", fails);
        return 1;
    }
    printf("test_abuse_files: all checks passed\n");
    return 0;
}
