/* SPDX-License-Identifier: MIT */
/*
 * bxcan.c - hal_can_send / hal_can_recv on bxCAN1 (RM0390 "Controller area
 * network (bxCAN)").
 *
 * Bit timing (RM0390 bxCAN "Bit timing"): f_APB1 = 45 MHz, BRP + 1 = 3 ->
 * tq = 66.7 ns; bit = SYNC_SEG 1 + BS1 11 + BS2 3 = 15 tq = 1.000 us ->
 * 1 Mbit/s; sample point (1 + 11) / 15 = 80.0 %; SJW 3 tq (SJW <= BS2).
 * BS2 3 tq and SJW 3 tq instead of the 2 tq / 1 tq minimum: resynchronisation
 * can take up 200 ns of phase error per edge, and the oscillator tolerance
 * allowed by the two CAN conditions (ISO 11898-1), min(SJW / (20 * 15),
 * min(BS1, BS2) / (2 * (13 * 15 - BS2))) = min(1.0 %, 0.78 %) = 0.78 %,
 * against 0.33 % with SJW 1 / BS2 2. An 80 % sample point leaves 200 ns of
 * the bit for the loop delay of two transceivers and the cable; at 1 Mbit/s
 * the usual recommendation is 75-80 %, not the 87.5 % of slower rates.
 * On the HSI without PLL (16 MHz, init failed: boot report only): BRP + 1
 * = 1, 16 tq = 1 + 12 + 3, 81 %.
 * Receive: filter bank 0 in dual 16-bit mask mode (hal_can_set_filter;
 * inactive, i.e. nothing received, until the application sets its rules)
 * into FIFO 0: one rule per 16-bit filter (the drive's: (id & 0x00F) ==
 * node, and exactly the broadcast disable 0x010); both require RTR = 0 and
 * IDE = 0, so remote and extended frames never reach the FIFO. Other
 * nodes' traffic costs no CPU. The FIFO 0 interrupt (priority 4, below the
 * tick) moves frames into two rings that hal_can_recv pops, urgent first:
 * the frames the application calls urgent (hal_can_set_urgent; the
 * drive's state commands: disable, enable, clear_fault, move,
 * param_set, save, dac_test) into an 8-frame ring, the others (setpoint,
 * host heartbeat, param_get) into a 32-frame one, so a setpoint stream can
 * never push out a disable.
 * One producer (the ISR) and one consumer (whoever calls hal_can_recv: tick
 * or main loop, not both), so head/tail need no lock. A full ring or a
 * hardware overrun is counted (hal_can_rx_dropped).
 * Transmit: straight into a free hardware mailbox (3, sent in request order
 * with TXFP = 1); HAL_ERR_BUSY when all three are pending.
 */
#include <stddef.h>

#include "hal.h"
#include "hal_stm32f4.h"
#include "nucleo_f446re.h"
#include "stm32f4_gpio.h"

#define CAN_RX_RING 32u           /* power of two; > 21 frames per 1 ms tick at 1 Mbit/s */
#define CAN_RX_URGENT 8u          /* power of two */
#define CAN_SPIN_LIMIT 1000000u   /* polls of INAK before giving up */

typedef struct {
    hal_can_frame_t ring[CAN_RX_RING];
    hal_can_frame_t urgent[CAN_RX_URGENT];
    volatile uint8_t head;       /* written by the ISR only */
    volatile uint8_t tail;       /* written by the consumer only */
    volatile uint8_t u_head;     /* urgent ring, same roles */
    volatile uint8_t u_tail;
    volatile uint32_t dropped;   /* ring full, unsupported frame or FIFO overrun */
    volatile hal_can_urgent_fn_t is_urgent; /* the application's class (hal_can_set_urgent) */
} bxcan_state_t;

static bxcan_state_t bxcan;

static bool wait_inak(bool set)
{
    for (uint32_t i = 0; i < CAN_SPIN_LIMIT; ++i) {
        if (((CAN_MSR & CAN_MSR_INAK) != 0u) == set) {
            return true;
        }
    }
    return false;
}

uint32_t bxcan_btr(uint32_t pclk1_hz)
{
    /* BRP, TS1 and TS2, SJW hold the value minus one. */
    const bool pll = (pclk1_hz == BOARD_PCLK1_HZ);
    const uint32_t brp = pll ? (uint32_t)2u : (uint32_t)0u;
    const uint32_t ts1 = pll ? (uint32_t)10u : (uint32_t)11u;
    return (brp << CAN_BTR_BRP_POS) | (ts1 << CAN_BTR_TS1_POS) | ((uint32_t)2u << CAN_BTR_TS2_POS) |
           ((uint32_t)2u << CAN_BTR_SJW_POS);
}

