/* SPDX-License-Identifier: MIT */
/* hal_can_rules.c - the check of a CAN acceptance rule table (hal_can_rule_t) for every port; contract in hal.h. */
#include <stddef.h>

#include "hal.h"

bool hal_can_rules_ok(const hal_can_rule_t *rules, uint32_t n, uint32_t max)
{
    bool ok = (n <= max) && ((n == 0u) || (rules != NULL));
    for (uint32_t i = 0u; ok && (i < n); ++i) {
        ok = (rules[i].id <= 0x7FFu) && (rules[i].mask <= 0x7FFu);
    }
    return ok;
}
