/* SPDX-License-Identifier: MIT */
/* mc_tp.c - host CAN transports behind one interface; contract in mc_tp.h. */
#include "mc_tp.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>
#include <arpa/inet.h>
#include <linux/can.h>
#include <linux/can/raw.h>

static void set_err(char *err, size_t n, const char *msg, const char *iface)
{
    if (err != NULL && n > 0u) {
        (void)snprintf(err, n, "%s '%s': %s", msg, iface, strerror(errno));
    }
}

uint64_t mc_tp_now_us(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_REALTIME, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static int common_setup(int fd)
{
    const int on = 1;
    if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) {
        return -1;
    }
    const int fl = fcntl(fd, F_GETFL, 0);
    return (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) != 0) ? -1 : 0;
}

static int open_socketcan(mc_tp_t *tp, const char *iface, char *err, size_t errlen)
{
    const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        set_err(err, errlen, "socket(AF_CAN) for", iface);
        return MC_TP_UNSUPPORTED;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    (void)snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface);
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    if (ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
        set_err(err, errlen, "no CAN interface", iface);
        close(fd);
        return -1;
    }
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0 || common_setup(fd) != 0) {
        set_err(err, errlen, "cannot bind", iface);
        close(fd);
        return -1;
    }
    tp->fd = fd;
    tp->kind = MC_TP_SOCKETCAN;
    return 0;
}

static int open_udp(mc_tp_t *tp, const char *iface, char *err, size_t errlen)
{
    char *end = NULL;
    errno = 0;
    const unsigned long base = strtoul(iface + 4, &end, 10);
    if (errno != 0 || end == iface + 4 || *end != '\0' || base < 1024u ||
        base + MC_TP_UDP_SLOTS > 65535u) {
        errno = EINVAL;
        set_err(err, errlen, "udp bus needs udp:PORT with 1024 <= PORT <= 65527, not", iface);
        return -1;
    }
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) {
        set_err(err, errlen, "socket(AF_INET) for", iface);
        return -1;
    }
    /* Frames queue here when a reader is slow: ~1 s of 1 kHz HIL traffic. */
    const int rcvbuf = 1 << 20;
    (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    for (uint32_t i = 0; i < MC_TP_UDP_SLOTS; ++i) {
        struct sockaddr_in a;
        memset(&a, 0, sizeof a);
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = htons((uint16_t)(base + i));
        if (bind(fd, (struct sockaddr *)&a, sizeof a) == 0) {
            if (common_setup(fd) != 0) {
                break;
            }
            tp->fd = fd;
            tp->kind = MC_TP_UDP;
            tp->udp_base = (uint16_t)base;
            tp->udp_own = (uint16_t)(base + i);
            return 0;
        }
    }
    set_err(err, errlen, "no free slot on udp bus", iface);
    close(fd);
    return -1;
}

int mc_tp_open(mc_tp_t *tp, const char *iface, char *err, size_t errlen)
{
    memset(tp, 0, sizeof *tp);
    tp->fd = -1;
    if (iface == NULL || iface[0] == '\0') {
        errno = EINVAL;
        set_err(err, errlen, "empty interface name", "");
        return -1;
    }
    if (strncmp(iface, "udp:", 4) == 0) {
        return open_udp(tp, iface, err, errlen);
    }
    return open_socketcan(tp, iface, err, errlen);
}

void mc_tp_close(mc_tp_t *tp)
{
    if (tp->fd >= 0) {
        close(tp->fd);
    }
    tp->fd = -1;
}

int mc_tp_add_filter(mc_tp_t *tp, uint32_t id, uint32_t mask)
{
    if (tp->n_filters >= MC_TP_MAX_FILTERS) {
        return -1;
    }
    tp->filters[tp->n_filters].id = id & mask;
    tp->filters[tp->n_filters].mask = mask;
    tp->n_filters++;
    if (tp->kind == MC_TP_SOCKETCAN) {
        struct can_filter kf[MC_TP_MAX_FILTERS];
        for (uint32_t i = 0; i < tp->n_filters; ++i) {
            kf[i].can_id = tp->filters[i].id;
            kf[i].can_mask = tp->filters[i].mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
        }
        if (setsockopt(tp->fd, SOL_CAN_RAW, CAN_RAW_FILTER, kf,
                       (socklen_t)(sizeof kf[0] * tp->n_filters)) != 0) {
            return -1;
        }
    }
    return 0;
}

int mc_tp_filter_node(mc_tp_t *tp, uint32_t node)
{
    if (node < 1u || node > 15u) {
        return -1;
    }
    tp->n_filters = 0u;
    /* disable to the broadcast node 0: (0x01 << 4) | 0 */
    if (mc_tp_add_filter(tp, 0x010u, 0x7FFu) != 0) {
        return -1;
    }
    return mc_tp_add_filter(tp, node, 0x00Fu);
}

static int passes(const mc_tp_t *tp, uint32_t id)
{
    if (tp->n_filters == 0u) {
        return 1;
    }
    for (uint32_t i = 0; i < tp->n_filters; ++i) {
        if ((id & tp->filters[i].mask) == tp->filters[i].id) {
            return 1;
        }
    }
    return 0;
}

static void to_wire(const hal_can_frame_t *f, uint8_t w[MC_TP_FRAME_BYTES])
{
    memset(w, 0, MC_TP_FRAME_BYTES);
    w[0] = (uint8_t)(f->id & 0xFFu);
    w[1] = (uint8_t)((f->id >> 8) & 0xFFu);
    w[4] = f->dlc;
    memcpy(&w[8], f->data, 8);
}

