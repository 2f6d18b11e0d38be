/* SPDX-License-Identifier: MIT */
/*
 * hal_can_nofilter.c - hal_can_set_filter and hal_can_set_urgent for a port
 * with no acceptance filter and one receive queue (host, can_hil, qemu):
 * the table is checked as on every port, then the application's own check
 * of each id does the filtering and frames leave in arrival order.
 * Contract in hal.h.
 */
#include <stddef.h>

#include "hal.h"

hal_status_t hal_can_set_filter(const hal_can_rule_t *rules, uint32_t n)
{
    return hal_can_rules_ok(rules, n, HAL_CAN_FILTER_MAX) ? HAL_OK : HAL_ERR_PARAM;
}

void hal_can_set_urgent(hal_can_urgent_fn_t is_urgent)
{
    /* One receive queue: every frame leaves in arrival order, whatever its
     * class, so the classifier is not kept. (Compared, not cast to void:
     * that would convert a function pointer, MISRA C:2012 rule 11.1.) */
    if (is_urgent != NULL) {
        /* nothing to keep */
    }
}
