/* SPDX-License-Identifier: MIT */
/*
 * test_flash_store.c - hal/stm32f4/flash_store.c against a fake FLASH
 * interface: a register model of FLASH_KEYR/SR/CR (RM0390 "Embedded flash
 * memory interface": key sequence, LOCK, SER/SNB/STRT erase, PG x32
 * programming that can only clear bits, rc_w1 error flags) over two RAM
 * sectors (the A/B halves of the store), with an operation log and
 * injected failures.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "flash_store.h"
#include "mc_params.h"
#include "stm32f446_regs.h"

#define F_REGS 0x40023C00u
#define F_SECTOR 0x08008000u   /* sector A; B follows at + F_BYTES */
#define F_BYTES 1024u
#define F_SNB 2u              /* A = 2, B = 3 */
#define F_WORDS (F_BYTES / 4u)
#define F_HDR_WORDS 3u        /* length, seq, ~seq */
#define F_LOG_MAX 256u

typedef enum { OP_UNLOCK, OP_ERASE, OP_PROG, OP_LOCK } op_kind_t;

typedef struct {
    op_kind_t kind;
    uint32_t arg; /* PROG: word index (B: + F_WORDS); ERASE: SNB */
} op_t;

typedef struct {
    uint32_t sr;
    uint32_t cr;
    bool locked;
    bool hard_locked;      /* wrong key sequence: locked until reset */
    uint32_t key_step;
    uint32_t words[2u * F_WORDS]; /* A then B */
    op_t log[F_LOG_MAX];
    uint32_t n_log;
    uint32_t bad_writes;   /* CR written while locked, PG sequence errors */
    uint32_t over_programmed; /* PG on a word that was not erased */
    uint32_t erase_cr;
    uint32_t max_prog_timeout_us;
    uint32_t erase_timeout_us;
    uint32_t last_timeout_us;
    /* injected failures */
    uint32_t erase_err;    /* SR bits raised by the erase */
    bool erase_hangs;      /* BSY never clears */
    int32_t prog_fail_at;  /* word index whose PG raises PGPERR, -1 none */
    int32_t stuck_word;    /* word with bit 0 stuck at 0 after erase, -1 none */
    bool erase_pending;
    uint32_t flushes;
    uint32_t log_at_flush;  /* n_log when the cache was flushed */
    bool guard_open;        /* erase_guard(true) seen, (false) not yet */
    uint32_t guard_calls;
    uint32_t strt_unguarded; /* STRT written with the watchdog not widened */
} fake_t;

static fake_t fk;

static void log_op(op_kind_t k, uint32_t arg)
{
    assert_true(fk.n_log < F_LOG_MAX);
    fk.log[fk.n_log].kind = k;
    fk.log[fk.n_log].arg = arg;
    fk.n_log++;
}

static uint32_t fake_rd(void *hw, uint32_t addr)
{
    assert_ptr_equal(hw, &fk);
    if (addr == (F_REGS + FLASH_SR_OFF)) {
        return fk.sr;
    }
    if (addr == (F_REGS + FLASH_CR_OFF)) {
        return fk.cr | (fk.locked ? FLASH_CR_LOCK : 0u);
    }
    fail_msg("read of unexpected address 0x%08x", (unsigned)addr);
    return 0u;
}

static void fake_erase(void)
{
    fk.erase_cr = fk.cr;
    const uint32_t snb = (fk.cr & FLASH_CR_SNB_MASK) >> FLASH_CR_SNB_POS;
    if (((fk.cr & FLASH_CR_SER) == 0u) || ((fk.cr & 0x300u) != FLASH_CR_PSIZE_X32) ||
        ((fk.cr & FLASH_CR_PG) != 0u)) {
        fk.sr |= FLASH_SR_PGSERR;
        return;
    }
    log_op(OP_ERASE, snb);
    if (fk.erase_err != 0u) {
        fk.sr |= fk.erase_err;
        return;
    }
    if ((snb == F_SNB) || (snb == (F_SNB + 1u))) {
        const uint32_t base = (snb - F_SNB) * F_WORDS;
        for (uint32_t i = 0u; i < F_WORDS; ++i) {
            fk.words[base + i] = 0xFFFFFFFFu;
        }
        if (fk.stuck_word >= 0) {
            fk.words[base + (uint32_t)fk.stuck_word] &= ~1u;
        }
    }
    fk.erase_pending = true;
}

