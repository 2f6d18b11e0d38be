/* SPDX-License-Identifier: MIT */
/*
 * montecarlo.c - `host_sim montecarlo` and `host_sim montecarlo-merge`.
 *
 * Run i of a Monte Carlo with seed S draws its plant and move from a
 * splitmix64 stream seeded by mixing (S, i) (see montecarlo_draw), so the
 * result of run i depends on nothing else: not on --jobs, not on order,
 * not on the shard it ran in. The HAL host port is a process singleton, so
 * parallelism is by fork(): worker w runs the w-th, (w+J)-th, ... index of
 * its share and sends fixed-size records through its own pipe; the parent
 * polls the pipes and files each record under its index.
 *
 * The JSON file is a pure function of (runs, seed, controller, plant
 * model, shard): wall time and job count go to stdout only, so a merge of
 * shard files is byte-identical to the unsharded file.
 */
#include "montecarlo.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "encoder.h"
#include "mc_supsm.h"
#include "metrics.h"
#include "options.h"
#include "outpath.h"

#define MONTECARLO_MAX_JOBS 64u
#define MONTECARLO_MAX_RUNS 10000000u
#define MONTECARLO_MAX_SHARDS 100000u
#define MONTECARLO_HOLD_S 2.0 /* hold after the move before the run ends */
#define MONTECARLO_WORST 5u
#define MONTECARLO_BANDS 8u

/* Encoder resolutions drawn with equal probability: a 4096-line encoder
 * in quadrature, a 5000-line one, the paper's 90,000 and a fine one. */
static const uint32_t montecarlo_cpr[] = {16384u, 20000u, 90000u, 360000u};

enum {
    REC_STABLE = 1u,
    REC_REJECTED = 2u,
    REC_FEASIBLE = 4u,
    REC_BOUNDED = 8u,
    REC_SETTLED = 16u,
};

typedef struct {
    uint32_t index;
    uint32_t flags;  /* REC_* */
    uint32_t fault;  /* MC_FAULT_* bit that stopped the move, 0: none */
    uint32_t band;   /* inertia band 0..7 */
    double max_error_pct;
    double final_error_counts;
    double chatter_rms_v;
    double u_max_abs_v;
    double u_req_max_v;
} montecarlo_rec_t;

static uint64_t montecarlo_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

uint32_t montecarlo_band(double j_scale)
{
    const double ln20 = log(20.0);
    const double x = (log(j_scale) + ln20) / (2.0 * ln20) * (double)MONTECARLO_BANDS;
    if (!(x > 0.0)) {
        return 0u;
    }
    const uint32_t b = (uint32_t)x;
    return b >= MONTECARLO_BANDS ? MONTECARLO_BANDS - 1u : b;
}

void montecarlo_band_edges(uint32_t band, double *lo, double *hi)
{
    const double ln20 = log(20.0);
    *lo = exp(-ln20 + 2.0 * ln20 * (double)band / (double)MONTECARLO_BANDS);
    *hi = exp(-ln20 + 2.0 * ln20 * (double)(band + 1u) / (double)MONTECARLO_BANDS);
}

void montecarlo_draw(uint64_t seed, uint32_t index, sim_plant_model_t model, sim_opts_t *o)
{
    uint64_t st = montecarlo_mix(seed ^ montecarlo_mix(0x6A09E667F3BCC909ull + index));
    const double ln20 = log(20.0);
    o->delta = 1.0;
    o->vary = SIM_VARY_DESIGN;
    o->trajectory = SIM_TRAJ_MOVE;
    /* The study is of the nominal tuning over drawn hardware, outside the
     * drive's combination rules where they do not hold (the 16,384- and
     * 20,000-count encoders break hold_hunts with the default tuning: a
     * drive with them refuses every PARAM_SET): unchecked, and so are the
     * replays. */
    o->unchecked = true;
    /* Inertia log-uniform over [J/20, 20 J]; the design model stays J. */
    o->plant_j_scale = exp(-ln20 + 2.0 * ln20 * sim_uniform(&st));
    o->plant_xi_scale = 0.5 + sim_uniform(&st);          /* +/-50 % uniform */
    o->plant_v_scale = 0.5 + sim_uniform(&st);           /* +/-50 % uniform */
    o->plant_k_scale = 0.8 + 0.4 * sim_uniform(&st);     /* +/-20 % uniform */
    uint32_t c = (uint32_t)(sim_uniform(&st) * 4.0);
    o->counts_per_rev = montecarlo_cpr[c > 3u ? 3u : c];
    o->noise_counts = 1.5 * sim_uniform(&st);            /* 0..1.5 counts RMS */
    const double amp = 0.2 + 1.8 * sim_uniform(&st);     /* 0.2..2 rad */
    o->amplitude_rad = sim_uniform(&st) < 0.5 ? -amp : amp;
    o->move_s = 0.5 + 1.5 * sim_uniform(&st);            /* 0.5..2 s */
    o->duration_s = o->move_s + MONTECARLO_HOLD_S;
    o->noise_seed = montecarlo_mix(st) | 1u;
    /* The realistic terms come from a stream of their own, so the ideal
     * draws above stay what they were. */
    uint64_t rs = montecarlo_mix(st ^ 0xB7E151628AED2A6Bull);
    sim_plant_draw(model, &rs, o);
}

/* The exact `host_sim run` command that replays a drawn run (%.17g
 * round-trips every double through strtod). */
static void montecarlo_replay_cmd(FILE *f, const sim_opts_t *o)
{
    fprintf(f,
            "host_sim run --unchecked --controller %s --trajectory move --amplitude %.17g "
            "--move-time %.17g --duration %.17g --counts-per-rev %u --noise-counts %.17g "
            "--noise-seed %llu --plant-j-scale %.17g --plant-v-scale %.17g "
            "--plant-xi-scale %.17g --plant-k-scale %.17g",
            sim_controller_name(o->controller), o->amplitude_rad, o->move_s, o->duration_s,
            o->counts_per_rev, o->noise_counts, (unsigned long long)o->noise_seed,
            o->plant_j_scale, o->plant_v_scale, o->plant_xi_scale, o->plant_k_scale);
    sim_plant_replay_args(f, o);
    if (!isnan(o->gear_k_nm_rad)) {
        fprintf(f, " --gear-stiffness %.17g", o->gear_k_nm_rad);
    }
}

