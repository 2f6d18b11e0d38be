/* SPDX-License-Identifier: MIT */
/* store_file.c - mc_store_t on a host file (the MCU port uses a flash sector instead); contract in
 * store_file.h. */
#include "store_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int32_t file_read(void *ctx, uint8_t *buf, uint32_t len)
{
    const store_file_t *sf = ctx;
    /* O_NONBLOCK: a FIFO put here after start-up must not hang the drive. */
    const int fd = open(sf->path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return errno == ENOENT ? 0 : -1; /* missing: nothing stored yet */
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return -1;
    }
    uint32_t n = 0;
    while (n < len) {
        const ssize_t r = read(fd, buf + n, len - n);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r < 0) {
            close(fd);
            return -1;
        }
        if (r == 0) {
            break;
        }
        n += (uint32_t)r;
    }
    close(fd);
    return (int32_t)n;
}

static int write_all(int fd, const uint8_t *buf, uint32_t len)
{
    uint32_t n = 0;
    while (n < len) {
        const ssize_t r = write(fd, buf + n, len - n);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            return -1;
        }
        n += (uint32_t)r;
    }
    return 0;
}

static int32_t file_write(void *ctx, const uint8_t *buf, uint32_t len)
{
    const store_file_t *sf = ctx;
    char tmp[sizeof sf->path + 8u];
    (void)snprintf(tmp, sizeof tmp, "%s.tmp", sf->path);
    struct stat st;
    if (stat(sf->path, &st) == 0 && !S_ISREG(st.st_mode)) {
        return -1; /* never replace a directory, FIFO or device */
    }
    /* O_NOFOLLOW: a symlink planted at PATH.tmp is not written through. */
    const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC,
                        0644);
    if (fd < 0) {
        return -1;
    }
    int bad = write_all(fd, buf, len);
    if (bad == 0 && fsync(fd) != 0) {
        bad = -1;
    }
    if (close(fd) != 0) {
        bad = -1;
    }
    if (bad == 0 && rename(tmp, sf->path) == 0) {
        return 0;
    }
    (void)unlink(tmp); /* a failed save leaves nothing behind */
    return -1;
}

int store_file_init(store_file_t *sf, mc_store_t *st, const char *path, char *err, size_t errlen)
{
    const size_t n = strlen(path);
    if (n == 0u || n > STORE_FILE_PATH_MAX) {
        (void)snprintf(err, errlen, "store path has %zu characters; it must have 1 to %u", n,
                       (unsigned)STORE_FILE_PATH_MAX);
        return -1;
    }
    struct stat sb;
    if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
        (void)snprintf(err, errlen, "store '%s' exists and is not a regular file (%s)", path,
                       S_ISFIFO(sb.st_mode)  ? "a FIFO"
                       : S_ISDIR(sb.st_mode) ? "a directory"
                       : S_ISCHR(sb.st_mode) || S_ISBLK(sb.st_mode) ? "a device"
                                                                     : "a socket or other");
        return -1;
    }
    (void)snprintf(sf->path, sizeof sf->path, "%s", path);
    st->read = file_read;
    st->write = file_write;
    st->ctx = sf;
    return 0;
}