static void fake_wr(void *hw, uint32_t addr, uint32_t v)
{
    assert_ptr_equal(hw, &fk);
    if (addr == (F_REGS + FLASH_KEYR_OFF)) {
        if ((v == FLASH_KEY1) && (fk.key_step == 0u) && !fk.hard_locked) {
            fk.key_step = 1u;
        } else if ((v == FLASH_KEY2) && (fk.key_step == 1u)) {
            fk.key_step = 0u;
            fk.locked = false;
            log_op(OP_UNLOCK, 0u);
        } else {
            fk.hard_locked = true; /* RM0390: a wrong sequence locks until reset */
            fk.locked = true;
        }
    } else if (addr == (F_REGS + FLASH_SR_OFF)) {
        fk.sr &= ~v; /* rc_w1 */
    } else if (addr == (F_REGS + FLASH_CR_OFF)) {
        if (fk.locked) {
            fk.bad_writes++;
            return;
        }
        if ((v & FLASH_CR_LOCK) != 0u) {
            fk.locked = true;
            fk.cr = 0u;
            log_op(OP_LOCK, 0u);
            return;
        }
        fk.cr = v & ~FLASH_CR_STRT;
        if ((v & FLASH_CR_STRT) != 0u) {
            if (!fk.guard_open) {
                fk.strt_unguarded++;
            }
            fake_erase();
        }
    } else if ((addr >= F_SECTOR) && (addr < (F_SECTOR + (2u * F_BYTES)))) {
        const uint32_t i = (addr - F_SECTOR) / 4u;
        if (fk.locked || ((fk.cr & FLASH_CR_PG) == 0u) || ((addr % 4u) != 0u) ||
            ((fk.cr & 0x300u) != FLASH_CR_PSIZE_X32)) {
            fk.bad_writes++;
            fk.sr |= FLASH_SR_PGSERR;
            return;
        }
        log_op(OP_PROG, i);
        if ((int32_t)i == fk.prog_fail_at) {
            fk.sr |= FLASH_SR_PGPERR;
            return;
        }
        if (fk.words[i] != 0xFFFFFFFFu) {
            fk.over_programmed++;
        }
        fk.words[i] &= v; /* programming only clears bits */
    } else {
        fail_msg("write of unexpected address 0x%08x", (unsigned)addr);
    }
}

static uint32_t fake_wait(void *hw, uint32_t timeout_us)
{
    assert_ptr_equal(hw, &fk);
    fk.last_timeout_us = timeout_us;
    if (fk.erase_pending) {
        fk.erase_pending = false;
        fk.erase_timeout_us = timeout_us;
        if (fk.erase_hangs) {
            return fk.sr | FLASH_SR_BSY;
        }
    } else if ((fk.cr & FLASH_CR_PG) != 0u) {
        if (timeout_us > fk.max_prog_timeout_us) {
            fk.max_prog_timeout_us = timeout_us;
        }
    } else {
        /* idle check before an operation */
    }
    return fk.sr;
}

static void fake_flush(void *hw)
{
    assert_ptr_equal(hw, &fk);
    fk.flushes++;
    fk.log_at_flush = fk.n_log;
}

/* The watchdog must be widened before STRT: nothing runs during the erase. */
static void fake_guard(void *hw, bool begin)
{
    assert_ptr_equal(hw, &fk);
    assert_true(begin != fk.guard_open); /* strictly open, close, open, ... */
    fk.guard_open = begin;
    fk.guard_calls++;
}

static flash_store_t fs;
static hal_store_t st;

static int setup(void **state)
{
    (void)state;
    memset(&fk, 0, sizeof fk);
    fk.locked = true; /* reset value of FLASH_CR.LOCK */
    fk.prog_fail_at = -1;
    fk.stuck_word = -1;
    for (uint32_t i = 0u; i < (2u * F_WORDS); ++i) {
        fk.words[i] = 0xFFFFFFFFu;
    }
    const flash_store_hw_t hw = {
        .rd = fake_rd,
        .wr = fake_wr,
        .wait = fake_wait,
        .flush = fake_flush,
        .erase_guard = fake_guard,
        .hw = &fk,
        .regs = F_REGS,
        .sector_addr = {F_SECTOR, F_SECTOR + F_BYTES},
        .map = {(const uint8_t *)&fk.words[0], (const uint8_t *)&fk.words[F_WORDS]},
        .sector_bytes = F_BYTES,
        .sector = {F_SNB, F_SNB + 1u},
    };
    flash_store_init(&fs, &st, &hw);
    return 0;
}

