/* SPDX-License-Identifier: MIT */
/* host_sim's inline copy of a firmware function (issue 14.3: the plain
 * loop's cost) gives the very values of the function it stands for. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mc_out.h"
#include "sim_internal.h"

/* sim_dac_volts is mc_out_dac_volts to the bit, for every code. */
static void test_dac_volts_every_code(void **state)
{
    (void)state;
    for (uint32_t c = 0; c <= 0xFFFFu; ++c) {
        const double a = sim_dac_volts((uint16_t)c);
        const double b = (double)mc_out_dac_volts((uint16_t)c);
        if (memcmp(&a, &b, sizeof a) != 0) {
            fail_msg("code %u: sim_dac_volts %.17g, mc_out_dac_volts %.17g", (unsigned)c, a, b);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dac_volts_every_code),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