static int write_all(int fd, const void *buf, size_t len)
{
    const char *p = buf;
    while (len > 0u) {
        const ssize_t w = write(fd, p, len);
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            return -1;
        }
        p += w;
        len -= (size_t)w;
    }
    return 0;
}

typedef struct {
    uint32_t runs;              /* of the whole study */
    uint64_t seed;
    int controller;
    sim_plant_model_t model;
    double gear_k_nm_rad;       /* --gear-stiffness, NAN: from the plant (sim_opts_t) */
    uint32_t shard, shards;     /* 1-based I of K; 0/0: not sharded */
    uint32_t first, count;      /* this file's indices: [first, first + count) */
} montecarlo_set_t;

static void set_share(montecarlo_set_t *s)
{
    if (s->shards == 0u) {
        s->first = 0u;
        s->count = s->runs;
        return;
    }
    const uint64_t a = (uint64_t)s->runs * (s->shard - 1u) / s->shards;
    const uint64_t b = (uint64_t)s->runs * s->shard / s->shards;
    s->first = (uint32_t)a;
    s->count = (uint32_t)(b - a);
}

static void draw_opts(const montecarlo_set_t *s, uint32_t index, sim_opts_t *o)
{
    sim_opts_default(o);
    o->controller = s->controller;
    o->gear_k_nm_rad = s->gear_k_nm_rad;
    montecarlo_draw(s->seed, index, s->model, o);
}

static void run_one(const montecarlo_set_t *s, uint32_t i, montecarlo_rec_t *rec)
{
    sim_opts_t o;
    draw_opts(s, i, &o);
    sim_result_t r;
    memset(rec, 0, sizeof *rec);
    rec->index = i;
    rec->band = montecarlo_band(o.plant_j_scale);
    char err[160];
    if (sim_run(&o, &r, NULL, err, sizeof err) != 0) {
        rec->flags = REC_REJECTED;
        return;
    }
    rec->flags = (r.stable ? REC_STABLE : 0u) | (r.feasible ? REC_FEASIBLE : 0u) |
                 (r.bounded ? REC_BOUNDED : 0u) | (r.settled ? REC_SETTLED : 0u);
    rec->fault = r.fault;
    rec->max_error_pct = r.max_error_pct;
    rec->final_error_counts = r.final_error_counts;
    rec->chatter_rms_v = r.chatter_rms_v;
    rec->u_max_abs_v = r.u_max_abs_v;
    rec->u_req_max_v = r.u_req_max_v;
}

static void montecarlo_worker(int fd, const montecarlo_set_t *s, uint32_t w, uint32_t stride)
{
    for (uint32_t j = w; j < s->count; j += stride) {
        montecarlo_rec_t rec;
        run_one(s, s->first + j, &rec);
        if (write_all(fd, &rec, sizeof rec) != 0) {
            _exit(1);
        }
    }
}

