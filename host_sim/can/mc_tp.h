/* SPDX-License-Identifier: MIT */
/*
 * mc_tp.h - host CAN transports behind one interface.
 *
 * The interface name picks the transport; code above cannot tell them apart:
 *   "can0", "vcan0", ...  SocketCAN raw socket (AF_CAN, CAN_RAW): kernel
 *                         filters, non-blocking, SO_TIMESTAMP receive times.
 *   "udp:PORT"            loopback bus for kernels without AF_CAN: each
 *                         process binds the first free UDP port of
 *                         127.0.0.1:PORT .. PORT+MC_TP_UDP_SLOTS-1 and sends
 *                         every frame to all other ports of the range
 *                         (never to itself, like SocketCAN without
 *                         CAN_RAW_RECV_OWN_MSGS). The datagram is the 16-byte
 *                         struct can_frame layout: u32 id LE, u8 dlc,
 *                         3 pad bytes, 8 data bytes. Same SO_TIMESTAMP path.
 *                         A datagram of any other length (even one that
 *                         starts with a valid frame) is dropped and counted
 *                         in rx_bad, as is a dlc above 8 or an id above 0x7FF.
 * Only 127.0.0.1 is ever addressed.
 */
#ifndef MC_TP_H
#define MC_TP_H

#include <stddef.h>
#include <stdint.h>
#include "hal.h"

#define MC_TP_UDP_SLOTS 8u
#define MC_TP_MAX_FILTERS 4u
#define MC_TP_FRAME_BYTES 16u

/* mc_tp_open result when the kernel has no AF_CAN (tests skip on it). */
#define MC_TP_UNSUPPORTED (-2)

typedef enum { MC_TP_SOCKETCAN = 0, MC_TP_UDP = 1 } mc_tp_kind_t;

typedef struct {
    uint32_t id;
    uint32_t mask;
} mc_tp_filter_t;

typedef struct {
    mc_tp_kind_t kind;
    int fd;
    uint16_t udp_base;
    uint16_t udp_own;
    uint32_t n_filters;
    mc_tp_filter_t filters[MC_TP_MAX_FILTERS];
    uint64_t tx_frames;
    uint64_t tx_fail;       /* send refused (buffer full, no peer socket) */
    uint64_t rx_frames;
    uint64_t rx_bad;        /* datagrams/frames that are not one classic frame */
    uint64_t rx_filtered;   /* frames the software filter dropped (UDP bus) */
} mc_tp_t;

/* 0 on success; -1 (message in err) on failure; MC_TP_UNSUPPORTED when a
 * SocketCAN name was given and socket(AF_CAN, ...) fails. */
int mc_tp_open(mc_tp_t *tp, const char *iface, char *err, size_t errlen);
void mc_tp_close(mc_tp_t *tp);

/* Accept only frames with (id & mask) == (f.id & mask) for one of the
 * filters added (none added: all frames). Returns -1 when full. */
int mc_tp_add_filter(mc_tp_t *tp, uint32_t id, uint32_t mask);

/* Replace the filters by what drive `node` must receive (mc_can.h
 * mc_can_node_rules, hal.h hal_can_set_filter): (id & 0x00F) == node, and the broadcast
 * disable 0x010. 0, or -1 for a node outside 1..15 or a kernel error. */
int mc_tp_filter_node(mc_tp_t *tp, uint32_t node);

/* Non-blocking send: 0 sent, -1 dropped (counted in tx_fail). */
int mc_tp_send(mc_tp_t *tp, const hal_can_frame_t *f);

/* Non-blocking receive: 1 frame (ts_us: kernel receive time, CLOCK_REALTIME
 * microseconds; may be NULL), 0 nothing waiting, -1 error. */
int mc_tp_recv(mc_tp_t *tp, hal_can_frame_t *f, uint64_t *ts_us);

/* Wait up to timeout_us for a frame to be readable: 1 ready, 0 timeout. */
int mc_tp_wait(mc_tp_t *tp, int64_t timeout_us);

/* CLOCK_REALTIME in microseconds (the clock of the receive timestamps). */
uint64_t mc_tp_now_us(void);

#endif /* MC_TP_H */
