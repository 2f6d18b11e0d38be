/*
 * montecarlo.c - `host_sim montecarlo`.
 *
 * Run i of a Monte Carlo with seed S draws its plant and move from a
 * splitmix64 stream seeded by mixing (S, i) (see montecarlo_draw), so the
 * result of run i depends on nothing else: not on --jobs, not on order.
 * The HAL host port is a process singleton, so parallelism is by fork():
 * worker w runs i = w, w + J, w + 2J, ... and sends fixed-size records
 * through its own pipe; the parent polls the pipes and files each record
 * under its index.
 */
#include "montecarlo.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stddef.h>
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

#define MONTECARLO_MAX_JOBS 64u
#define MONTECARLO_MAX_RUNS 10000000u
#define MONTECARLO_HOLD_S 2.0 /* hold after the move before the run ends */
#define MONTECARLO_WORST 5u

/* Encoder resolutions drawn with equal probability: a 4096-line encoder
 * in quadrature, a 5000-line one, the paper's 90,000 and a fine one. */
static const uint32_t montecarlo_cpr[] = {16384u, 20000u, 90000u, 360000u};

typedef struct {
    uint32_t index;
    uint32_t flags; /* bit 0: stable, bit 1: sim_run rejected the draw */
    double max_error_pct;
    double final_error_counts;
    double chatter_rms_v;
    double u_max_abs_v;
} montecarlo_rec_t;

static uint64_t montecarlo_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void montecarlo_draw(uint64_t seed, uint32_t index, sim_opts_t *o)
{
    uint64_t st = montecarlo_mix(seed ^ montecarlo_mix(0x6A09E667F3BCC909ull + index));
    const double ln20 = log(20.0);
    o->delta = 1.0;
    o->vary = SIM_VARY_DESIGN;
    o->trajectory = SIM_TRAJ_MOVE;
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
}

/* The exact `host_sim run` command that replays a drawn run (%.17g
 * round-trips every double through strtod). */
