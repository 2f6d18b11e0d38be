/* SPDX-License-Identifier: MIT */
/*
 * hal_assert_host.c - MC_ASSERT's failure on the host (firmware/core/mc_assert.h):
 * a broken contract fails the test or stops the tool at once.
 */
#include <stdio.h>
#include <stdlib.h>
#include "mc_assert.h"

void mc_assert_failed(const char *file, int line)
{
    (void)fprintf(stderr, "MC_ASSERT failed at %s:%d\n", file, line);
    abort();
}