static double now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Run the set's records with `jobs` workers into recs[0..count); 0 on success. */
static int montecarlo_collect(const montecarlo_set_t *s, uint32_t jobs, montecarlo_rec_t *recs,
                              bool progress)
{
    int fds[MONTECARLO_MAX_JOBS];
    pid_t pids[MONTECARLO_MAX_JOBS];
    size_t fill[MONTECARLO_MAX_JOBS];
    montecarlo_rec_t part[MONTECARLO_MAX_JOBS];
    uint32_t started = 0;
    int rc = 0;
    fflush(stdout);
    fflush(stderr);
    for (uint32_t w = 0; w < jobs; ++w) {
        int p[2];
        if (pipe(p) != 0) {
            cli_error("pipe: %s", strerror(errno));
            rc = 1;
            break;
        }
        const pid_t pid = fork();
        if (pid < 0) {
            cli_error("fork: %s", strerror(errno));
            close(p[0]);
            close(p[1]);
            rc = 1;
            break;
        }
        if (pid == 0) {
            close(p[0]);
            for (uint32_t k = 0; k < started; ++k) {
                close(fds[k]);
            }
            montecarlo_worker(p[1], s, w, jobs);
            close(p[1]);
            _exit(0);
        }
        close(p[1]);
        fds[w] = p[0];
        pids[w] = pid;
        fill[w] = 0u;
        started++;
    }

    uint32_t got = 0;
    uint32_t open_fds = started;
    struct pollfd pf[MONTECARLO_MAX_JOBS];
    uint32_t last_shown = 0;
    const uint32_t step = s->count / 100u > 200u ? s->count / 100u : 200u;
    while (rc == 0 && open_fds > 0u) {
        nfds_t nf = 0;
        uint32_t map[MONTECARLO_MAX_JOBS];
        for (uint32_t w = 0; w < started; ++w) {
            if (fds[w] >= 0) {
                pf[nf].fd = fds[w];
                pf[nf].events = POLLIN;
                pf[nf].revents = 0;
                map[nf++] = w;
            }
        }
        if (poll(pf, nf, -1) < 0) {
            if (errno == EINTR) {
                continue;
            }
            cli_error("poll: %s", strerror(errno));
            rc = 1;
            break;
        }
        for (nfds_t k = 0; k < nf; ++k) {
            if (pf[k].revents == 0) {
                continue;
            }
            const uint32_t w = map[k];
            char *dst = (char *)&part[w];
            const ssize_t n = read(fds[w], dst + fill[w], sizeof part[w] - fill[w]);
            if (n < 0 && errno == EINTR) {
                continue;
            }
            if (n <= 0) {
                close(fds[w]);
                fds[w] = -1;
                open_fds--;
                continue;
            }
            fill[w] += (size_t)n;
            if (fill[w] == sizeof part[w]) {
                fill[w] = 0u;
                const uint32_t idx = part[w].index - s->first;
                if (part[w].index < s->first || idx >= s->count) {
                    rc = 1;
                    break;
                }
                recs[idx] = part[w];
                got++;
            }
        }
        if (progress && (got - last_shown >= step || got == s->count)) {
            fprintf(stderr, "\rmontecarlo: %u/%u runs", got, s->count);
            last_shown = got;
        }
    }
    for (uint32_t w = 0; w < started; ++w) {
        if (fds[w] >= 0) {
            close(fds[w]);
        }
        int status = 0;
        if (rc != 0) {
            (void)kill(pids[w], SIGTERM);
        }
        if (waitpid(pids[w], &status, 0) < 0 || !WIFEXITED(status) ||
            WEXITSTATUS(status) != 0) {
            rc = 1;
        }
    }
    if (progress) {
        fputc('\n', stderr);
    }
    if (rc == 0 && got != s->count) {
        cli_error("montecarlo: %u of %u runs came back from the workers", got, s->count);
        rc = 1;
    }
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a;
    const double y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Nearest-rank percentile of a sorted array. */
static double pct_sorted(const double *v, uint32_t n, double p)
{
    double rank = ceil(p / 100.0 * (double)n);
    uint32_t idx = rank < 1.0 ? 0u : (uint32_t)rank - 1u;
    return v[idx < n ? idx : n - 1u];
}

typedef struct {
    uint32_t n;
    double p50, p90, p99, max;
} montecarlo_pct_t;

typedef enum { MET_E = 0, MET_FINAL = 1, MET_CHATTER = 2, MET_N = 3 } met_t;
static const char *const met_names[MET_N] = {"max_error_pct", "final_error_counts",
                                             "chatter_rms_v"};

static double rec_metric(const montecarlo_rec_t *r, met_t m)
{
    return m == MET_E ? r->max_error_pct
                      : (m == MET_FINAL ? r->final_error_counts : r->chatter_rms_v);
}

/* Percentiles of metric m over the records that pass the filter: feasible
 * only (feasible_only), and band (band < MONTECARLO_BANDS) or all bands. */
static montecarlo_pct_t pct_of(const montecarlo_rec_t *recs, uint32_t n, met_t m,
                               bool feasible_only, uint32_t band, double *tmp)
{
    uint32_t k = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const montecarlo_rec_t *r = &recs[i];
        if ((r->flags & REC_REJECTED) != 0u) {
            continue;
        }
        if (feasible_only && (r->flags & REC_FEASIBLE) == 0u) {
            continue;
        }
        if (band < MONTECARLO_BANDS && r->band != band) {
            continue;
        }
        tmp[k++] = rec_metric(r, m);
    }
    montecarlo_pct_t p = {k, 0.0, 0.0, 0.0, 0.0};
    if (k > 0u) {
        qsort(tmp, k, sizeof(double), cmp_double);
        p.p50 = pct_sorted(tmp, k, 50.0);
        p.p90 = pct_sorted(tmp, k, 90.0);
        p.p99 = pct_sorted(tmp, k, 99.0);
        p.max = tmp[k - 1u];
    }
    return p;
}

typedef struct {
    uint32_t runs, stable, rejected, feasible, bounded, settled, faulted;
    uint32_t feasible_settled, feasible_stable;
} montecarlo_counts_t;

static montecarlo_counts_t count_of(const montecarlo_rec_t *recs, uint32_t n, uint32_t band)
{
    montecarlo_counts_t c;
    memset(&c, 0, sizeof c);
    for (uint32_t i = 0; i < n; ++i) {
        const montecarlo_rec_t *r = &recs[i];
        if (band < MONTECARLO_BANDS && r->band != band) {
            continue;
        }
        const bool feas = (r->flags & REC_FEASIBLE) != 0u;
        c.runs++;
        c.stable += (r->flags & REC_STABLE) ? 1u : 0u;
        c.rejected += (r->flags & REC_REJECTED) ? 1u : 0u;
        c.feasible += feas ? 1u : 0u;
        c.bounded += (r->flags & REC_BOUNDED) ? 1u : 0u;
        c.settled += (r->flags & REC_SETTLED) ? 1u : 0u;
        c.faulted += r->fault != 0u ? 1u : 0u;
        c.feasible_settled += (feas && (r->flags & REC_SETTLED)) ? 1u : 0u;
        c.feasible_stable += (feas && (r->flags & REC_STABLE)) ? 1u : 0u;
    }
    return c;
}

static void print_pct(FILE *f, const char *name, const montecarlo_pct_t *p)
{
    fprintf(f, "\"%s\": {\"n\": %u, \"p50\": %.6g, \"p90\": %.6g, \"p99\": %.6g, \"max\": %.6g}",
            name, p->n, p->p50, p->p90, p->p99, p->max);
}

static void print_counts(FILE *f, const montecarlo_counts_t *c)
{
    fprintf(f,
            "\"count\": %u, \"stable\": %u, \"rejected\": %u, \"feasible\": %u, "
            "\"bounded\": %u, \"settled\": %u, \"faulted\": %u, \"feasible_settled\": %u, "
            "\"feasible_stable\": %u",
            c->runs, c->stable, c->rejected, c->feasible, c->bounded, c->settled, c->faulted,
            c->feasible_settled, c->feasible_stable);
}

/* Worst runs: unstable first, then by E%, ties by index; a partial
 * selection into order[0..nworst). */