bool bxcan_init(uint32_t pclk1_hz)
{
    RCC_APB1ENR |= RCC_APB1ENR_CAN1EN;
    (void)RCC_APB1ENR;
    gpio_af(GPIOB_BASE, PIN_CAN_RX, AF_CAN1);
    gpio_pull(GPIOB_BASE, PIN_CAN_RX, GPIO_PULL_UP);
    gpio_af(GPIOB_BASE, PIN_CAN_TX, AF_CAN1);
    /* Fast edges on TX (OSPEEDR 10): at the reset speed (low) the edge
     * takes a noticeable part of the 200 ns left after the sample point. */
    gpio_speed(GPIOB_BASE, PIN_CAN_TX, GPIO_SPEED_HIGH);

    CAN_MCR = (CAN_MCR & ~CAN_MCR_SLEEP) | CAN_MCR_INRQ;
    if (!wait_inak(true)) {
        return false;
    }
    /* Automatic bus-off recovery; transmit in request order. */
    CAN_MCR = CAN_MCR_INRQ | CAN_MCR_ABOM | CAN_MCR_TXFP;
    CAN_BTR = bxcan_btr(pclk1_hz);

    /* Bank 0 stays inactive until hal_can_set_node_filter: no frame is
     * taken before the drive knows its node id. */
    CAN_FMR |= CAN_FMR_FINIT;
    CAN_FA1R &= ~1u;
    CAN_FMR &= ~CAN_FMR_FINIT;

    CAN_IER = CAN_IER_FMPIE0;
    CAN_MCR &= ~CAN_MCR_INRQ; /* leaves init after 11 recessive bits */
    return wait_inak(false);
}

/* 16-bit filter word (RM0390 bxCAN "Identifier filtering", 16-bit scale):
 * STID[10:0] in bits 15:5, RTR bit 4, IDE bit 3, EXID[17:15] bits 2:0. */
#define FILT16_STID_POS 5u
#define FILT16_RTR ((uint32_t)1u << 4)
#define FILT16_IDE ((uint32_t)1u << 3)
#define FILT16_HI_POS 16u   /* mask mode: FxRy = mask[31:16] | id[15:0] */

hal_status_t hal_can_set_filter(const hal_can_rule_t *rules, uint32_t n)
{
    /* The checks of hal_can_rules_ok, folded into the loop (smaller). */
    if ((n > HAL_CAN_FILTER_MAX) || ((n > 0u) && (rules == NULL))) {
        return HAL_ERR_PARAM;
    }
    /* Mask mode, per 16-bit filter: mask[15:0] above id[15:0]. RTR and IDE
     * are in the mask and 0 in the id: data frames with standard ids only.
     * One rule fills both filters (the same rule twice). */
    uint32_t fr[HAL_CAN_FILTER_MAX] = {0u, 0u};
    for (uint32_t i = 0u; (i < HAL_CAN_FILTER_MAX) && (n > 0u); ++i) {
        const hal_can_rule_t *r = &rules[(i < n) ? i : 0u];
        if ((r->id > 0x7FFu) || (r->mask > 0x7FFu)) {
            return HAL_ERR_PARAM; /* nothing written yet */
        }
        const uint32_t mask = ((uint32_t)r->mask << FILT16_STID_POS) | FILT16_RTR | FILT16_IDE;
        fr[i] = (mask << FILT16_HI_POS) | ((uint32_t)r->id << FILT16_STID_POS);
    }
    /* Bank registers may change only with FINIT set and the bank inactive
     * (RM0390 bxCAN "Filter bank scale and mode configuration"). */
    CAN_FMR |= CAN_FMR_FINIT;
    CAN_FA1R &= ~1u;
    if (n > 0u) {
        CAN_FS1R &= ~1u;  /* bank 0: dual 16-bit scale (FSC0 = 0) */
        CAN_FM1R &= ~1u;  /* identifier mask mode (FBM0 = 0) */
        CAN_FFA1R &= ~1u; /* to FIFO 0 (FFA0 = 0) */
        CAN_F0R1 = fr[0];
        CAN_F0R2 = fr[1];
        CAN_FA1R |= 1u;   /* FACT0 */
    }
    CAN_FMR &= ~CAN_FMR_FINIT;
    return HAL_OK;
}

