/* filecopy.c: a temporary file's bytes appended to an output file by the
 * system, without passing through the program.
 *
 * synth's JSON keeps its "phonemes" array in a temporary file until the
 * frames are written (the library gives a phoneme's targets before the
 * frames that show them), then appends it: some 35 MB an hour, which a
 * copy through the program reads and writes again. copy_file_range (Linux
 * 4.5, glibc 2.27) moves the bytes inside the kernel. Where it is missing,
 * or the output is not a regular file (a pipe), the caller copies as
 * before. */
#define _GNU_SOURCE
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

int cli_append_file(FILE *from, FILE *to)
{
#if defined(__linux__) && defined(__GLIBC__) && \
    (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 27))
    if (fflush(from) != 0 || fflush(to) != 0)
        return -1;
    int in = fileno(from), outfd = fileno(to);
    struct stat a, b;
    if (in < 0 || outfd < 0 || fstat(in, &a) != 0 || fstat(outfd, &b) != 0 ||
        !S_ISREG(a.st_mode) || !S_ISREG(b.st_mode))
        return -1;
    loff_t off = 0;
    size_t left = (size_t)a.st_size;
    while (left > 0) {
        ssize_t n = copy_file_range(in, &off, outfd, NULL, left, 0);
        if (n <= 0) {
            if (n == 0)
                errno = EIO; /* the file ended before its size: say so, not "Success" */
            /* nothing copied yet: the caller's copy can start from 0 */
            return off == 0 ? -1 : -2;
        }
        left -= (size_t)n;
    }
    /* the stream's own idea of where it is follows the descriptor's */
    return fseeko(to, 0, SEEK_END) == 0 ? 0 : -2;
#else
    (void)from;
    (void)to;
    return -1;
#endif
}