static uint32_t worst_of(const montecarlo_rec_t *recs, uint32_t n, uint32_t *order)
{
    const uint32_t nworst = n < MONTECARLO_WORST ? n : MONTECARLO_WORST;
    for (uint32_t i = 0; i < n; ++i) {
        order[i] = i;
    }
    for (uint32_t k = 0; k < nworst; ++k) {
        uint32_t best = k;
        for (uint32_t j = k + 1u; j < n; ++j) {
            const montecarlo_rec_t *a = &recs[order[j]];
            const montecarlo_rec_t *b = &recs[order[best]];
            const bool a_bad = (a->flags & REC_STABLE) == 0u;
            const bool b_bad = (b->flags & REC_STABLE) == 0u;
            if ((a_bad && !b_bad) ||
                (a_bad == b_bad && (a->max_error_pct > b->max_error_pct ||
                                    (a->max_error_pct == b->max_error_pct &&
                                     a->index < b->index)))) {
                best = j;
            }
        }
        const uint32_t t = order[k];
        order[k] = order[best];
        order[best] = t;
    }
    return nworst;
}

static const char *fault_name_or_null(uint32_t bit, char *buf, size_t len)
{
    if (bit == 0u) {
        return "null";
    }
    (void)snprintf(buf, len, "\"%s\"", mc_sup_fault_name((uint16_t)bit));
    return buf;
}

/* Write the summary and every run of recs[0..s->count) as JSON. */
static int write_json(FILE *jf, const montecarlo_set_t *s, const montecarlo_rec_t *recs,
                      double *tmp, uint32_t *order)
{
    const uint32_t n = s->count;
    const montecarlo_counts_t c = count_of(recs, n, MONTECARLO_BANDS);
    fprintf(jf, "{\"runs\": %u, \"seed\": %llu, \"controller\": \"%s\", \"plant_model\": \"%s\", ",
            s->runs, (unsigned long long)s->seed, sim_controller_name(s->controller),
            sim_plant_model_name(s->model));
    if (!isnan(s->gear_k_nm_rad)) {
        fprintf(jf, "\"gear_stiffness_nm_rad\": %.17g, ", s->gear_k_nm_rad);
    }
    if (s->shards > 0u) {
        fprintf(jf, "\"shard\": \"%u/%u\", \"first\": %u, ", s->shard, s->shards, s->first);
    }
    fprintf(jf, "\"hold_s\": %.3g, \"feasible_limit_v\": %.6g,\n ", MONTECARLO_HOLD_S,
            METRICS_FEASIBLE_FRAC * 10.0);
    print_counts(jf, &c);
    fputs(",\n \"summary\": \"percentiles over feasible runs\",\n ", jf);
    for (int m = 0; m < MET_N; ++m) {
        const montecarlo_pct_t p = pct_of(recs, n, (met_t)m, true, MONTECARLO_BANDS, tmp);
        print_pct(jf, met_names[m], &p);
        fputs(", ", jf);
    }
    fputs("\n \"all_runs\": {", jf);
    for (int m = 0; m < MET_N; ++m) {
        const montecarlo_pct_t p = pct_of(recs, n, (met_t)m, false, MONTECARLO_BANDS, tmp);
        print_pct(jf, met_names[m], &p);
        fputs(m + 1 < MET_N ? ", " : "},\n \"bands\": [\n", jf);
    }
    for (uint32_t b = 0; b < MONTECARLO_BANDS; ++b) {
        double lo = 0.0, hi = 0.0;
        montecarlo_band_edges(b, &lo, &hi);
        const montecarlo_counts_t bc = count_of(recs, n, b);
        fprintf(jf, "  {\"band\": %u, \"j_scale_lo\": %.6g, \"j_scale_hi\": %.6g, ", b, lo, hi);
        print_counts(jf, &bc);
        for (int m = 0; m < MET_N; ++m) {
            const montecarlo_pct_t p = pct_of(recs, n, (met_t)m, true, b, tmp);
            fputs(", ", jf);
            print_pct(jf, met_names[m], &p);
        }
        fputs(b + 1u < MONTECARLO_BANDS ? "},\n" : "}\n", jf);
    }
    const uint32_t nworst = worst_of(recs, n, order);
    fputs(" ],\n \"worst\": [", jf);
    for (uint32_t k = 0; k < nworst; ++k) {
        fprintf(jf, "%s%u", k ? ", " : "", recs[order[k]].index);
    }
    fputs("],\n \"results\": [\n", jf);
    for (uint32_t i = 0; i < n; ++i) {
        const montecarlo_rec_t *r = &recs[i];
        sim_opts_t o;
        draw_opts(s, r->index, &o);
        char fb[48];
        fprintf(jf,
                "  {\"index\": %u, \"j_scale\": %.17g, \"v_scale\": %.17g, "
                "\"xi_scale\": %.17g, \"k_scale\": %.17g, \"counts_per_rev\": %u, "
                "\"noise_counts\": %.17g, \"noise_seed\": %llu, \"amplitude_rad\": %.17g, "
                "\"move_s\": %.17g, \"duration_s\": %.17g",
                r->index, o.plant_j_scale, o.plant_v_scale, o.plant_xi_scale, o.plant_k_scale,
                o.counts_per_rev, o.noise_counts, (unsigned long long)o.noise_seed,
                o.amplitude_rad, o.move_s, o.duration_s);
        sim_plant_json(jf, &o);
        fprintf(jf,
                ", \"band\": %u, \"max_error_pct\": %.17g, "
                "\"final_error_counts\": %.17g, \"chatter_rms_v\": %.17g, "
                "\"u_max_abs_v\": %.17g, \"u_req_max_v\": %.17g, \"feasible\": %s, "
                "\"bounded\": %s, \"settled\": %s, \"fault\": %s, \"stable\": %s, "
                "\"rejected\": %s, \"replay\": \"",
                r->band, r->max_error_pct, r->final_error_counts, r->chatter_rms_v,
                r->u_max_abs_v, r->u_req_max_v, (r->flags & REC_FEASIBLE) ? "true" : "false",
                (r->flags & REC_BOUNDED) ? "true" : "false",
                (r->flags & REC_SETTLED) ? "true" : "false",
                fault_name_or_null(r->fault, fb, sizeof fb),
                (r->flags & REC_STABLE) ? "true" : "false",
                (r->flags & REC_REJECTED) ? "true" : "false");
        montecarlo_replay_cmd(jf, &o);
        fputs(i + 1u < n ? "\"},\n" : "\"}\n", jf);
    }
    fputs(" ]}\n", jf);
    return ferror(jf) ? -1 : 0;
}