static void some_params(mc_params_t *p)
{
    mc_params_default(p);
    p->v[MC_CAN_P_LAMBDA] = 31.5f;
    p->v[MC_CAN_P_NODE_ID] = 7.0f;
    p->v[MC_CAN_P_TEL_RATE] = 250.0f;
}

static uint32_t count_ops(op_kind_t k)
{
    uint32_t n = 0u;
    for (uint32_t i = 0u; i < fk.n_log; ++i) {
        n += (fk.log[i].kind == k) ? 1u : 0u;
    }
    return n;
}

static void test_erased_sector_is_empty(void **state)
{
    (void)state;
    mc_params_t p;
    assert_int_equal(mc_params_load(&st, &p), MC_CAN_PSRC_EMPTY);
    mc_params_t d;
    mc_params_default(&d);
    assert_memory_equal(&p, &d, sizeof p);
    assert_int_equal(fk.n_log, 0u); /* reading never touches the registers */
}

static void test_save_sequence_and_round_trip(void **state)
{
    (void)state;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), 0);

    /* First save into sector A: seq 1, ~seq, the record, then the length
     * word (the commit) last. */
    const uint32_t rec_words = (MC_PARAMS_RECORD_BYTES + 3u) / 4u;
    const uint32_t words = F_HDR_WORDS + rec_words;
    assert_int_equal(fk.n_log, 3u + words);
    assert_int_equal(fk.log[0].kind, OP_UNLOCK);
    assert_int_equal(fk.log[1].kind, OP_ERASE);
    assert_int_equal(fk.log[1].arg, F_SNB);
    for (uint32_t i = 0u; i < (words - 1u); ++i) {
        assert_int_equal(fk.log[2u + i].kind, OP_PROG);
        assert_int_equal(fk.log[2u + i].arg, 1u + i); /* seq, ~seq, record in order */
    }
    assert_int_equal(fk.log[1u + words].kind, OP_PROG);
    assert_int_equal(fk.log[1u + words].arg, 0u); /* length word last */
    assert_int_equal(fk.words[1], 1u);
    assert_int_equal(fk.words[2], ~1u);
    assert_int_equal(fk.log[fk.n_log - 1u].kind, OP_LOCK);
    assert_true(fk.locked);
    assert_int_equal(fk.flushes, 1u);           /* once, after the lock */
    assert_int_equal(fk.log_at_flush, fk.n_log);
    assert_int_equal(fk.bad_writes, 0u);
    assert_int_equal(fk.over_programmed, 0u);
    assert_int_equal(fk.erase_cr & FLASH_CR_SNB_MASK, F_SNB << FLASH_CR_SNB_POS);
    assert_int_equal(fk.erase_timeout_us, FLASH_STORE_ERASE_TIMEOUT_US);
    assert_int_equal(fk.max_prog_timeout_us, FLASH_STORE_PROG_TIMEOUT_US);
    assert_int_equal(fk.words[0], MC_PARAMS_RECORD_BYTES);
    assert_int_equal(fk.strt_unguarded, 0u); /* watchdog widened before STRT */
    assert_int_equal(fk.guard_calls, 2u);    /* and restored after the erase */
    assert_false(fk.guard_open);

    mc_params_t q;
    memset(&q, 0, sizeof q);
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
    assert_memory_equal(&q, &p, sizeof p);
}

