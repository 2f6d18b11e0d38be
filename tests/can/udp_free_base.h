/* SPDX-License-Identifier: MIT */
/* udp_free_base.h - a base port whose MC_TP_UDP_SLOTS loopback ports are
 * all free now, so parallel tests (and the HIL cases) never share a UDP bus;
 * shared by the CAN and abuse tests. */
#ifndef UDP_FREE_BASE_H
#define UDP_FREE_BASE_H

#include <arpa/inet.h>
#include <netinet/in.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "mc_tp.h"

/* One of n_bases bases from first_port on, in steps of 8 (spread by pid);
 * -1 if 200 tries found none free. */
static inline int udp_free_base(int first_port, unsigned n_bases)
{
    for (int attempt = 0; attempt < 200; ++attempt) {
        const int base = first_port +
                         (int)(((unsigned)getpid() + (unsigned)attempt * 7919u) % n_bases) * 8;
        int fds[MC_TP_UDP_SLOTS];
        unsigned ok = 0;
        for (unsigned i = 0; i < MC_TP_UDP_SLOTS; ++i) {
            fds[i] = socket(AF_INET, SOCK_DGRAM, 0);
            struct sockaddr_in a;
            memset(&a, 0, sizeof a);
            a.sin_family = AF_INET;
            a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            a.sin_port = htons((uint16_t)(base + (int)i));
            if (fds[i] >= 0 && bind(fds[i], (struct sockaddr *)&a, sizeof a) == 0) {
                ok++;
            }
        }
        for (unsigned i = 0; i < MC_TP_UDP_SLOTS; ++i) {
            if (fds[i] >= 0) {
                close(fds[i]);
            }
        }
        if (ok == MC_TP_UDP_SLOTS) {
            return base;
        }
    }
    return -1;
}

#endif /* UDP_FREE_BASE_H */
