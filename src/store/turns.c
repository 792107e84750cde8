/* turns.c — long writes that take turns with short ones, and locks that die
 * with their holder (see db.h).
 *
 * SQLite lets one writer in at a time and queues no one: a command that
 * finds the store locked polls, and a writer that commits and begins again
 * at once wins nearly every time. So a command waiting for the write lock
 * says so, holding a shared lock on one byte of the store file while it
 * polls; a long writer commits once its transaction has had the lock for
 * SL_DB_TURN_S and, before it begins again, waits while anyone says so (at
 * most SL_DB_YIELD_S). A campaign being written holds an exclusive lock on a
 * byte of its own, so that rows whose lock no one holds are known to be
 * abandoned.
 *
 * The locks are open file description locks (F_OFD_SETLK): held per open
 * file, not per process, so SQLite closing its own descriptors never drops
 * them, and released by the kernel when the holder dies. They lie far past
 * the bytes SQLite locks (around 1 GiB), and neither kind meets the other. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "model/err.h"
#include "store/db.h"

#define LOCK_WAITING ((off_t)1 << 40)
#define LOCK_CAMPAIGN(id) (LOCK_WAITING + 1 + (off_t)(id))

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void nap_ms(long ms)
{
    struct timespec t = {.tv_sec = 0, .tv_nsec = ms * 1000000L};
    while (nanosleep(&t, &t) != 0 && errno == EINTR) {
    }
}

/* F_RDLCK, F_WRLCK or F_UNLCK on one byte, without waiting: 0 or -1 */
static int lock_byte(int fd, off_t at, short type)
{
    struct flock l = {.l_type = type, .l_whence = SEEK_SET, .l_start = at, .l_len = 1};
    return fcntl(fd, F_OFD_SETLK, &l);
}

/* 1 when another open file holds a lock that an exclusive one at AT meets */
static int held_elsewhere(int fd, off_t at)
{
    struct flock l = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = at, .l_len = 1};
    return fcntl(fd, F_OFD_GETLK, &l) == 0 && l.l_type != F_UNLCK;
}

int sl_db_locks_open(struct sl_store *st, struct sl_err *err)
{
    st->lock_fd = open(st->path, O_RDWR | O_CLOEXEC);
    if (st->lock_fd < 0)
        return sl_err_set(err, "%s: cannot open the store: %s", st->path, strerror(errno));
    return 0;
}

void sl_db_locks_close(struct sl_store *st)
{
    if (st->lock_fd >= 0)
        close(st->lock_fd); /* every lock it held goes with it */
    st->lock_fd = -1;
    st->waiting = 0;
}

int sl_db_busy(void *arg, int count)
{
    struct sl_store *st = arg;
    if (count == 0) {
        st->busy_since = now_s();
        if (st->lock_fd >= 0 && !st->waiting)
            st->waiting = lock_byte(st->lock_fd, LOCK_WAITING, F_RDLCK) == 0;
    }
    if (now_s() - st->busy_since >= SL_DB_BUSY_S) {
        sl_db_unwait(st);
        return 0;
    }
    nap_ms(1);
    return 1;
}

void sl_db_unwait(struct sl_store *st)
{
    if (st->waiting)
        lock_byte(st->lock_fd, LOCK_WAITING, F_UNLCK);
    st->waiting = 0;
}

void sl_db_turn_begun(struct sl_store *st)
{
    st->turn_since = now_s();
}

int sl_db_turn_over(const struct sl_store *st)
{
    return now_s() - st->turn_since >= st->turn_s;
}

void sl_db_yield(struct sl_store *st)
{
    double since = now_s();
    while (st->lock_fd >= 0 && held_elsewhere(st->lock_fd, LOCK_WAITING) &&
           now_s() - since < SL_DB_YIELD_S)
        nap_ms(1);
}

int sl_db_hold_campaign(struct sl_store *st, int64_t id, struct sl_err *err)
{
    if (st->lock_fd < 0)
        return sl_err_set(err, "%s: the store is read-only", st->path);
    if (lock_byte(st->lock_fd, LOCK_CAMPAIGN(id), F_WRLCK) == 0)
        return 1;
    if (errno == EAGAIN || errno == EACCES)
        return 0;
    return sl_err_set(err, "%s: cannot lock campaign %lld: %s", st->path, (long long)id,
                      strerror(errno));
}

void sl_db_release_campaign(struct sl_store *st, int64_t id)
{
    if (st->lock_fd >= 0)
        lock_byte(st->lock_fd, LOCK_CAMPAIGN(id), F_UNLCK);
}