static void print_text(const montecarlo_set_t *s, const montecarlo_rec_t *recs, double *tmp,
                       uint32_t *order)
{
    const uint32_t n = s->count;
    const montecarlo_counts_t c = count_of(recs, n, MONTECARLO_BANDS);
    printf("  bounded %u, settled %u, stable %u, faulted %u of %u; feasible %u "
           "(u_req <= %.1f V), of which settled %u%s\n",
           c.bounded, c.settled, c.stable, c.faulted, n, c.feasible,
           METRICS_FEASIBLE_FRAC * 10.0, c.feasible_settled,
           c.rejected ? " (some draws rejected)" : "");
    montecarlo_pct_t p[MET_N];
    for (int m = 0; m < MET_N; ++m) {
        p[m] = pct_of(recs, n, (met_t)m, true, MONTECARLO_BANDS, tmp);
    }
    printf("  over feasible runs      %10s %10s %10s %10s\n", "p50", "p90", "p99", "max");
    printf("  %-22s %10.3f %10.3f %10.3f %10.3f\n", "E% (max |error|/Theta)", p[0].p50,
           p[0].p90, p[0].p99, p[0].max);
    printf("  %-22s %10.2f %10.2f %10.2f %10.2f\n", "final error [counts]", p[1].p50, p[1].p90,
           p[1].p99, p[1].max);
    printf("  %-22s %10.4f %10.4f %10.4f %10.4f\n", "chatter RMS [V]", p[2].p50, p[2].p90,
           p[2].p99, p[2].max);
    printf("  per inertia band (J_real/J), feasible runs:\n");
    printf("  %-15s %6s %6s %7s %8s %8s %8s %9s\n", "J/J_nom", "runs", "feas", "settled",
           "E% p50", "E% p90", "E% p99", "final p99");
    for (uint32_t b = 0; b < MONTECARLO_BANDS; ++b) {
        double lo = 0.0, hi = 0.0;
        montecarlo_band_edges(b, &lo, &hi);
        const montecarlo_counts_t bc = count_of(recs, n, b);
        const montecarlo_pct_t e = pct_of(recs, n, MET_E, true, b, tmp);
        const montecarlo_pct_t f = pct_of(recs, n, MET_FINAL, true, b, tmp);
        printf("  %6.3f..%-7.3f %6u %6u %7u %8.3f %8.3f %8.3f %9.2f\n", lo, hi, bc.runs,
               bc.feasible, bc.feasible_settled, e.p50, e.p90, e.p99, f.p99);
    }
    const uint32_t nworst = worst_of(recs, n, order);
    printf("  worst runs (replay with the command shown):\n");
    for (uint32_t k = 0; k < nworst; ++k) {
        const montecarlo_rec_t *w = &recs[order[k]];
        sim_opts_t o;
        draw_opts(s, w->index, &o);
        char fb[48];
        printf("  run %u: E%% %.3f, final %.2f counts, chatter %.4f V, u_req %.2f V, %s%s%s\n    ",
               w->index, w->max_error_pct, w->final_error_counts, w->chatter_rms_v,
               w->u_req_max_v, (w->flags & REC_STABLE) ? "stable" : "NOT stable",
               w->fault ? ", fault " : "", w->fault ? fault_name_or_null(w->fault, fb, sizeof fb) : "");
        montecarlo_replay_cmd(stdout, &o);
        fputc('\n', stdout);
    }
}

static void usage_mc(FILE *f)
{
    fputs("usage: host_sim montecarlo [--runs N] [--seed S] [--controller paper|robust|pid]\n"
          "                           [--plant-model ideal|realistic] [--jobs J]\n"
          "                           [--shard I/K] [--json FILE]\n"
          "       host_sim montecarlo-merge SHARD.json... [--json OUT]\n"
          "  Run N closed-loop moves (1000, at most 1e7), each on a plant and move drawn from\n"
          "  seed S (1) and the run index: J log-uniform over [J/20, 20 J]; xi, v uniform\n"
          "  +/-50 %; k uniform +/-20 %; encoder 16384, 20000, 90000 or 360000 counts/rev\n"
          "  with equal probability; noise uniform 0..1.5 counts RMS; amplitude uniform\n"
          "  0.2..2 rad with random sign; move time uniform 0.5..2 s; the run ends 2 s\n"
          "  after the move. The controller is designed at the nominal plant.\n"
          "  --plant-model realistic also draws the realistic-plant terms (amplifier lag,\n"
          "  delay, breakaway/Stribeck friction, gear compliance; see host_sim run --help).\n"
          "  --gear-stiffness K sets the drives' configured gear stiffness (N·m/rad; default:\n"
          "  the catalogue 440 on a compliant gear, else 0; see host_sim run --help).\n"
          "  --jobs J forks J worker processes (1, at most 64); results do not depend on J.\n"
          "  --shard I/K (1 <= I <= K <= 100000) runs only the I-th of K contiguous blocks of\n"
          "  the run indices; montecarlo-merge joins the K shard files into exactly the\n"
          "  unsharded JSON (docs/montecarlo_identification.md).\n"
          "  Prints counts (bounded, settled, stable, faulted, feasible = u_req_max_v <=\n"
          "  0.8 u_sat), percentiles of E%, final error and chatter over the feasible runs,\n"
          "  overall and per inertia band (8 log bands over [J/20, 20 J]), the wall time and,\n"
          "  for the worst runs, the `host_sim run` command replaying each.\n"
          "  --json FILE also writes the summary and every run (checked before the runs).\n",
          f);
}