void hal_can_set_urgent(hal_can_urgent_fn_t is_urgent)
{
    bxcan.is_urgent = is_urgent;
}

uint32_t hal_can_rx_dropped(void)
{
    return bxcan.dropped;
}

hal_status_t hal_can_send(const hal_can_frame_t *frame)
{
    if ((frame == NULL) || (frame->id > 0x7FFu) || (frame->dlc > 8u)) {
        return HAL_ERR_PARAM;
    }
    const uint32_t tsr = CAN_TSR;
    if ((tsr & CAN_TSR_TME_ANY) == 0u) {
        return HAL_ERR_BUSY;
    }
    const uint32_t mb = (tsr >> CAN_TSR_CODE_POS) & 3u; /* next empty mailbox */
    const uint8_t *d = frame->data;
    CAN_TDTR(mb) = frame->dlc;
    CAN_TDLR(mb) = ((uint32_t)d[0] | ((uint32_t)d[1] << 8)) | (((uint32_t)d[2] << 16) |
                   ((uint32_t)d[3] << 24));
    CAN_TDHR(mb) = ((uint32_t)d[4] | ((uint32_t)d[5] << 8)) | (((uint32_t)d[6] << 16) |
                   ((uint32_t)d[7] << 24));
    CAN_TIR(mb) = (frame->id << CAN_RIR_STID_POS) | CAN_TIR_TXRQ;
    return HAL_OK;
}

bool hal_can_recv(hal_can_frame_t *frame)
{
    if (frame == NULL) {
        return false;
    }
    const uint8_t ut = bxcan.u_tail;
    if (ut != bxcan.u_head) {
        *frame = bxcan.urgent[ut];
        CM_DMB(); /* copy done before the slot is freed */
        bxcan.u_tail = (uint8_t)((ut + 1u) & (CAN_RX_URGENT - 1u));
        return true;
    }
    const uint8_t t = bxcan.tail;
    if (t == bxcan.head) {
        return false;
    }
    *frame = bxcan.ring[t];
    CM_DMB(); /* copy done before the slot is freed */
    bxcan.tail = (uint8_t)((t + 1u) & (CAN_RX_RING - 1u));
    return true;
}

void CAN1_RX0_IRQHandler(void)
{
    /* FIFO 0 holds at most 3 frames (RM0390 bxCAN reception: three-stage FIFOs): bounded loop. */
    for (uint32_t n = 0; (n < 3u) && ((CAN_RF0R & CAN_RF0R_FMP0_MASK) != 0u); ++n) {
        const uint32_t rir = CAN_RI0R;
        const uint32_t rdtr = CAN_RDT0R;
        const uint32_t lo = CAN_RDL0R;
        const uint32_t hi = CAN_RDH0R;
        CAN_RF0R = CAN_RF0R_RFOM0; /* release the FIFO slot */
        const uint32_t id = rir >> CAN_RIR_STID_POS;
        const hal_can_urgent_fn_t is_urgent = bxcan.is_urgent;
        const bool urgent = (is_urgent != NULL) && is_urgent(id);
        const uint8_t h = urgent ? bxcan.u_head : bxcan.head;
        const uint8_t next = urgent ? (uint8_t)((h + 1u) & (CAN_RX_URGENT - 1u))
                                    : (uint8_t)((h + 1u) & (CAN_RX_RING - 1u));
        const uint8_t tail = urgent ? bxcan.u_tail : bxcan.tail;
        if (((rir & (CAN_RIR_IDE | CAN_RIR_RTR)) != 0u) || (next == tail)) {
            bxcan.dropped++;
            continue;
        }
        hal_can_frame_t *f = urgent ? &bxcan.urgent[h] : &bxcan.ring[h];
        f->id = id;
        const uint32_t dlc = rdtr & 0xFu;
        f->dlc = (uint8_t)((dlc > 8u) ? 8u : dlc);
        for (uint32_t i = 0; i < 4u; ++i) {
            f->data[i] = (uint8_t)(lo >> (8u * i));
            f->data[4u + i] = (uint8_t)(hi >> (8u * i));
        }
        CM_DMB(); /* frame visible before head */
        if (urgent) {
            bxcan.u_head = next;
        } else {
            bxcan.head = next;
        }
    }
    if ((CAN_RF0R & CAN_RF0R_FOVR0) != 0u) {
        CAN_RF0R = CAN_RF0R_FOVR0; /* hardware overrun: frames already lost */
        bxcan.dropped++;
    }
}
