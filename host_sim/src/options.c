/* SPDX-License-Identifier: MIT */
/* options.c - the harness options shared by run, sweep (and any command that takes a run's
 * options): one table of name, field, kind and limits, so a new option is one line there plus its
 * --help text; contract in options.h. */
#include "options.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "mc_params.h"

/* Names of the enumerated options, in enum order. */
static const char *const vary_names[] = {"design", "payload"};
static const char *const traj_names[] = {"move", "sine", "multi"};
static const char *const arith_names[] = {"float", "fixed"};

_Static_assert(sizeof(sim_vary_t) == sizeof(int) && sizeof(sim_traj_t) == sizeof(int) &&
                   sizeof(sim_arith_t) == sizeof(int) && sizeof(sim_plant_model_t) == sizeof(int),
               "enumerated options are stored as int");

typedef enum { OPT_ENUM, OPT_DOUBLE, OPT_U32, OPT_U64 } opt_kind_t;

typedef struct {
    const char *name;
    opt_kind_t kind;
    size_t off;                 /* field in sim_opts_t */
    const char *const *names;   /* OPT_ENUM */
    int n_names;
    double lo, hi;              /* accepted range (OPT_DOUBLE, OPT_U32) */
    bool lo_open;               /* lo itself is refused */
    bool abs_value;             /* the range is for |value|, and 0 is refused */
    const char *limit;          /* the message after "NAME must be " */
} opt_t;

#define F(field) offsetof(sim_opts_t, field)
static const opt_t opts[] = {
    {"--vary", OPT_ENUM, F(vary), vary_names, 2, 0, 0, false, false, NULL},
    {"--controller", OPT_ENUM, F(controller), sim_controller_names, SIM_CONTROLLERS, 0, 0, false,
     false, NULL},
    {"--arith", OPT_ENUM, F(arith), arith_names, 2, 0, 0, false, false, NULL},
    {"--trajectory", OPT_ENUM, F(trajectory), traj_names, 3, 0, 0, false, false, NULL},
    {"--plant-model", OPT_ENUM, F(plant_model), sim_plant_model_names, SIM_PLANT_MODELS, 0, 0,
     false, false, NULL},
    {"--noise-counts", OPT_DOUBLE, F(noise_counts), NULL, 0, 0.0, 1.0e4, false, false,
     ">= 0 and <= 10000 (counts RMS)"},
    {"--noise-seed", OPT_U64, F(noise_seed), NULL, 0, 0, 0, false, false, NULL},
    {"--duration", OPT_DOUBLE, F(duration_s), NULL, 0, 0.2, 1.0e6, false, false,
     "between 0.2 and 1e6 seconds"},
    {"--amplitude", OPT_DOUBLE, F(amplitude_rad), NULL, 0, 0.0, 100.0, true, true,
     "non-zero and at most 100 rad"},
    {"--move-time", OPT_DOUBLE, F(move_s), NULL, 0, 0.01, 3600.0, false, false,
     "between 0.01 and 3600 seconds"},
    {"--counts-per-rev", OPT_U32, F(counts_per_rev), NULL, 0, 4.0, 1e8, false, false,
     "between 4 and 1e8"},
    {"--substeps", OPT_U32, F(plant_substeps), NULL, 0, 1.0, 10000.0, false, false,
     "between 1 and 10000"},
    {"--plant-j-scale", OPT_DOUBLE, F(plant_j_scale), NULL, 0, 0.0, 1e3, true, false,
     "> 0 and <= 1000"},
    {"--plant-v-scale", OPT_DOUBLE, F(plant_v_scale), NULL, 0, 0.0, 1e3, true, false,
     "> 0 and <= 1000"},
    {"--plant-xi-scale", OPT_DOUBLE, F(plant_xi_scale), NULL, 0, 0.0, 1e3, true, false,
     "> 0 and <= 1000"},
    {"--plant-k-scale", OPT_DOUBLE, F(plant_k_scale), NULL, 0, 0.0, 1e3, true, false,
     "> 0 and <= 1000"},
    /* The realistic terms (limits as sim_plant_apply's). */
    {"--plant-amp-tau", OPT_DOUBLE, F(plant_terms.amp_tau_s), NULL, 0, 0.0, 0.01, false, false,
     "between 0 and 0.01 s"},
    {"--plant-delay-ticks", OPT_U32, F(plant_terms.delay_ticks), NULL, 0, 0.0,
     (double)SIM_MAX_DELAY_TICKS, false, false, "between 0 and 10 ticks"},
    {"--plant-breakaway", OPT_DOUBLE, F(plant_terms.breakaway_scale), NULL, 0, 1.0, 5.0, false,
     false, "between 1 and 5 (x xi)"},
    {"--plant-stribeck", OPT_DOUBLE, F(plant_terms.stribeck_rad_s), NULL, 0, 1e-4, 100.0, false,
     false, "between 1e-4 and 100 rad/s"},
    {"--plant-stiffness-scale", OPT_DOUBLE, F(plant_terms.stiffness_scale), NULL, 0, 0.0, 100.0,
     false, false, "0 (rigid) or between 0.01 and 100"},
    {"--plant-hysteresis-scale", OPT_DOUBLE, F(plant_terms.hysteresis_scale), NULL, 0, 0.0,
     100.0, false, false, "between 0 and 100"},
    {"--gear-stiffness", OPT_DOUBLE, F(gear_k_nm_rad), NULL, 0, 0.0, 100000.0, false, false,
     "between 0 (rigid) and 100000 N·m/rad"},
};
#undef F