static void test_saves_alternate_sectors(void **state)
{
    (void)state;
    mc_params_t p;
    some_params(&p);
    for (uint32_t n = 1u; n <= 4u; ++n) {
        p.v[MC_CAN_P_LAMBDA] = 10.0f * (float)n; /* in range (10 .. 500 rad/s) */
        const uint32_t log0 = fk.n_log;
        assert_int_equal(mc_params_save(&st, &p), 0);
        /* A, B, A, B: never the sector holding the newest record. */
        assert_int_equal(fk.log[log0 + 1u].kind, OP_ERASE);
        assert_int_equal(fk.log[log0 + 1u].arg, F_SNB + ((n + 1u) % 2u));
        const uint32_t base = ((n + 1u) % 2u) * F_WORDS;
        assert_int_equal(fk.words[base + 1u], n);
        mc_params_t q;
        assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
        assert_true(q.v[MC_CAN_P_LAMBDA] == 10.0f * (float)n);
    }
    assert_int_equal(count_ops(OP_ERASE), 4u);
    assert_int_equal(fk.over_programmed, 0u);
}

static void test_sequence_wraps(void **state)
{
    (void)state;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), 0);  /* A: seq 1 */
    /* Pretend A holds seq 0xFFFFFFFF: the next goes to B as seq 0, which
     * is newer in modular order. */
    fk.words[1] = 0xFFFFFFFFu;
    fk.words[2] = 0u;
    p.v[MC_CAN_P_LAMBDA] = 77.0f;
    assert_int_equal(mc_params_save(&st, &p), 0);
    assert_int_equal(fk.words[F_WORDS + 1u], 0u);
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
    assert_true(q.v[MC_CAN_P_LAMBDA] == 77.0f);
}

static void test_corrupt_record_gives_defaults(void **state)
{
    (void)state;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), 0);
    fk.words[F_HDR_WORDS + 3u] ^= 0x00010000u; /* one bit of a stored value */
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_CORRUPT);
    mc_params_t d;
    mc_params_default(&d);
    assert_memory_equal(&q, &d, sizeof q);
}

static void test_uncommitted_save_keeps_the_old_record(void **state)
{
    (void)state;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), 0); /* in A */
    /* A save into B cut before its length word: header and record there,
     * no commit. */
    fk.words[F_WORDS + 1u] = 2u;
    fk.words[F_WORDS + 2u] = ~2u;
    fk.words[F_WORDS + 3u] = 0x12345678u;
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
    assert_memory_equal(&q, &p, sizeof p);
    /* A torn header (seq and ~seq do not match) does not count either. */
    fk.words[F_WORDS] = MC_PARAMS_RECORD_BYTES;
    fk.words[F_WORDS + 2u] = ~7u;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
    assert_memory_equal(&q, &p, sizeof p);
}

static void test_foreign_bytes_read_corrupt(void **state)
{
    (void)state;
    /* Another program's bytes in the sectors: not empty, not a record. */
    fk.words[0] = 0x20001000u;
    fk.words[F_WORDS] = 0x08000411u;
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_CORRUPT);
}

static void test_length_beyond_sector_reads_corrupt(void **state)
{
    (void)state;
    fk.words[0] = F_BYTES; /* more than the sector holds after the header */
    fk.words[1] = 1u;
    fk.words[2] = ~1u;
    uint8_t buf[8];
    /* Damaged, not unreadable: the bytes are handed over and fail the check. */
    assert_int_equal(st.read(st.ctx, buf, sizeof buf), (int)sizeof buf);
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_CORRUPT);
}

static void test_erase_error(void **state)
{
    (void)state;
    fk.erase_err = FLASH_SR_WRPERR;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), -1);
    assert_int_equal(count_ops(OP_PROG), 0u);
    assert_int_equal(fk.log[fk.n_log - 1u].kind, OP_LOCK);
    assert_true(fk.locked);
    assert_true((fs.last_sr & FLASH_SR_WRPERR) != 0u);
    assert_false(fk.guard_open); /* a failed erase restores the window too */
    /* The flag is left set; the next save clears it and succeeds. */
    fk.erase_err = 0u;
    assert_int_equal(mc_params_save(&st, &p), 0);
    assert_int_equal(fk.sr & FLASH_SR_ERRORS, 0u);
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
}