static int parse_shard(const char *opt, const char *v, uint32_t *i, uint32_t *k)
{
    if (v == NULL) {
        cli_error("%s needs a value I/K", opt);
        return -1;
    }
    unsigned long a = 0, b = 0;
    char tail = '\0';
    if (sscanf(v, "%lu/%lu%c", &a, &b, &tail) != 2 || strchr(v, '-') != NULL || b < 1u ||
        b > MONTECARLO_MAX_SHARDS || a < 1u || a > b) {
        cli_error("%s: '%s' is not I/K with 1 <= I <= K <= %u", opt, v, MONTECARLO_MAX_SHARDS);
        return -1;
    }
    *i = (uint32_t)a;
    *k = (uint32_t)b;
    return 0;
}

typedef struct {
    montecarlo_rec_t *recs;
    double *tmp;
    uint32_t *order;
} montecarlo_buf_t;

static int buf_alloc(montecarlo_buf_t *b, uint32_t n)
{
    const size_t m = n > 0u ? n : 1u;
    b->recs = calloc(m, sizeof *b->recs);
    b->tmp = malloc(sizeof(double) * m);
    b->order = calloc(m, sizeof(uint32_t)); /* zero: montecarlo-merge's seen markers */
    if (b->recs == NULL || b->tmp == NULL || b->order == NULL) {
        cli_error("out of memory for %u runs", n);
        return -1;
    }
    return 0;
}

static void buf_free(montecarlo_buf_t *b)
{
    free(b->recs);
    free(b->tmp);
    free(b->order);
}

static int finish_json(FILE *jf, const char *path, const montecarlo_set_t *s,
                       const montecarlo_buf_t *b)
{
    const int wr = write_json(jf, s, b->recs, b->tmp, b->order);
    if (outpath_close(jf, path) != 0 || wr != 0) {
        cli_error("writing '%s' failed", path);
        return 1;
    }
    return 0;
}

int montecarlo_main(int argc, char **argv)
{
    montecarlo_set_t s;
    memset(&s, 0, sizeof s);
    s.runs = 1000u;
    s.seed = 1u;
    s.model = SIM_PLANT_IDEAL;
    s.gear_k_nm_rad = nan("");
    uint32_t jobs = 1u;
    const char *json_path = NULL;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--runs") == 0) {
            if (cli_parse_u32(a, val, &s.runs) != 0) {
                return 2;
            }
            if (s.runs < 1u || s.runs > MONTECARLO_MAX_RUNS) {
                cli_error("--runs must be between 1 and %u", MONTECARLO_MAX_RUNS);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--seed") == 0) {
            if (cli_parse_u64(a, val, &s.seed) != 0) {
                return 2;
            }
            i++;
        } else if (strcmp(a, "--jobs") == 0) {
            if (cli_parse_u32(a, val, &jobs) != 0) {
                return 2;
            }
            if (jobs < 1u || jobs > MONTECARLO_MAX_JOBS) {
                cli_error("--jobs must be between 1 and %u", MONTECARLO_MAX_JOBS);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--controller") == 0) {
            if (cli_parse_choice(a, val, sim_controller_names, SIM_CONTROLLERS, &s.controller) !=
                0) {
                return 2;
            }
            i++;
        } else if (strcmp(a, "--plant-model") == 0) {
            int m = 0;
            if (cli_parse_choice(a, val, sim_plant_model_names, SIM_PLANT_MODELS, &m) != 0) {
                return 2;
            }
            s.model = (sim_plant_model_t)m;
            i++;
        } else if (strcmp(a, "--gear-stiffness") == 0) {
            double k = 0.0;
            if (cli_parse_double(a, val, &k) != 0 || !(k >= 0.0 && k <= 100000.0)) {
                cli_error("%s must be between 0 (rigid) and 100000 N·m/rad", a);
                return 2;
            }
            s.gear_k_nm_rad = k;
            i++;
        } else if (strcmp(a, "--shard") == 0) {
            if (parse_shard(a, val, &s.shard, &s.shards) != 0) {
                return 2;
            }
            i++;
        } else if (strcmp(a, "--json") == 0) {
            if (options_path(a, val, &json_path) != 0) {
                return 2;
            }
            i++;
        } else {
            return options_help_or_unknown("montecarlo", a, usage_mc,
                                           "host_sim montecarlo --help");
        }
    }
    set_share(&s);
    if (jobs > s.count && s.count > 0u) {
        jobs = s.count;
    }
    /* The output path is checked (and created) before any run. */
    FILE *jf = NULL;
    if (json_path != NULL && (jf = outpath_open(json_path)) == NULL) {
        return 1;
    }
    montecarlo_buf_t b;
    if (buf_alloc(&b, s.count) != 0) {
        buf_free(&b);
        outpath_abandon(jf, json_path);
        return 1;
    }
    const double t0 = now_s();
    int rc = s.count > 0u ? montecarlo_collect(&s, jobs, b.recs, isatty(STDERR_FILENO) != 0) : 0;
    const double wall_s = now_s() - t0;
    if (rc != 0) {
        buf_free(&b);
        outpath_abandon(jf, json_path);
        return rc;
    }
    printf("montecarlo: %u runs", s.count);
    if (s.shards > 0u) {
        printf(" (shard %u/%u of %u: indices %u..%u)", s.shard, s.shards, s.runs, s.first,
               s.first + s.count - (s.count > 0u ? 1u : 0u));
    }
    printf(", seed %llu, controller %s, plant %s, %u job%s\n", (unsigned long long)s.seed,
           sim_controller_name(s.controller), sim_plant_model_name(s.model), jobs,
           jobs == 1u ? "" : "s");
    print_text(&s, b.recs, b.tmp, b.order);
    printf("  wall time              %.3f s (%.3f ms per run)\n", wall_s,
           s.count > 0u ? 1e3 * wall_s / (double)s.count : 0.0);
    if (jf != NULL) {
        rc = finish_json(jf, json_path, &s, &b);
    }
    buf_free(&b);
    return rc;
}

