/* SPDX-License-Identifier: MIT */
/*
 * options.h - the harness options shared by run, sweep (and any command that
 * takes a run's options): one table of name, field, kind and limits, so a
 * new option is one line there plus its --help text.
 */
#ifndef OPTIONS_H
#define OPTIONS_H

#include <stdbool.h>
#include <stdio.h>

#include "sim.h"

/* If argv[*i] is a shared option: parse its value (argv[*i + 1]) into o,
 * advance *i past it and return 1; 0 if it is not one of them; -1 (with a
 * one-line message naming the limit) on a bad value. *move_time_set notes
 * an explicit --move-time (a sine's default period differs). */
int options_parse(int argc, char **argv, int *i, sim_opts_t *o, bool *move_time_set);

/* A directory for output files: exists as one, or is created. -1 with a
 * message otherwise. */
int options_ensure_dir(const char *dir);

/* An option naming a file or directory (opt, then its value val, which may
 * be NULL at the end of argv): *path = val and 0, or -1 with "OPT needs a
 * path". */
int options_path(const char *opt, const char *val, const char **path);

/* The last branch of every command's option loop: --help / -h prints
 * usage to stdout and gives 0; anything else is the one-line error
 * "CMD: unknown option 'A' (see SEE)" and 2. The caller returns it. */
int options_help_or_unknown(const char *cmd, const char *a, void (*usage)(FILE *f),
                            const char *see);

/* After the loop: a sine's period defaults to 2 s unless --move-time was
 * given (a move's duration defaults to 1 s). */
void options_finish(sim_opts_t *o, bool move_time_set);

#endif /* OPTIONS_H */
