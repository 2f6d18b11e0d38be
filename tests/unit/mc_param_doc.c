/* SPDX-License-Identifier: MIT */
/* mc_param_doc - print the CAN parameter table of docs/can.md from the
 * configuration schema (firmware/core/mc_config_schema.h), for
 * tests/unit/check_param_doc.py. */
#include <stdio.h>
#include "mc_params.h"

int main(void)
{
    printf("| id | name | unit | range | live | default | meaning |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (uint32_t id = 0u; id < (uint32_t)MC_CAN_P_COUNT; ++id) {
        const mc_can_param_info_t *p = mc_can_param_info(id);
        const double s = (double)p->scale;
        printf("| %u | `%s` | %s | %.6g … %.6g%s | %s | %.6g | %s |\n", (unsigned)id, p->name,
               p->unit, (double)p->qmin / s, (double)p->qmax / s, p->integer ? ", whole" : "",
               p->live ? "yes" : "no", (double)p->qdef / s, p->doc);
    }
    return 0;
}