/* ---------------------------------------------------------------- merge */

/* The value after "\"key\": " in line, or NULL. */
static const char *json_field(const char *line, const char *key)
{
    char pat[64];
    (void)snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(line, pat);
    return p != NULL ? p + strlen(pat) : NULL;
}

static int field_u64(const char *line, const char *key, uint64_t *out)
{
    const char *p = json_field(line, key);
    if (p == NULL) {
        return -1;
    }
    char *end = NULL;
    errno = 0;
    *out = strtoull(p, &end, 10);
    return (errno != 0 || end == p) ? -1 : 0;
}

static int field_double(const char *line, const char *key, double *out)
{
    const char *p = json_field(line, key);
    if (p == NULL) {
        return -1;
    }
    char *end = NULL;
    *out = strtod(p, &end);
    return end == p ? -1 : 0;
}

static int field_bool(const char *line, const char *key, bool *out)
{
    const char *p = json_field(line, key);
    if (p == NULL) {
        return -1;
    }
    if (strncmp(p, "true", 4) == 0) {
        *out = true;
        return 0;
    }
    if (strncmp(p, "false", 5) == 0) {
        *out = false;
        return 0;
    }
    return -1;
}

static int field_str(const char *line, const char *key, char *out, size_t len)
{
    const char *p = json_field(line, key);
    if (p == NULL || *p != '"') {
        return -1;
    }
    const char *q = strchr(p + 1, '"');
    if (q == NULL || (size_t)(q - p - 1) >= len) {
        return -1;
    }
    memcpy(out, p + 1, (size_t)(q - p - 1));
    out[q - p - 1] = '\0';
    return 0;
}

static uint32_t fault_bit_of(const char *name)
{
    for (uint32_t b = 0; b < 16u; ++b) {
        if (strcmp(name, mc_sup_fault_name((uint16_t)(1u << b))) == 0) {
            return 1u << b;
        }
    }
    return 0u;
}

/* One result line of a shard file back into a record. */
static int parse_result(const char *line, montecarlo_rec_t *r)
{
    uint64_t idx = 0, band = 0;
    bool feas = false, bnd = false, set = false, stab = false, rej = false;
    memset(r, 0, sizeof *r);
    if (field_u64(line, "index", &idx) != 0 || idx > UINT32_MAX ||
        field_u64(line, "band", &band) != 0 || band >= MONTECARLO_BANDS ||
        field_double(line, "max_error_pct", &r->max_error_pct) != 0 ||
        field_double(line, "final_error_counts", &r->final_error_counts) != 0 ||
        field_double(line, "chatter_rms_v", &r->chatter_rms_v) != 0 ||
        field_double(line, "u_max_abs_v", &r->u_max_abs_v) != 0 ||
        field_double(line, "u_req_max_v", &r->u_req_max_v) != 0 ||
        field_bool(line, "feasible", &feas) != 0 || field_bool(line, "bounded", &bnd) != 0 ||
        field_bool(line, "settled", &set) != 0 || field_bool(line, "stable", &stab) != 0 ||
        field_bool(line, "rejected", &rej) != 0) {
        return -1;
    }
    char fname[64];
    const char *fp = json_field(line, "fault");
    if (fp == NULL) {
        return -1;
    }
    if (strncmp(fp, "null", 4) != 0) {
        if (field_str(line, "fault", fname, sizeof fname) != 0 ||
            (r->fault = fault_bit_of(fname)) == 0u) {
            return -1;
        }
    }
    r->index = (uint32_t)idx;
    r->band = (uint32_t)band;
    r->flags = (stab ? REC_STABLE : 0u) | (rej ? REC_REJECTED : 0u) | (feas ? REC_FEASIBLE : 0u) |
               (bnd ? REC_BOUNDED : 0u) | (set ? REC_SETTLED : 0u);
    return 0;
}

static void usage_merge(FILE *f)
{
    fputs("usage: host_sim montecarlo-merge SHARD.json... [--json OUT]\n"
          "  Joins the K files of `host_sim montecarlo --shard I/K --json ...` (all I = 1..K,\n"
          "  same runs, seed, controller, plant model) into the summary and JSON the\n"
          "  unsharded run would have written (byte-identical). Prints the summary.\n",
          f);
}

/* Read one shard file into the study-wide records; fills *s from the
 * first file and checks the others against it. */