static void test_program_error_stops_and_locks(void **state)
{
    (void)state;
    mc_params_t p0;
    some_params(&p0);
    assert_int_equal(mc_params_save(&st, &p0), 0); /* in A */
    fk.prog_fail_at = (int32_t)(F_WORDS + 3u);      /* B's first record word */
    mc_params_t p = p0;
    p.v[MC_CAN_P_RHO] = 2.0f;
    const uint32_t progs = count_ops(OP_PROG);
    assert_int_equal(mc_params_save(&st, &p), -1);
    assert_int_equal(count_ops(OP_PROG) - progs, 3u); /* seq, ~seq, word 3, nothing after */
    assert_int_equal(fk.log[fk.n_log - 1u].kind, OP_LOCK);
    assert_true(fk.locked);
    assert_true((fs.last_sr & FLASH_SR_PGPERR) != 0u);
    assert_false(fk.guard_open);
    /* Never committed: the record saved before still loads. */
    mc_params_t q;
    assert_int_equal(mc_params_load(&st, &q), MC_CAN_PSRC_STORED);
    assert_memory_equal(&q, &p0, sizeof q);
}

static void test_busy_timeout(void **state)
{
    (void)state;
    fk.erase_hangs = true;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), -1);
    assert_int_equal(count_ops(OP_PROG), 0u);
    assert_true((fs.last_sr & FLASH_SR_BSY) != 0u);
}

static void test_unlock_refused(void **state)
{
    (void)state;
    fk.hard_locked = true;
    mc_params_t p;
    some_params(&p);
    assert_int_equal(mc_params_save(&st, &p), -1);
    assert_int_equal(count_ops(OP_ERASE), 0u);
    assert_int_equal(count_ops(OP_PROG), 0u);
}

static void test_verify_catches_bad_cell(void **state)
{
    (void)state;
    fk.stuck_word = (int32_t)F_HDR_WORDS; /* a bit that will not erase, under record byte 0 */
    mc_params_t p;
    some_params(&p);
    uint8_t rec[MC_PARAMS_RECORD_BYTES];
    mc_params_pack(&p, rec);
    assert_true((rec[0] & 1u) != 0u); /* 'M' of the magic: the bit must be 1 */
    assert_int_equal(mc_params_save(&st, &p), -1);
    assert_true(fk.locked);
}

static void test_oversized_record_rejected(void **state)
{
    (void)state;
    uint8_t big[F_BYTES];
    memset(big, 0x5A, sizeof big);
    assert_int_equal(st.write(st.ctx, big, F_BYTES - 11u), -1); /* header takes 12 */
    assert_int_equal(fk.n_log, 0u);
    assert_int_equal(st.write(st.ctx, big, 0u), -1);
}

static void test_unaligned_length_pads_with_erased_bytes(void **state)
{
    (void)state;
    const uint8_t rec[5] = {1u, 2u, 3u, 4u, 5u};
    assert_int_equal(st.write(st.ctx, rec, 5u), 0);
    assert_int_equal(fk.words[0], 5u);
    assert_int_equal(fk.words[3], 0x04030201u);
    assert_int_equal(fk.words[4], 0xFFFFFF05u);
    uint8_t back[8];
    assert_int_equal(st.read(st.ctx, back, sizeof back), 5);
    assert_memory_equal(back, rec, 5u);
    assert_int_equal(st.read(st.ctx, back, 2u), 2); /* never more than asked */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_erased_sector_is_empty, setup),
        cmocka_unit_test_setup(test_save_sequence_and_round_trip, setup),
        cmocka_unit_test_setup(test_saves_alternate_sectors, setup),
        cmocka_unit_test_setup(test_sequence_wraps, setup),
        cmocka_unit_test_setup(test_corrupt_record_gives_defaults, setup),
        cmocka_unit_test_setup(test_uncommitted_save_keeps_the_old_record, setup),
        cmocka_unit_test_setup(test_foreign_bytes_read_corrupt, setup),
        cmocka_unit_test_setup(test_length_beyond_sector_reads_corrupt, setup),
        cmocka_unit_test_setup(test_erase_error, setup),
        cmocka_unit_test_setup(test_program_error_stops_and_locks, setup),
        cmocka_unit_test_setup(test_busy_timeout, setup),
        cmocka_unit_test_setup(test_unlock_refused, setup),
        cmocka_unit_test_setup(test_verify_catches_bad_cell, setup),
        cmocka_unit_test_setup(test_oversized_record_rejected, setup),
        cmocka_unit_test_setup(test_unaligned_length_pads_with_erased_bytes, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
