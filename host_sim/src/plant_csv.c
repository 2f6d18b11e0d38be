/* SPDX-License-Identifier: MIT */
/* plant_csv.c - the open-loop "plant" command: a voltage profile in, the true plant state out, for
 * validating the model against one's own; contract in plant_csv.h. */
#include "plant_csv.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rh8d_plant.h"

#define LINE_MAX_LEN 256
/* The longest run host_sim accepts (run --duration): a time beyond it is a
 * typo, and a step of 1e308 s would integrate to inf. */
#define PLANT_CSV_T_MAX_S 1.0e6

static void strip_eol(char *s)
{
    size_t n = strlen(s);
    while (n > 0u && (s[n - 1u] == '\n' || s[n - 1u] == '\r' || s[n - 1u] == ' ')) {
        s[--n] = '\0';
    }
}

/* 0, or -1: not a number, -2: a number beyond double (1e400) or not finite.
 * An underflow (1e-320) is the tiny number it is, not an error. */
static int parse_field(const char *s, char **end, double *out)
{
    errno = 0;
    const double v = strtod(s, end);
    if (*end == s) {
        return -1;
    }
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1.0)) {
        return -2;
    }
    *out = v;
    return 0;
}

long plant_csv_parse(FILE *f, double **t_out, double **u_out, char *err, size_t errlen)
{
    char line[LINE_MAX_LEN];
    if (fgets(line, sizeof line, f) == NULL) {
        (void)snprintf(err, errlen, "line 1: empty file, expected header 't_s,u_v'");
        return -1;
    }
    strip_eol(line);
    if (strcmp(line, "t_s,u_v") != 0) {
        (void)snprintf(err, errlen, "line 1: header is '%.40s', expected 't_s,u_v'", line);
        return -1;
    }
    size_t cap = 1024u;
    size_t n = 0u;
    double *t = malloc(cap * sizeof *t);
    double *u = malloc(cap * sizeof *u);
    long lineno = 1;
    if (t == NULL || u == NULL) {
        free(t);
        free(u);
        (void)snprintf(err, errlen, "out of memory");
        return -1;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            (void)snprintf(err, errlen, "line %ld: longer than %d characters", lineno,
                           LINE_MAX_LEN - 2);
            goto fail;
        }
        strip_eol(line);
        if (line[0] == '\0') {
            continue; /* tolerate blank lines, e.g. a trailing one */
        }
        char *end = NULL;
        double tv = 0.0;
        double uv = 0.0;
        const int rt = parse_field(line, &end, &tv);
        if (rt == -1 || *end != ',') {
            (void)snprintf(err, errlen, "line %ld: '%.40s' does not start with a finite time",
                           lineno, line);
            goto fail;
        }
        if (rt == -2 || !(fabs(tv) <= PLANT_CSV_T_MAX_S)) {
            tv = (rt == -2) ? HUGE_VAL : tv;
            (void)snprintf(err, errlen, "line %ld: time %.9g s is outside [-%g, %g] s", lineno, tv,
                           PLANT_CSV_T_MAX_S, PLANT_CSV_T_MAX_S);
            goto fail;
        }
        const char *p = end + 1;
        if (parse_field(p, &end, &uv) != 0 || *end != '\0') {
            (void)snprintf(err, errlen, "line %ld: '%.40s' needs a finite voltage as 2nd field",
                           lineno, line);
            goto fail;
        }
        if (n > 0u && !(tv > t[n - 1u])) {
            (void)snprintf(err, errlen, "line %ld: time %.9g does not increase (previous %.9g)",
                           lineno, tv, t[n - 1u]);
            goto fail;
        }
        if (n == cap) {
            cap *= 2u;
            double *nt = realloc(t, cap * sizeof *t);
            if (nt == NULL) {
                goto oom;
            }
            t = nt;
            double *nu = realloc(u, cap * sizeof *u);
            if (nu == NULL) {
                goto oom;
            }
            u = nu;
        }
        t[n] = tv;
        u[n] = uv;
        n++;
    }
    if (n == 0u) {
        (void)snprintf(err, errlen, "no data rows after the header");
        goto fail;
    }
    *t_out = t;
    *u_out = u;
    return (long)n;
oom:
    (void)snprintf(err, errlen, "out of memory");
fail:
    free(t);
    free(u);
    return -1;
}

int plant_csv_run(const char *in_path, const char *out_path, double payload_ratio, char *err,
                  size_t errlen)
{
    FILE *in = fopen(in_path, "r");
    if (in == NULL) {
        (void)snprintf(err, errlen, "cannot read '%s': %s", in_path, strerror(errno));
        return 2;
    }
    double *t = NULL;
    double *u = NULL;
    char perr[200];
    const long n = plant_csv_parse(in, &t, &u, perr, sizeof perr);
    fclose(in);
    if (n < 0) {
        (void)snprintf(err, errlen, "%s: %s", in_path, perr);
        return 2;
    }
    plant_params_t pp;
    plant_params_default(&pp);
    pp.j_kg_m2 *= payload_ratio;
    plant_t pl;
    if (plant_init(&pl, &pp) != 0) {
        free(t);
        free(u);
        (void)snprintf(err, errlen, "invalid payload ratio");
        return 2;
    }
    FILE *out = fopen(out_path, "w");
    if (out == NULL) {
        free(t);
        free(u);
        (void)snprintf(err, errlen, "cannot write '%s': %s", out_path, strerror(errno));
        return 1;
    }
    fputs("t_s,theta_rad,omega_rad_s\n", out);
    for (long i = 0; i < n; ++i) {
        if (i > 0) {
            plant_step(&pl, u[i - 1], t[i] - t[i - 1]);
        }
        if (!isfinite(pl.theta_rad) || !isfinite(pl.omega_rad_s)) {
            /* Never a file of inf: the step was beyond what the model integrates. */
            (void)snprintf(err, errlen,
                           "%s: data row %ld: the plant state is not finite after a step of "
                           "%.3g s; use shorter steps",
                           in_path, i + 1, (i > 0) ? (t[i] - t[i - 1]) : 0.0);
            free(t);
            free(u);
            (void)fclose(out);
            (void)remove(out_path);
            return 2;
        }
        fprintf(out, "%.9g,%.17g,%.17g\n", t[i], pl.theta_rad, pl.omega_rad_s);
    }
    free(t);
    free(u);
    if (fclose(out) != 0) {
        (void)snprintf(err, errlen, "writing '%s' failed", out_path);
        return 1;
    }
    return 0;
}
