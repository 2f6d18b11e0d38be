/* SPDX-License-Identifier: MIT */
/*
 * store_file.h - mc_store_t on a host file (the MCU port uses a flash
 * sector instead). Writes go to PATH.tmp, then rename, so a crash leaves
 * the old record or the new one, never half of each; a failed write
 * removes PATH.tmp.
 *
 * What the store refuses or reports (docs/can.md "Parameter persistence"):
 *   - a path longer than STORE_FILE_PATH_MAX characters: store_file_init
 *     fails (the old code cut it and saved elsewhere);
 *   - a path that exists and is not a regular file (FIFO, device,
 *     directory, socket): store_file_init fails (a FIFO hung start-up);
 *   - a file that exists but cannot be read (permissions, I/O error, or it
 *     became a non-regular file): read returns -1, which the drive reports
 *     as param_src "unreadable" (and then refuses SAVE unless told).
 * A missing file is "nothing stored yet" (read returns 0).
 */
#ifndef STORE_FILE_H
#define STORE_FILE_H

#include <stddef.h>
#include "mc_params.h"

/* Room for PATH plus ".tmp" and the terminating NUL in path[]. */
#define STORE_FILE_PATH_MAX 507u

typedef struct {
    char path[STORE_FILE_PATH_MAX + 5u];
} store_file_t;

/* Fill st with the file store for path (which need not exist). 0, or -1
 * with a one-line reason in err (path too long, not a regular file). */
int store_file_init(store_file_t *sf, mc_store_t *st, const char *path, char *err, size_t errlen);

#endif /* STORE_FILE_H */
