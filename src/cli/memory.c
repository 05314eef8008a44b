/* memory.c: how the program takes its memory from the system.
 *
 * A run allocates a few large arrays (the text of a phoneme file, the
 * library's phonemes read from it, the utterance's copy of them, the output
 * buffers) and frees some before the next. Each page of memory new to the
 * process costs a page fault when first written, and in a virtual machine a
 * fault costs 5 to 15 us (tools/bench_cli.py: an hour of speech to .fap took
 * 2,120 faults, a fifth of its time). Two things make them fewer:
 *
 * - with glibc, freed memory stays in the heap for the next allocation
 *   instead of going back to the system (its defaults give each large block
 *   a mapping of its own, unmapped when freed): 1,600 faults;
 * - cli_prefault() asks the system, in one call, for the pages an input
 *   will need (MADV_POPULATE_WRITE, Linux 5.14), a tenth of the cost of
 *   faulting them one at a time: 120 faults.
 *
 * Both only change how fast memory comes, never what a run computes; on
 * other systems they do nothing. */
#define _DEFAULT_SOURCE
#include "cli.h"

#include <stdint.h>
#include <stdlib.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

void cli_memory_init(void)
{
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
    /* the process is short-lived, or small (say): holding what it freed
     * costs nothing */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

void cli_prefault(size_t bytes)
{
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(MADV_POPULATE_WRITE)
    /* below the mapping threshold the block is the heap's top, which the
     * allocations after it reuse once it is freed */
    if (bytes < ((size_t)1 << 20) || bytes > ((size_t)31 << 20))
        return;
    char *p = malloc(bytes);
    if (!p)
        return;
    uintptr_t page = 4096;
    uintptr_t a = ((uintptr_t)p + page - 1) & ~(page - 1);
    uintptr_t b = ((uintptr_t)p + bytes) & ~(page - 1);
    if (b > a)
        (void)madvise((void *)a, b - a, MADV_POPULATE_WRITE); /* a hint: may fail */
    free(p);
#else
    (void)bytes;
#endif
}