static bool in_range(const opt_t *t, double v)
{
    const double x = t->abs_value ? fabs(v) : v;
    if (t->abs_value && !(x > 0.0)) {
        return false;
    }
    if (t->lo_open ? !(x > t->lo) : !(x >= t->lo)) {
        return false;
    }
    /* a gear compliance below 1 % of the catalogue's is refused, 0 is rigid */
    if (t->off == offsetof(sim_opts_t, plant_terms.stiffness_scale) && x > 0.0 && x < 0.01) {
        return false;
    }
    return x <= t->hi;
}

/* --param NAME=VALUE: a drive parameter by its CAN name, checked as the
 * drive checks PARAM_SET (mc_params_check). Only those the controller
 * configuration takes (mc_params_to_config); the CAN-service ones
 * (telemetry, node, timeout, position limit) have no meaning here. */
static int parse_param(const char *opt, const char *val, sim_opts_t *o)
{
    const char *eq = (val != NULL) ? strchr(val, '=') : NULL;
    if (eq == NULL) {
        cli_error("%s needs NAME=VALUE (NAME: j_a, lambda, rho, gamma, u_limit, vel_tau)", opt);
        return -1;
    }
    const size_t len = (size_t)(eq - val);
    for (uint32_t id = 0u; id < (uint32_t)MC_CAN_P_COUNT; ++id) {
        const mc_can_param_info_t *info = mc_can_param_info(id);
        if (strlen(info->name) != len || strncmp(info->name, val, len) != 0) {
            continue;
        }
        if (id > (uint32_t)MC_CAN_P_VEL_TAU) {
            cli_error("%s %s: a CAN-service parameter; host_sim run sets only j_a, lambda, rho, "
                      "gamma, u_limit, vel_tau", opt, info->name);
            return -1;
        }
        double v = 0.0;
        if (cli_parse_double(opt, eq + 1, &v) != 0) {
            return -1;
        }
        if (mc_params_check(id, (float)v) != MC_CAN_ERR_NONE) {
            cli_error("%s %s=%s: outside %g .. %g", opt, info->name, eq + 1, (double)info->min,
                      (double)info->max);
            return -1;
        }
        o->param_v[id] = (float)v;
        o->param_mask |= 1u << id;
        return 0;
    }
    cli_error("%s: unknown parameter '%.*s' (j_a, lambda, rho, gamma, u_limit, vel_tau)", opt,
              (int)len, val);
    return -1;
}

int options_parse(int argc, char **argv, int *i, sim_opts_t *o, bool *move_time_set)
{
    const char *a = argv[*i];
    const char *val = (*i + 1 < argc) ? argv[*i + 1] : NULL;
    if (strcmp(a, "--unchecked") == 0) {
        o->unchecked = true; /* a flag: no value */
        return 1;
    }
    if (strcmp(a, "--param") == 0) {
        if (parse_param(a, val, o) != 0) {
            return -1;
        }
        (*i)++;
        return 1;
    }
    const opt_t *t = NULL;
    for (size_t k = 0; k < sizeof opts / sizeof opts[0]; ++k) {
        if (strcmp(a, opts[k].name) == 0) {
            t = &opts[k];
            break;
        }
    }
    if (t == NULL) {
        return 0;
    }
    char *field = (char *)o + t->off;
    int rc = 0;
    switch (t->kind) {
    case OPT_ENUM: {
        int idx = 0;
        rc = cli_parse_choice(a, val, t->names, t->n_names, &idx);
        if (rc == 0) {
            memcpy(field, &idx, sizeof idx);
        }
        break;
    }
    case OPT_DOUBLE: {
        double v = 0.0;
        rc = cli_parse_double(a, val, &v);
        if (rc == 0 && !in_range(t, v)) {
            cli_error("%s must be %s", a, t->limit);
            rc = -1;
        }
        if (rc == 0) {
            memcpy(field, &v, sizeof v);
        }
        break;
    }
    case OPT_U32: {
        uint32_t v = 0;
        rc = cli_parse_u32(a, val, &v);
        if (rc == 0 && !in_range(t, (double)v)) {
            cli_error("%s must be %s", a, t->limit);
            rc = -1;
        }
        if (rc == 0) {
            memcpy(field, &v, sizeof v);
        }
        break;
    }
    case OPT_U64:
    default: {
        uint64_t v = 0;
        rc = cli_parse_u64(a, val, &v);
        if (rc == 0) {
            memcpy(field, &v, sizeof v);
        }
        break;
    }
    }
    if (rc != 0) {
        return -1;
    }
    if (t->off == offsetof(sim_opts_t, move_s)) {
        *move_time_set = true;
    }
    (*i)++;
    return 1;
}

int options_ensure_dir(const char *dir)
{
    struct stat sb;
    if (stat(dir, &sb) == 0) {
        if (!S_ISDIR(sb.st_mode)) {
            cli_error("'%s' exists and is not a directory", dir);
            return -1;
        }
        return 0;
    }
    if (mkdir(dir, 0777) != 0) {
        cli_error("cannot create directory '%s': %s", dir, strerror(errno));
        return -1;
    }
    return 0;
}

int options_path(const char *opt, const char *val, const char **path)
{
    if (val == NULL) {
        cli_error("%s needs a path", opt);
        return -1;
    }
    *path = val;
    return 0;
}

int options_help_or_unknown(const char *cmd, const char *a, void (*usage)(FILE *f),
                            const char *see)
{
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
        usage(stdout);
        return 0;
    }
    cli_error("%s: unknown option '%s' (see %s)", cmd, a, see);
    return 2;
}

void options_finish(sim_opts_t *o, bool move_time_set)
{
    if (o->trajectory == SIM_TRAJ_SINE && !move_time_set) {
        o->move_s = 2.0;
    }
}