static void montecarlo_replay_cmd(FILE *f, const sim_opts_t *o)
{
    fprintf(f,
            "host_sim run --controller %s --trajectory move --amplitude %.17g "
            "--move-time %.17g --duration %.17g --counts-per-rev %u --noise-counts %.17g "
            "--noise-seed %llu --plant-j-scale %.17g --plant-v-scale %.17g "
            "--plant-xi-scale %.17g --plant-k-scale %.17g",
            sim_controller_name(o->controller), o->amplitude_rad, o->move_s, o->duration_s,
            o->counts_per_rev, o->noise_counts, (unsigned long long)o->noise_seed,
            o->plant_j_scale, o->plant_v_scale, o->plant_xi_scale, o->plant_k_scale);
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

static void montecarlo_worker(int fd, uint64_t seed, int controller, uint32_t runs,
                              uint32_t first, uint32_t stride)
{
    for (uint32_t i = first; i < runs; i += stride) {
        sim_opts_t o;
        sim_opts_default(&o);
        o.controller = controller;
        montecarlo_draw(seed, i, &o);
        sim_result_t r;
        montecarlo_rec_t rec;
        memset(&rec, 0, sizeof rec);
        rec.index = i;
        char err[160];
        if (sim_run(&o, &r, NULL, err, sizeof err) != 0) {
            rec.flags = 2u;
        } else {
            rec.flags = r.stable ? 1u : 0u;
            rec.max_error_pct = r.max_error_pct;
            rec.final_error_counts = r.final_error_counts;
            rec.chatter_rms_v = r.chatter_rms_v;
            rec.u_max_abs_v = r.u_max_abs_v;
        }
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

/* Run all records with `jobs` workers; 0 on success. */
static int montecarlo_collect(uint64_t seed, int controller, uint32_t runs, uint32_t jobs,
                              montecarlo_rec_t *recs, bool progress)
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
            montecarlo_worker(p[1], seed, controller, runs, w, jobs);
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
                if (part[w].index >= runs) {
                    rc = 1;
                    break;
                }
                recs[part[w].index] = part[w];
                got++;
            }
        }
        if (progress && (got - last_shown >= 200u || got == runs)) {
            fprintf(stderr, "\rmontecarlo: %u/%u runs", got, runs);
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
    if (rc == 0 && got != runs) {
        cli_error("montecarlo: %u of %u runs came back from the workers", got, runs);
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
    double p50, p90, p99, max;
} montecarlo_pct_t;

static montecarlo_pct_t pct_of(const montecarlo_rec_t *recs, uint32_t n, size_t offset,
                               double *tmp)
{
    for (uint32_t i = 0; i < n; ++i) {
        memcpy(&tmp[i], (const char *)&recs[i] + offset, sizeof(double));
    }
    qsort(tmp, n, sizeof(double), cmp_double);
    montecarlo_pct_t p = {pct_sorted(tmp, n, 50.0), pct_sorted(tmp, n, 90.0),
                          pct_sorted(tmp, n, 99.0), tmp[n - 1u]};
    return p;
}

static void usage_mc(FILE *f)
{
    fputs("usage: host_sim montecarlo [--runs N] [--seed S] [--controller paper|robust|pid]\n"
          "                           [--jobs J] [--json FILE]\n"
          "  Run N closed-loop moves (1000), each on a plant and move drawn from seed S (1)\n"
          "  and the run index: J log-uniform over [J/20, 20 J]; xi, v uniform +/-50 %;\n"
          "  k uniform +/-20 %; encoder 16384, 20000, 90000 or 360000 counts/rev with\n"
          "  equal probability; noise uniform 0..1.5 counts RMS; amplitude uniform\n"
          "  0.2..2 rad with random sign; move time uniform 0.5..2 s; the run ends 2 s\n"
          "  after the move. The controller is designed at the nominal plant.\n"
          "  --jobs J forks J worker processes (1); results do not depend on J.\n"
          "  Prints percentiles of E%, final error and chatter, the stable count, the\n"
          "  wall time and, for the worst runs, the `host_sim run` command replaying each.\n"
          "  --json FILE also writes the summary and every run.\n",
          f);
}

static void print_pct(FILE *f, const char *name, const montecarlo_pct_t *p)
{
    fprintf(f, "\"%s\": {\"p50\": %.6g, \"p90\": %.6g, \"p99\": %.6g, \"max\": %.6g}", name,
            p->p50, p->p90, p->p99, p->max);
}

int montecarlo_main(int argc, char **argv)
{
    uint32_t runs = 1000u;
    uint64_t seed = 1u;
    uint32_t jobs = 1u;
    int controller = 0;
    const char *json_path = NULL;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--runs") == 0) {
            if (cli_parse_u32(a, val, &runs) != 0) {
                return 2;
            }
            if (runs < 1u || runs > MONTECARLO_MAX_RUNS) {
                cli_error("--runs must be between 1 and %u", MONTECARLO_MAX_RUNS);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--seed") == 0) {
            if (cli_parse_u64(a, val, &seed) != 0) {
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
            if (cli_parse_choice(a, val, sim_controller_names, SIM_CONTROLLERS, &controller) != 0) {
                return 2;
            }
            i++;
        } else if (strcmp(a, "--json") == 0) {
            if (val == NULL) {
                cli_error("--json needs a file name");
                return 2;
            }
            json_path = val;
            i++;
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage_mc(stdout);
            return 0;
        } else {
            cli_error("montecarlo: unknown option '%s' (see host_sim montecarlo --help)", a);
            return 2;
        }
    }
    if (jobs > runs) {
        jobs = runs;
    }

    montecarlo_rec_t *recs = calloc(runs, sizeof *recs);
    double *tmp = malloc(sizeof(double) * runs);
    uint32_t *order = malloc(sizeof(uint32_t) * runs);
    if (recs == NULL || tmp == NULL || order == NULL) {
        free(recs);
        free(tmp);
        free(order);
        cli_error("out of memory for %u runs", runs);
        return 1;
    }
    const double t0 = now_s();
    int rc = montecarlo_collect(seed, controller, runs, jobs, recs,
                                isatty(STDERR_FILENO) != 0);
    const double wall_s = now_s() - t0;
    if (rc != 0) {
        free(recs);
        free(tmp);
        free(order);
        return rc;
    }

    uint32_t n_stable = 0, n_rejected = 0;
    for (uint32_t i = 0; i < runs; ++i) {
        n_stable += (recs[i].flags & 1u) ? 1u : 0u;
        n_rejected += (recs[i].flags & 2u) ? 1u : 0u;
    }
    const montecarlo_pct_t pe = pct_of(recs, runs, offsetof(montecarlo_rec_t, max_error_pct), tmp);
    const montecarlo_pct_t pf =
        pct_of(recs, runs, offsetof(montecarlo_rec_t, final_error_counts), tmp);
    const montecarlo_pct_t pc = pct_of(recs, runs, offsetof(montecarlo_rec_t, chatter_rms_v), tmp);

    /* Worst runs: unstable first, then by E%; a simple partial selection. */
    for (uint32_t i = 0; i < runs; ++i) {
        order[i] = i;
    }
    const uint32_t nworst = runs < MONTECARLO_WORST ? runs : MONTECARLO_WORST;
    for (uint32_t k = 0; k < nworst; ++k) {
        uint32_t best = k;
        for (uint32_t j = k + 1u; j < runs; ++j) {
            const montecarlo_rec_t *a = &recs[order[j]];
            const montecarlo_rec_t *b = &recs[order[best]];
            const bool a_bad = (a->flags & 1u) == 0u;
            const bool b_bad = (b->flags & 1u) == 0u;
            if ((a_bad && !b_bad) || (a_bad == b_bad && a->max_error_pct > b->max_error_pct)) {
                best = j;
            }
        }
        const uint32_t t = order[k];
        order[k] = order[best];
        order[best] = t;
    }

    const char *cname = sim_controller_name(controller);
    printf("montecarlo: %u runs, seed %llu, controller %s, %u job%s\n", runs,
           (unsigned long long)seed, cname, jobs, jobs == 1u ? "" : "s");
    printf("  stable                 %u / %u%s\n", n_stable, runs,
           n_rejected ? " (some draws rejected)" : "");
    printf("  %-22s %10s %10s %10s %10s\n", "", "p50", "p90", "p99", "max");
    printf("  %-22s %10.3f %10.3f %10.3f %10.3f\n", "E% (max |error|/Theta)", pe.p50, pe.p90,
           pe.p99, pe.max);
    printf("  %-22s %10.2f %10.2f %10.2f %10.2f\n", "final error [counts]", pf.p50, pf.p90,
           pf.p99, pf.max);
    printf("  %-22s %10.4f %10.4f %10.4f %10.4f\n", "chatter RMS [V]", pc.p50, pc.p90, pc.p99,
           pc.max);
    printf("  wall time              %.3f s (%.3f ms per run)\n", wall_s,
           1e3 * wall_s / (double)runs);
    printf("  worst runs (replay with the command shown):\n");
    for (uint32_t k = 0; k < nworst; ++k) {
        const montecarlo_rec_t *w = &recs[order[k]];
        sim_opts_t o;
        sim_opts_default(&o);
        o.controller = controller;
        montecarlo_draw(seed, w->index, &o);
        printf("  run %u: E%% %.3f, final %.2f counts, chatter %.4f V, %s\n    ", w->index,
               w->max_error_pct, w->final_error_counts, w->chatter_rms_v,
               (w->flags & 1u) ? "stable" : "NOT stable");
        montecarlo_replay_cmd(stdout, &o);
        fputc('\n', stdout);
    }

    if (json_path != NULL) {
        FILE *jf = fopen(json_path, "w");
        if (jf == NULL) {
            cli_error("cannot write '%s': %s", json_path, strerror(errno));
            rc = 1;
        } else {
            fprintf(jf,
                    "{\"runs\": %u, \"seed\": %llu, \"controller\": \"%s\", \"jobs\": %u, "
                    "\"hold_s\": %.3g, \"wall_s\": %.6g, \"stable\": %u, \"rejected\": %u,\n ",
                    runs, (unsigned long long)seed, cname, jobs, MONTECARLO_HOLD_S, wall_s,
                    n_stable, n_rejected);
            print_pct(jf, "max_error_pct", &pe);
            fputs(", ", jf);
            print_pct(jf, "final_error_counts", &pf);
            fputs(", ", jf);
            print_pct(jf, "chatter_rms_v", &pc);
            fputs(",\n \"worst\": [", jf);
            for (uint32_t k = 0; k < nworst; ++k) {
                fprintf(jf, "%s%u", k ? ", " : "", order[k]);
            }
            fputs("],\n \"results\": [\n", jf);
            for (uint32_t i = 0; i < runs; ++i) {
                sim_opts_t o;
                sim_opts_default(&o);
                o.controller = controller;
                montecarlo_draw(seed, i, &o);
                const montecarlo_rec_t *r = &recs[i];
                fprintf(jf,
                        "  {\"index\": %u, \"j_scale\": %.17g, \"v_scale\": %.17g, "
                        "\"xi_scale\": %.17g, \"k_scale\": %.17g, \"counts_per_rev\": %u, "
                        "\"noise_counts\": %.17g, \"noise_seed\": %llu, \"amplitude_rad\": %.17g, "
                        "\"move_s\": %.17g, \"duration_s\": %.17g, \"max_error_pct\": %.17g, "
                        "\"final_error_counts\": %.17g, \"chatter_rms_v\": %.17g, "
                        "\"u_max_abs_v\": %.17g, \"stable\": %s, \"replay\": \"",
                        i, o.plant_j_scale, o.plant_v_scale, o.plant_xi_scale, o.plant_k_scale,
                        o.counts_per_rev, o.noise_counts, (unsigned long long)o.noise_seed,
                        o.amplitude_rad, o.move_s, o.duration_s, r->max_error_pct,
                        r->final_error_counts, r->chatter_rms_v, r->u_max_abs_v,
                        (r->flags & 1u) ? "true" : "false");
                montecarlo_replay_cmd(jf, &o);
                fputs(i + 1u < runs ? "\"},\n" : "\"}\n", jf);
            }
            fputs(" ]}\n", jf);
            if (fclose(jf) != 0) {
                cli_error("writing '%s' failed", json_path);
                rc = 1;
            }
        }
    }
    free(recs);
    free(tmp);
    free(order);
    return rc;
}