static int merge_file(const char *path, montecarlo_set_t *s, bool first_file, bool *seen_shard,
                      montecarlo_buf_t *b, uint32_t *have)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        cli_error("cannot read '%s': %s", path, strerror(errno));
        return 1;
    }
    size_t cap = 0;
    char *line = NULL;
    ssize_t len = getline(&line, &cap, f);
    montecarlo_set_t h;
    memset(&h, 0, sizeof h);
    /* --gear-stiffness, recorded in the header only when it was given */
    h.gear_k_nm_rad = nan("");
    if (len > 0 && field_double(line, "gear_stiffness_nm_rad", &h.gear_k_nm_rad) != 0) {
        h.gear_k_nm_rad = nan("");
    }
    uint64_t runs = 0, seed = 0, first = 0;
    char ctrl[32], model[32], shard[32];
    int rc = 0;
    if (len <= 0 || field_u64(line, "runs", &runs) != 0 || field_u64(line, "seed", &seed) != 0 ||
        field_str(line, "controller", ctrl, sizeof ctrl) != 0 ||
        field_str(line, "plant_model", model, sizeof model) != 0 ||
        field_str(line, "shard", shard, sizeof shard) != 0 ||
        field_u64(line, "first", &first) != 0 || runs < 1u || runs > MONTECARLO_MAX_RUNS ||
        parse_shard("shard", shard, &h.shard, &h.shards) != 0) {
        cli_error("'%s' is not a shard file of host_sim montecarlo --shard", path);
        rc = 2;
    }
    int ci = -1, mi = -1;
    for (int k = 0; rc == 0 && k < SIM_CONTROLLERS; ++k) {
        ci = strcmp(ctrl, sim_controller_names[k]) == 0 ? k : ci;
    }
    for (int k = 0; rc == 0 && k < SIM_PLANT_MODELS; ++k) {
        mi = strcmp(model, sim_plant_model_names[k]) == 0 ? k : mi;
    }
    if (rc == 0 && (ci < 0 || mi < 0)) {
        cli_error("'%s': unknown controller '%s' or plant model '%s'", path, ctrl, model);
        rc = 2;
    }
    if (rc == 0) {
        h.runs = (uint32_t)runs;
        h.seed = seed;
        h.controller = ci;
        h.model = (sim_plant_model_t)mi;
        set_share(&h);
        if (h.first != first) {
            cli_error("'%s': first index %llu, shard %u/%u of %u runs starts at %u", path,
                      (unsigned long long)first, h.shard, h.shards, h.runs, h.first);
            rc = 2;
        }
    }
    if (rc == 0 && first_file) {
        *s = h;
        s->shard = 0u;
        s->count = s->runs;
        s->first = 0u;
        if (buf_alloc(b, s->runs) != 0) {
            rc = 1;
        }
    } else if (rc == 0 && (h.runs != s->runs || h.seed != s->seed ||
                           h.controller != s->controller || h.model != s->model ||
                           h.shards != s->shards ||
                           isnan(h.gear_k_nm_rad) != isnan(s->gear_k_nm_rad) ||
                           (!isnan(h.gear_k_nm_rad) && h.gear_k_nm_rad != s->gear_k_nm_rad))) {
        cli_error("'%s' belongs to another study (runs, seed, controller, plant model, gear "
                  "stiffness or K "
                  "differ from the first file)",
                  path);
        rc = 2;
    }
    if (rc == 0 && seen_shard[h.shard - 1u]) {
        cli_error("'%s': shard %u/%u given twice", path, h.shard, h.shards);
        rc = 2;
    }
    if (rc == 0) {
        seen_shard[h.shard - 1u] = true;
    }
    uint32_t got = 0;
    bool in_results = false;
    while (rc == 0 && (len = getline(&line, &cap, f)) > 0) {
        if (!in_results) {
            in_results = strstr(line, "\"results\": [") != NULL;
            continue;
        }
        if (strncmp(line, "  {\"index\"", 10) != 0) {
            continue;
        }
        montecarlo_rec_t r;
        if (parse_result(line, &r) != 0 || r.index < h.first || r.index - h.first >= h.count) {
            cli_error("'%s': a result line is damaged or outside the shard", path);
            rc = 2;
            break;
        }
        if (b->order[r.index] != 0u) {
            cli_error("'%s': run %u appears twice", path, r.index);
            rc = 2;
            break;
        }
        b->recs[r.index] = r;
        b->order[r.index] = 1u; /* seen marker; reset before the summary */
        got++;
    }
    if (rc == 0 && got != h.count) {
        cli_error("'%s': %u of the shard's %u runs present (truncated file?)", path, got,
                  h.count);
        rc = 2;
    }
    free(line);
    fclose(f);
    *have += got;
    return rc;
}

int montecarlo_merge_main(int argc, char **argv)
{
    const char *json_path = NULL;
    const char *files[4096];
    uint32_t nfiles = 0;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--json") == 0) {
            if (i + 1 >= argc) {
                cli_error("--json needs a file name");
                return 2;
            }
            json_path = argv[++i];
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage_merge(stdout);
            return 0;
        } else if (a[0] == '-' && a[1] == '-') {
            cli_error("montecarlo-merge: unknown option '%s' (see host_sim montecarlo-merge "
                      "--help)",
                      a);
            return 2;
        } else if (nfiles >= sizeof files / sizeof files[0]) {
            cli_error("montecarlo-merge: at most %zu files (merge in stages)",
                      sizeof files / sizeof files[0]);
            return 2;
        } else {
            files[nfiles++] = a;
        }
    }
    if (nfiles == 0u) {
        cli_error("montecarlo-merge needs the shard files (see host_sim montecarlo-merge --help)");
        return 2;
    }
    FILE *jf = NULL;
    if (json_path != NULL && (jf = outpath_open(json_path)) == NULL) {
        return 1;
    }
    montecarlo_set_t s;
    memset(&s, 0, sizeof s);
    montecarlo_buf_t b = {NULL, NULL, NULL};
    bool *seen = calloc(MONTECARLO_MAX_SHARDS, sizeof *seen);
    uint32_t have = 0;
    int rc = seen == NULL ? 1 : 0;
    for (uint32_t k = 0; rc == 0 && k < nfiles; ++k) {
        rc = merge_file(files[k], &s, k == 0u, seen, &b, &have);
    }
    if (rc == 0 && have != s.runs) {
        uint32_t missing = 0;
        for (uint32_t k = 0; k < s.shards; ++k) {
            if (!seen[k]) {
                missing = k + 1u;
                break;
            }
        }
        cli_error("montecarlo-merge: %u of %u runs; shard %u/%u is missing", have, s.runs,
                  missing, s.shards);
        rc = 2;
    }
    free(seen);
    if (rc != 0) {
        buf_free(&b);
        outpath_abandon(jf, json_path);
        return rc;
    }
    memset(b.order, 0, sizeof(uint32_t) * s.runs);
    s.shards = 0u;
    printf("montecarlo-merge: %u files, %u runs, seed %llu, controller %s, plant %s\n", nfiles,
           s.runs, (unsigned long long)s.seed, sim_controller_name(s.controller),
           sim_plant_model_name(s.model));
    print_text(&s, b.recs, b.tmp, b.order);
    if (jf != NULL) {
        rc = finish_json(jf, json_path, &s, &b);
    }
    buf_free(&b);
    return rc;
}