int mc_tp_send(mc_tp_t *tp, const hal_can_frame_t *f)
{
    if (f->id > 0x7FFu || f->dlc > 8u) {
        tp->tx_fail++;
        return -1;
    }
    if (tp->kind == MC_TP_SOCKETCAN) {
        struct can_frame cf;
        memset(&cf, 0, sizeof cf);
        cf.can_id = f->id;
        cf.can_dlc = f->dlc;
        memcpy(cf.data, f->data, 8);
        if (write(tp->fd, &cf, sizeof cf) != (ssize_t)sizeof cf) {
            tp->tx_fail++;
            return -1;
        }
        tp->tx_frames++;
        return 0;
    }
    uint8_t w[MC_TP_FRAME_BYTES];
    to_wire(f, w);
    struct sockaddr_in dst[MC_TP_UDP_SLOTS];
    struct iovec iov[MC_TP_UDP_SLOTS];
    struct mmsghdr mm[MC_TP_UDP_SLOTS];
    unsigned n = 0;
    for (uint32_t i = 0; i < MC_TP_UDP_SLOTS; ++i) {
        const uint16_t port = (uint16_t)(tp->udp_base + i);
        if (port == tp->udp_own) {
            continue;
        }
        memset(&dst[n], 0, sizeof dst[n]);
        dst[n].sin_family = AF_INET;
        dst[n].sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        dst[n].sin_port = htons(port);
        iov[n].iov_base = w;
        iov[n].iov_len = sizeof w;
        memset(&mm[n], 0, sizeof mm[n]);
        mm[n].msg_hdr.msg_name = &dst[n];
        mm[n].msg_hdr.msg_namelen = sizeof dst[n];
        mm[n].msg_hdr.msg_iov = &iov[n];
        mm[n].msg_hdr.msg_iovlen = 1;
        n++;
    }
    /* Unbound ports of the range just drop the datagram (ICMP errors are
     * reported on later sends as ECONNREFUSED: retry the rest once). */
    unsigned done = 0;
    for (int attempt = 0; attempt < 3 && done < n; ++attempt) {
        const int r = sendmmsg(tp->fd, &mm[done], n - done, 0);
        if (r > 0) {
            done += (unsigned)r;
        } else if (r < 0 && (errno == ECONNREFUSED || errno == EINTR)) {
            continue;
        } else if (r < 0) {
            done++; /* skip a peer we cannot reach now */
        }
    }
    tp->tx_frames++;
    return 0;
}

int mc_tp_recv(mc_tp_t *tp, hal_can_frame_t *f, uint64_t *ts_us)
{
    for (int guard = 0; guard < 64; ++guard) {
        uint8_t buf[sizeof(struct can_frame) > 16u ? sizeof(struct can_frame) : 16u];
        union {
            char b[CMSG_SPACE(sizeof(struct timeval))];
            struct cmsghdr align;
        } ctl;
        struct iovec iov = {buf, sizeof buf};
        struct msghdr mh;
        memset(&mh, 0, sizeof mh);
        mh.msg_iov = &iov;
        mh.msg_iovlen = 1;
        mh.msg_control = ctl.b;
        mh.msg_controllen = sizeof ctl.b;
        const ssize_t r = recvmsg(tp->fd, &mh, 0);
        if (r < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED) {
                return 0;
            }
            if (errno == EINTR) {
                continue;
            }
            return -1;
        }
        /* Exactly one frame: a longer datagram is truncated to buf (MSG_TRUNC),
         * a shorter one is not a frame; a CAN FD frame is longer too. */
        if (r != 16 || (mh.msg_flags & MSG_TRUNC) != 0) {
            tp->rx_bad++;
            continue;
        }
        uint32_t id;
        uint8_t dlc;
        if (tp->kind == MC_TP_SOCKETCAN) {
            struct can_frame cf;
            memcpy(&cf, buf, sizeof cf);
            if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0u) {
                continue; /* we only speak classic 11-bit data frames */
            }
            id = cf.can_id & CAN_SFF_MASK;
            dlc = cf.can_dlc;
            memcpy(f->data, cf.data, 8);
        } else {
            id = (uint32_t)buf[0] | ((uint32_t)buf[1] << 8) | ((uint32_t)buf[2] << 16) |
                 ((uint32_t)buf[3] << 24);
            dlc = buf[4];
            memcpy(f->data, &buf[8], 8);
        }
        if (id > 0x7FFu || dlc > 8u) {
            tp->rx_bad++;
            continue;
        }
        if (!passes(tp, id)) {
            tp->rx_filtered++;
            continue;
        }
        f->id = id;
        f->dlc = dlc;
        if (ts_us != NULL) {
            *ts_us = 0u;
            for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh); c != NULL; c = CMSG_NXTHDR(&mh, c)) {
                if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
                    struct timeval tv;
                    memcpy(&tv, CMSG_DATA(c), sizeof tv);
                    *ts_us = (uint64_t)tv.tv_sec * 1000000u + (uint64_t)tv.tv_usec;
                }
            }
            if (*ts_us == 0u) {
                *ts_us = mc_tp_now_us();
            }
        }
        tp->rx_frames++;
        return 1;
    }
    return 0;
}

int mc_tp_wait(mc_tp_t *tp, int64_t timeout_us)
{
    struct pollfd p = {tp->fd, POLLIN, 0};
    if (timeout_us < 0) {
        timeout_us = 0;
    }
    const struct timespec ts = {(time_t)(timeout_us / 1000000), (long)(timeout_us % 1000000) * 1000L};
    const int r = ppoll(&p, 1, &ts, NULL);
    return r > 0 ? 1 : 0;
}
