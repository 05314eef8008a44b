/* emolip_bench.c: how fast emolip is, how far behind its input it streams,
 * how much memory it holds, and how long its data take to load.
 *
 * Prints Markdown tables (for docs/BENCHMARKS.md) of:
 *   throughput  the whole pipeline, phonemes in and frames out, on real
 *               Festival segment sequences of Italian and English sentences
 *               repeated to --hours of speech, at 25 and 100 fps: frames in
 *               memory, .fap text, .fap file, CSV text, CSV file, the ARKit
 *               blend-shape weights of the frames (data/rigs/arkit.rig) in
 *               memory, frames in memory with the emotion changing in the
 *               middle of every sentence, and .fap and CSV text in memory
 *               formatted a block of frames a call (emolip_format_frames;
 *               the text and its hash are those of the rows a frame a call);
 *   streaming   one phoneme pushed at a time: how far the released frames
 *               lag behind the last pushed phoneme (phonemes, ms of speech)
 *               and the CPU time per push;
 *   memory      peak resident memory of a fresh process loading only, then
 *               streaming 1 minute, 1 hour and 10 hours, and the growth;
 *   start-up    loading the default database and the language tables;
 * with the machine, the compiler, the flags, the library version and the
 * exact command, then the goals it checks and whether each is
 * reached.
 *
 * The benchmark needs no Festival: the segments below were produced once
 * with festival 2.5 (see bench/README.md) and are embedded as data.
 *
 * Usage: emolip_bench [--hours H] [--reps N] [--quick] [--data-dir DIR]
 *                     [--out-dir DIR] [--cpu N] [--checksum]
 * POSIX (fork, exec, clock_gettime); the Linux-specific parts (/proc, the
 * CPU pinning) fall back to getrusage and "unknown" elsewhere. */
#define _GNU_SOURCE /* clock_gettime, fork, sched_setaffinity, uname */

#include "emolip.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sched.h>
#endif

/* Set by bench/CMakeLists.txt. */
#ifndef EMOLIP_BENCH_DATADIR
#define EMOLIP_BENCH_DATADIR "."
#endif
#ifndef EMOLIP_BENCH_COMPILER
#define EMOLIP_BENCH_COMPILER "unknown compiler"
#endif
#ifndef EMOLIP_BENCH_CFLAGS
#define EMOLIP_BENCH_CFLAGS "unknown flags"
#endif
#ifndef EMOLIP_BENCH_BUILD_TYPE
#define EMOLIP_BENCH_BUILD_TYPE "unknown"
#endif

/* The goals the benchmark checks. */
#define GOAL_RTF_MEMORY 250000.0 /* x real time, 25 fps, frames in memory */
#define GOAL_CHANGES_SHARE 0.8   /* an emotion change in every sentence: at
                                    least this share of the constant figure */
#define GOAL_RTF_FAP 50000.0     /* x real time, 25 fps, writing .fap */
#define GOAL_GROWTH_KIB 1024.0   /* peak RSS growth, 1 min -> 10 h */
#define GOAL_LOAD_MS 5.0         /* median load of the default database */
/* ARKit weights at least this fraction of the speed
 * of frames alone (25 fps, in memory). */
#define GOAL_ARKIT_FRACTION 0.5

/* ------------------------------------------------------------------------ */
/* The corpus                                                               */
/* ------------------------------------------------------------------------ */

/* Festival's segment files as "END PHONE" pairs (end times in seconds),
 * Italian with voice_lp_diphone (phone set "italian", table it), English
 * with voice_kal_diphone (phone set "radio", table en). Interleaved, so that
 * a stream alternates between the languages. */
typedef struct sentence {
    const char *lang;
    const char *text;
    const char *segs;
} sentence;

static const sentence corpus[] = {
    {"it", "Buongiorno, come stai? Oggi il tempo e bello e andiamo a fare una passeggiata.",
     "0.3000 # 0.3617 b 0.3934 w 0.4453 o 0.4921 n 0.5843 dZ 0.6870 o1 0.7380 r "
     "0.8077 n 0.8901 o 1.1901 # 1.2971 k 1.3583 o1 1.4045 m 1.4724 e 1.5385 s "
     "1.6231 t 1.7182 a1 1.7819 i 2.1819 # 2.2575 O1 2.2938 dZ 2.3948 dZ 2.4615 i "
     "2.5085 i1 2.5551 l 2.6648 t 2.7533 E1 2.8031 m 2.8794 p 2.9703 o 3.0357 e1 "
     "3.1221 b 3.2102 E1 3.2460 l 3.2888 l 3.3640 o 3.4148 e1 3.4622 a 3.5204 n "
     "3.5797 d 3.6414 j 3.7276 a1 3.7807 m 3.8471 o 3.9093 a1 4.0177 f 4.1614 a1 "
     "4.2016 r 4.2694 e 4.3585 u1 4.4002 n 4.4732 a 4.5522 p 4.6138 a 4.6820 s "
     "4.7550 s 4.8178 e 4.8542 dZ 4.9551 dZ 5.0887 a1 5.1781 t 5.2484 a 5.6484 #"},
    {"en", "Good morning, how are you today? The weather is lovely and we are going for a walk.",
     "0.2200 pau 0.3020 g 0.3890 uh 0.4279 d 0.5069 m 0.6665 ao 0.7344 r 0.7846 n "
     "0.8352 ax 0.9173 ng 1.1373 pau 1.2044 hh 1.3871 aw 1.4809 aa 1.5312 r "
     "1.5979 y 1.7133 uw 1.8071 t 1.8626 ax 1.9432 d 2.1230 ey 2.5718 pau "
     "2.6087 dh 2.6486 ax 2.7254 w 2.8179 eh 2.8479 dh 2.9435 er 2.9869 ax "
     "3.0806 z 3.1436 l 3.2208 ah 3.2994 v 3.3580 l 3.5413 iy 3.7613 pau "
     "3.8553 ae 3.8998 n 3.9476 d 4.0046 w 4.1390 iy 4.2210 aa 4.2779 r 4.3594 g "
     "4.5086 ow 4.5526 ax 4.6288 ng 4.7170 f 4.8165 ao 4.8873 r 4.9141 ax "
     "5.0008 w 5.1878 ao 5.3468 k 5.7956 pau"},
    {"it", "La mamma mostra al bambino i colori dell'arcobaleno dopo la pioggia.",
     "0.3000 # 0.3481 l 0.4244 a1 0.4957 m 0.6109 a1 0.6618 m 0.7153 m 0.7883 a "
     "0.8613 m 0.9595 o1 1.0381 s 1.1329 t 1.1739 r 1.2516 a 1.3506 a1 1.3972 l "
     "1.4670 b 1.5337 a 1.5835 m 1.6555 b 1.7520 i1 1.7977 n 1.8727 o 1.9309 i1 "
     "2.0358 k 2.0971 o 2.1489 l 2.2492 o1 2.2892 r 2.3510 i 2.4274 d 2.4705 e "
     "2.5085 l 2.5379 l 2.6176 a 2.6548 r 2.7754 k 2.8492 o 2.9044 b 2.9698 a "
     "3.0129 l 3.1018 e1 3.1425 n 3.2146 o 3.3132 d 3.3813 o1 3.4576 p 3.5241 o "
     "3.5733 l 3.6413 a1 3.7473 p 3.8200 j 3.9366 O1 3.9729 dZ 4.0536 dZ 4.1131 a "
     "4.5131 #"},
    {"en", "The quick brown fox jumps over the lazy dog near the river bank.",
     "0.2200 pau 0.2569 dh 0.3008 ax 0.4343 k 0.4827 w 0.5350 ih 0.5933 k "
     "0.6886 b 0.7322 r 0.9156 aw 0.9997 n 1.1077 f 1.2725 aa 1.3880 k 1.5318 s "
     "1.7518 pau 1.8508 jh 1.9265 ah 1.9909 m 2.0626 p 2.1321 s 2.2562 ow "
     "2.3013 v 2.3933 er 2.4307 dh 2.4705 ax 2.5539 l 2.6987 ey 2.7924 z "
     "2.8774 iy 2.9580 d 3.1862 ao 3.2735 g 3.4935 pau 3.5538 n 3.6027 ih "
     "3.6455 r 3.6758 dh 3.7157 ax 3.7868 r 3.8420 ih 3.8964 v 3.9833 er 4.0909 b "
     "4.3029 ae 4.3871 ng 4.5222 k 4.9710 pau"},
    {"it", "Chiudo la finestra perche fuori fa freddo e il vento soffia forte.",
     "0.3000 # 0.3602 k 0.4041 j 0.4934 u1 0.5606 d 0.6270 o 0.6762 l 0.7384 a1 "
     "0.8468 f 0.8906 i 0.9333 n 1.0291 E1 1.1077 s 1.2025 t 1.2441 r 1.3041 a "
     "1.4100 p 1.4890 E1 1.5323 r 1.6404 k 1.7117 e 1.8201 f 1.8661 w 1.9553 O1 "
     "1.9953 r 2.0571 i 2.1601 f 2.2223 a1 2.3132 f 2.3588 r 2.4400 e1 2.4814 d "
     "2.5487 d 2.6396 o 2.7089 e1 2.7562 i1 2.8153 l 2.8843 v 2.9728 E1 3.0456 n "
     "3.1181 t 3.2015 o 3.3098 s 3.4080 o1 3.4816 f 3.5721 f 3.6247 j 3.6912 a "
     "3.7935 f 3.9111 O1 3.9588 r 4.0617 t 4.1312 e 4.5312 #"},
    {"en", "Please close the window, it is getting cold and the wind is blowing hard.",
     "0.2200 pau 0.3377 p 0.4012 l 0.5106 iy 0.5836 z 0.7053 k 0.7687 l 0.9187 ow "
     "0.9823 z 1.0192 dh 1.0591 ax 1.1362 w 1.1913 ih 1.2486 n 1.3022 d 1.5225 ow "
     "1.7425 pau 1.8103 ih 1.8692 t 1.9383 ih 2.0218 z 2.1043 g 2.2085 eh "
     "2.2965 t 2.3326 ax 2.3931 ng 2.5125 k 2.7248 ow 2.8123 l 2.8819 d "
     "3.1019 pau 3.1959 ae 3.2404 n 3.2757 d 3.3002 dh 3.3401 ax 3.4169 w "
     "3.4677 ih 3.5208 n 3.5596 d 3.6287 ih 3.7121 z 3.8019 b 3.8683 l 4.0278 ow "
     "4.0719 ax 4.1480 ng 4.2269 hh 4.3918 aa 4.4679 r 4.5437 d 4.9925 pau"},
    {"it", "Domani mattina prenderemo il treno per Firenze alle otto in punto.",
     "0.3000 # 0.3631 d 0.4239 o 0.4694 m 0.6040 a1 0.6501 n 0.7023 i 0.7550 m "
     "0.8143 a 0.8648 t 0.9455 t 1.0183 i1 1.0670 n 1.1400 a 1.2212 p 1.2617 r "
     "1.3153 e 1.3702 n 1.4264 d 1.4790 e 1.5141 r 1.5748 e1 1.6279 m 1.7126 o "
     "1.7574 i1 1.8039 l 1.9061 t 1.9517 r 2.0497 E1 2.0904 n 2.1625 o 2.2388 p "
     "2.2797 e1 2.3218 r 2.4305 f 2.4859 i 2.5231 r 2.6178 E1 2.6796 n 2.7755 ts "
     "2.8280 e 2.9270 a1 2.9529 l 2.9944 l 3.0594 e 3.1317 O1 3.1823 t 3.2615 t "
     "3.3365 o 3.3926 i1 3.4414 n 3.5161 p 3.6052 u1 3.6634 n 3.7426 t 3.8162 o "
     "4.2162 #"},
    {"en", "Tomorrow morning we will take the train to London at eight o'clock sharp.",
     "0.2200 pau 0.3095 t 0.3390 ax 0.4485 m 0.5406 aa 0.6361 r 0.7717 ow "
     "0.8529 m 0.9631 ao 0.9987 r 1.0590 n 1.0940 ax 1.1505 ng 1.2043 w 1.2704 iy "
     "1.3287 w 1.3675 ih 1.4211 l 1.5092 t 1.6521 ey 1.7275 k 1.7520 dh 1.7959 ax "
     "1.8994 t 1.9508 r 2.1282 ey 2.2053 n 2.4253 pau 2.5148 t 2.5508 ax 2.6431 l "
     "2.7165 ah 2.7564 n 2.8007 d 2.8368 ax 2.8907 n 2.9524 ax 3.0217 t 3.1684 ey "
     "3.2321 t 3.2876 ax 3.3762 k 3.4275 l 3.5019 aa 3.5761 k 3.7079 sh 3.8728 aa "
     "3.9489 r 4.0785 p 4.5273 pau"},
    {"it", "Non ho capito bene la domanda, puoi ripeterla piu lentamente?",
     "0.3000 # 0.3548 n 0.4166 O1 0.4698 n 0.5423 o1 0.6255 k 0.6793 a 0.7751 p "
     "0.8716 i1 0.9515 t 1.0182 o 1.0888 b 1.1773 E1 1.2187 n 1.2805 e 1.3296 l "
     "1.3976 a1 1.4794 d 1.5403 o 1.5977 m 1.7254 a1 1.7868 n 1.8547 d 1.9277 a "
     "2.2277 # 2.2955 p 2.3447 w 2.4340 O1 2.4923 i 2.5425 r 2.5994 i 2.6644 p "
     "2.7193 e 2.8063 t 2.8982 e1 2.9420 r 2.9952 l 3.0598 a 3.1651 p 3.2468 i1 "
     "3.3070 u 3.3554 l 3.4120 e 3.4734 n 3.5440 t 3.6085 a 3.6597 m 3.7361 e1 "
     "3.8021 n 3.8691 t 3.9386 e 4.3386 #"},
    {"en", "I did not quite understand the question, could you say it again more slowly?",
     "0.2200 pau 0.4004 ay 0.4691 d 0.5295 ih 0.5737 d 0.6229 n 0.7150 aa "
     "0.7900 t 0.8880 k 0.9285 w 1.0377 ay 1.1071 t 1.1833 ah 1.2515 n 1.3013 d "
     "1.3881 er 1.4772 s 1.5428 t 1.6369 ae 1.6915 n 1.7297 d 1.7542 dh 1.7980 ax "
     "1.9342 k 1.9739 w 2.0563 eh 2.1742 s 2.2860 ch 2.3645 ax 2.4416 n "
     "2.6616 pau 2.7457 k 2.8066 uh 2.8473 d 2.8975 y 3.0182 uw 3.1379 s "
     "3.2676 ey 3.3379 ih 3.4016 t 3.4571 ax 3.5391 g 3.6203 eh 3.6749 n 3.7341 m "
     "3.8719 ao 3.9261 r 4.0569 s 4.1233 l 4.2828 ow 4.3736 l 4.5140 iy "
     "4.9628 pau"},
    {"it", "Il professore spiega la lezione di storia agli studenti attenti.",
     "0.3000 # 0.3471 i1 0.3936 l 0.4882 p 0.5293 r 0.5890 o 0.6673 f 0.7265 e "
     "0.7947 s 0.8756 s 0.9783 o1 1.0138 r 1.0938 e 1.1753 s 1.2500 p 1.3010 j "
     "1.3866 E1 1.4488 g 1.5117 a 1.5609 l 1.6644 a1 1.7128 l 1.7694 e 1.7899 ts "
     "1.9042 ts 1.9596 j 2.0210 o1 2.0624 n 2.1249 e 2.1967 d 2.2520 i1 2.3181 s "
     "2.4171 t 2.5346 O1 2.5790 r 2.6272 j 2.6867 a 2.7797 a1 2.8244 L 2.8647 L "
     "2.9386 i 3.0047 s 3.0798 t 3.1419 u 3.2012 d 3.2970 E1 3.3698 n 3.4561 t "
     "3.5142 i 3.5569 a 3.6075 t 3.6944 t 3.7903 E1 3.8630 n 3.9494 t 4.0150 i "
     "4.4150 #"},
    {"en", "The teacher explains the history lesson to a room full of attentive students.",
     "0.2200 pau 0.2569 dh 0.3008 ax 0.3929 t 0.5075 iy 0.6196 ch 0.7152 er "
     "0.7633 ax 0.8547 k 0.9200 s 1.0126 p 1.0551 l 1.1471 ey 1.2165 n 1.2686 z "
     "1.2989 dh 1.3499 ax 1.4382 hh 1.5017 ih 1.5908 s 1.6721 t 1.7663 er "
     "1.8618 iy 1.9563 l 2.0393 eh 2.1953 s 2.2738 ax 2.3509 n 2.5709 pau "
     "2.6604 t 2.7100 ax 2.7467 ax 2.8285 r 2.9215 uw 3.0175 m 3.1112 f 3.1783 uh "
     "3.2613 l 3.3490 ah 3.4009 v 3.4521 ax 3.5405 t 3.6071 eh 3.6617 n 3.7402 t "
     "3.8099 ax 3.8465 v 3.9558 s 4.0281 t 4.1594 uw 4.2400 d 4.2906 ax 4.3809 n "
     "4.4798 t 4.6639 s 5.1127 pau"},
};
#define NSENTENCES (sizeof corpus / sizeof corpus[0])

/* The languages of the corpus; a stream has one session per language. */
static const char *const langs[] = {"it", "en"};
#define NLANGS 2

/* A sentence parsed into phonemes. */
typedef struct utterance {
    int lang;               /* index into langs */
    emolip_phoneme *ph;
    size_t n;
    char *symbols;          /* storage of the symbols */
    double seconds;         /* its duration */
} utterance;

static utterance utts[NSENTENCES];

/* ------------------------------------------------------------------------ */
/* Small helpers                                                            */
/* ------------------------------------------------------------------------ */

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2), noreturn))
#endif
static void die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "emolip_bench: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    exit(1);
}

static double now_s(clockid_t clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double wall_s(void) { return now_s(CLOCK_MONOTONIC); }
static double cpu_s(void) { return now_s(CLOCK_PROCESS_CPUTIME_ID); }

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p)
        die("out of memory");
    return p;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The q-quantile (0..1) of v[0..n-1], sorting v. */
static double quantile(double *v, size_t n, double q)
{
    if (n == 0)
        return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    size_t i = (size_t)(q * (double)(n - 1) + 0.5);
    return v[i < n ? i : n - 1];
}

static double mean(const double *v, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += v[i];
    return n ? s / (double)n : NAN;
}

/* 1234567.8 -> "1,234,568": the big figures read better grouped. */
static const char *grouped(double x, char *buf, size_t cap)
{
    char digits[32];
    snprintf(digits, sizeof digits, "%.0f", x);
    size_t n = strlen(digits), o = 0;
    for (size_t i = 0; i < n && o + 2 < cap; i++) {
        buf[o++] = digits[i];
        size_t left = n - 1 - i;
        if (left > 0 && left % 3 == 0 && digits[i] != '-')
            buf[o++] = ',';
    }
    buf[o] = '\0';
    return buf;
}

/* ------------------------------------------------------------------------ */
/* Options                                                                  */
/* ------------------------------------------------------------------------ */

typedef struct options {
    double hours;         /* speech per throughput run */
    int reps;             /* runs per throughput figure (the median is shown) */
    int loads;            /* loads per start-up figure */
    double mem_short_s;   /* the memory runs */
    double mem_mid_s;
    double mem_long_s;
    double stream_s;      /* speech of the streaming runs */
    int quick;
    int checksum;
    int cpu;              /* -1: not pinned */
    const char *data_dir;
    const char *out_dir;
    const char *only;     /* --only KEY: one run of one throughput row */
    int only_fps;         /* --fps N with --only */
} options;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: emolip_bench [options]\n"
            "  --hours H       speech per throughput run, in hours (default 1)\n"
            "  --reps N        runs per throughput figure; the median is shown "
            "(default 9)\n"
            "  --quick         a smoke run: 36 s of speech, 1 run, short memory "
            "runs\n"
            "  --data-dir DIR  where data/default.emodb and lang_tables/ are\n"
            "                  (default %s)\n"
            "  --out-dir DIR   where the output files are written and removed\n"
            "                  (default $TMPDIR or /tmp)\n"
            "  --cpu N         pin the process to CPU N\n"
            "  --checksum      also print a hash of the frames or text of each "
            "throughput\n"
            "                  row (to check that a change of the code left the "
            "output alone)\n"
            "  --only KEY      one run of one throughput row and nothing else, for "
            "a profiler\n"
            "                  (valgrind --tool=callgrind); KEY is frames, fap-text, "
            "fap-file,\n"
            "                  csv-text, csv-file, changes, arkit, fap-block or "
            "csv-block\n"
            "  --fps N         the frame rate of the --only run (default 25)\n",
            EMOLIP_BENCH_DATADIR);
}

static double parse_num(const char *opt, const char *s, double lo, double hi)
{
    char *end;
    errno = 0;
    double v = s ? strtod(s, &end) : NAN;
    if (!s || errno || end == s || *end || !(v >= lo && v <= hi))
        die("%s needs a number in %g..%g", opt, lo, hi);
    return v;
}

/* The hidden option --memory-child SECONDS runs one memory measurement in
 * a fresh process (see measure_memory); *child_s is set to SECONDS. */
static void parse_options(int argc, char **argv, options *o, double *child_s)
{
    *o = (options){.hours = 1.0,
                   .reps = 9,
                   .loads = 200,
                   .mem_short_s = 60.0,
                   .mem_mid_s = 3600.0,
                   .mem_long_s = 36000.0,
                   .stream_s = 3600.0,
                   .cpu = -1,
                   .only_fps = 25,
                   .data_dir = EMOLIP_BENCH_DATADIR,
                   .out_dir = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp"};
    int hours_given = 0, reps_given = 0;
    *child_s = -1.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--hours")) {
            o->hours = parse_num(a, v, 1e-4, 100.0);
            hours_given = 1;
            i++;
        } else if (!strcmp(a, "--reps")) {
            o->reps = (int)parse_num(a, v, 1, 1000);
            reps_given = 1;
            i++;
        } else if (!strcmp(a, "--quick")) {
            o->quick = 1;
        } else if (!strcmp(a, "--checksum")) {
            o->checksum = 1;
        } else if (!strcmp(a, "--data-dir") && v) {
            o->data_dir = v;
            i++;
        } else if (!strcmp(a, "--out-dir") && v) {
            o->out_dir = v;
            i++;
        } else if (!strcmp(a, "--cpu")) {
            o->cpu = (int)parse_num(a, v, 0, 4095);
            i++;
        } else if (!strcmp(a, "--only") && v) {
            o->only = v;
            i++;
        } else if (!strcmp(a, "--fps")) {
            o->only_fps = (int)parse_num(a, v, 1, 1000);
            i++;
        } else if (!strcmp(a, "--memory-child")) {
            *child_s = parse_num(a, v, 0, 1e6);
            i++;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            exit(0);
        } else {
            usage(stderr);
            die("unknown option or missing value: %s", a);
        }
    }
    if (o->quick) {
        if (!hours_given)
            o->hours = 0.01;
        if (!reps_given)
            o->reps = 1;
        o->loads = 10;
        o->mem_short_s = 10.0;
        o->mem_mid_s = 60.0;
        o->mem_long_s = 600.0;
        o->stream_s = 60.0;
    }
}

/* ------------------------------------------------------------------------ */
/* Loading                                                                  */
/* ------------------------------------------------------------------------ */

static void path_of(char *buf, size_t cap, const char *dir, const char *rel)
{
    if ((size_t)snprintf(buf, cap, "%s/%s", dir, rel) >= cap)
        die("path too long: %s/%s", dir, rel);
}

static emolip_db *load_db(const char *dir)
{
    char path[4096], err[512];
    emolip_db *db = NULL;
    path_of(path, sizeof path, dir, "data/default.emodb");
    if (emolip_db_load(&db, path, err, sizeof err) != EMOLIP_OK)
        die("%s", err);
    return db;
}

static emolip_lang *load_lang(const char *dir, const char *name)
{
    char rel[64], path[4096], err[512];
    emolip_lang *lang = NULL;
    snprintf(rel, sizeof rel, "lang_tables/%s.tsv", name);
    path_of(path, sizeof path, dir, rel);
    if (emolip_lang_load(&lang, path, err, sizeof err) != EMOLIP_OK)
        die("%s", err);
    return lang;
}

static int lang_index(const char *name)
{
    for (int i = 0; i < NLANGS; i++)
        if (!strcmp(langs[i], name))
            return i;
    die("the corpus names an unknown language '%s'", name);
}

/* Parses the corpus: durations are differences of the end times, exactly
 * as a Festival segment reader computes them. */
static void parse_corpus(void)
{
    for (size_t i = 0; i < NSENTENCES; i++) {
        utterance *u = &utts[i];
        u->lang = lang_index(corpus[i].lang);
        u->symbols = xmalloc(strlen(corpus[i].segs) + 1);
        strcpy(u->symbols, corpus[i].segs);
        size_t cap = strlen(u->symbols) / 4 + 1;
        u->ph = xmalloc(cap * sizeof *u->ph);
        double prev = 0.0;
        char *save = NULL;
        for (char *tok = strtok_r(u->symbols, " ", &save); tok;
             tok = strtok_r(NULL, " ", &save)) {
            char *end;
            double t = strtod(tok, &end);
            char *sym = strtok_r(NULL, " ", &save);
            if (*end || !sym || t < prev || u->n >= cap)
                die("corpus sentence %zu is malformed near '%s'", i, tok);
            u->ph[u->n++] = (emolip_phoneme){sym, t - prev, EMOLIP_STRESS_AUTO, 0};
            prev = t;
        }
        u->seconds = prev;
    }
}

static void free_corpus(void)
{
    for (size_t i = 0; i < NSENTENCES; i++) {
        free(utts[i].ph);
        free(utts[i].symbols);
    }
}

/* ------------------------------------------------------------------------ */
/* A stream: the corpus, sentence after sentence, into one session per      */
/* language, until a given amount of speech has been pushed                 */
/* ------------------------------------------------------------------------ */

typedef enum sink_kind {
    SINK_FRAMES = 0, /* frames pulled into memory and touched */
    SINK_FAP = 1,    /* .fap text (emolip_format_header/frame, or _frames) */
    SINK_CSV = 2,    /* CSV text */
    SINK_ARKIT = 3   /* ARKit weights of the frames (emolip_rig_apply_n) */
} sink_kind;

/* data/rigs/arkit.rig and its jawOpen, loaded in main. */
static emolip_rig *arkit_rig;
static size_t arkit_jaw;

#define PULL_BLOCK 256              /* frames per emolip_session_pull_n */
#define TEXT_CHUNK (1u << 20)       /* text buffered before each write */
#define FRAME_TEXT_MAX 4096         /* room kept for one formatted frame */

typedef struct sink {
    sink_kind kind;
    FILE *file[NLANGS];  /* NULL: text is formatted into memory only */
    char *text[NLANGS];  /* TEXT_CHUNK bytes each */
    size_t len[NLANGS];
    uint64_t bytes;      /* text produced */
    uint64_t touch;      /* a value read from each frame */
    int block;           /* text: a block of frames a call (emolip_format_frames) */
    int checksum;
    uint64_t hash;       /* FNV-1a of every frame (frames), of the weights
                            (ARKit) or of the text */
    double *weights;     /* ARKit: PULL_BLOCK rows of the rig's controls */
} sink;

static void hash_bytes(uint64_t *h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        *h ^= b[i];
        *h *= 1099511628211ull;
    }
}

static void text_flush(sink *k, int l)
{
    if (k->file[l] && k->len[l] > 0 &&
        fwrite(k->text[l], 1, k->len[l], k->file[l]) != k->len[l])
        die("write error: %s", strerror(errno));
    k->len[l] = 0;
}

/* Room for the next piece of text. */
static char *text_room(sink *k, int l, size_t *cap)
{
    if (TEXT_CHUNK - k->len[l] < FRAME_TEXT_MAX)
        text_flush(k, l);
    *cap = TEXT_CHUNK - k->len[l];
    return k->text[l] + k->len[l];
}

static void sink_header(sink *k, int l, int fps, int64_t nframes)
{
    if (k->kind == SINK_FRAMES || k->kind == SINK_ARKIT)
        return;
    size_t cap, n = 0;
    char *p = text_room(k, l, &cap);
    int fmt = k->kind == SINK_FAP ? EMOLIP_FORMAT_FAP : EMOLIP_FORMAT_CSV;
    int rc = emolip_format_header(fmt, langs[l], fps, nframes, p, cap, &n);
    if (rc != EMOLIP_OK)
        die("emolip_format_header: %s", emolip_status_str(rc));
    if (k->checksum)
        hash_bytes(&k->hash, p, n);
    k->len[l] += n;
    k->bytes += n;
}

static void sink_frames(sink *k, int l, const emolip_frame *f, size_t n)
{
    if (k->kind == SINK_ARKIT) {
        size_t count = (size_t)emolip_rig_control_count(arkit_rig);
        int rc = emolip_rig_apply_n(arkit_rig, f, n, k->weights, PULL_BLOCK * count);
        if (rc != EMOLIP_OK)
            die("emolip_rig_apply_n: %s", emolip_status_str(rc));
        if (k->checksum)
            hash_bytes(&k->hash, k->weights, n * count * sizeof *k->weights);
        /* what any consumer does at least: read a weight of each frame */
        for (size_t i = 0; i < n; i++)
            k->touch += (uint64_t)(k->weights[i * count + arkit_jaw] * 1e6);
        return;
    }
    if (k->kind == SINK_FRAMES) {
        if (k->checksum)
            for (size_t i = 0; i < n; i++) {
                hash_bytes(&k->hash, &f[i].index, sizeof f[i].index);
                hash_bytes(&k->hash, &f[i].time, sizeof f[i].time);
                hash_bytes(&k->hash, &f[i].phoneme, sizeof f[i].phoneme);
                hash_bytes(&k->hash, f[i].lip, sizeof f[i].lip);
                hash_bytes(&k->hash, f[i].fap, sizeof f[i].fap);
                hash_bytes(&k->hash, f[i].mask, sizeof f[i].mask);
            }
        /* what any consumer does at least: read the frame */
        for (size_t i = 0; i < n; i++)
            k->touch += (uint64_t)f[i].index ^ (uint64_t)(uint32_t)f[i].fap[51];
        return;
    }
    int fmt = k->kind == SINK_FAP ? EMOLIP_FORMAT_FAP : EMOLIP_FORMAT_CSV;
    while (k->block && n > 0) { /* as many whole frames as the chunk holds */
        size_t cap, len = 0, done = 0;
        char *p = text_room(k, l, &cap);
        int rc = emolip_format_frames(fmt, f, n, p, cap, &len, &done);
        if (rc != EMOLIP_OK && (rc != EMOLIP_ERR_BUFFER || done == 0))
            die("emolip_format_frames: %s", emolip_status_str(rc));
        if (k->checksum)
            hash_bytes(&k->hash, p, len);
        k->len[l] += len;
        k->bytes += len;
        f += done;
        n -= done;
    }
    for (size_t i = 0; i < n; i++) {
        size_t cap, len = 0;
        char *p = text_room(k, l, &cap);
        int rc = emolip_format_frame(fmt, &f[i], p, cap, &len);
        if (rc != EMOLIP_OK)
            die("emolip_format_frame: %s", emolip_status_str(rc));
        if (k->checksum)
            hash_bytes(&k->hash, p, len);
        k->len[l] += len;
        k->bytes += len;
    }
}

/* What a stream did. */
typedef struct stream_result {
    double speech_s;  /* seconds of speech pushed */
    int64_t phonemes;
    int64_t frames;
    double wall_s, cpu_s;
    int64_t unknown, nearest; /* fallbacks of the lookups */
} stream_result;

/* Which sentences a stream of `seconds` pushes: the corpus in order, again
 * and again, until the speech reaches `seconds`. Returns their number and
 * the speech of each language, summed in push order as the session sums it,
 * so that the frame count of a .fap header is known before the first frame
 * (as ceil(T x fps) + 1, see emolip_session_finish). */
static size_t plan_stream(double seconds, double clock[NLANGS])
{
    size_t count = 0;
    double total = 0.0;
    for (int l = 0; l < NLANGS; l++)
        clock[l] = 0.0;
    while (total < seconds) {
        const utterance *u = &utts[count % NSENTENCES];
        for (size_t j = 0; j < u->n; j++)
            clock[u->lang] += u->ph[j].duration;
        total += u->seconds;
        count++;
    }
    return count;
}

static int64_t frames_for(double clock, int fps)
{
    return (int64_t)ceil(clock * fps - 1e-9) + 1;
}

static emolip_session *new_session(const emolip_db *db, const emolip_lang *lang,
                                   int fps)
{
    emolip_session *s = NULL;
    if (emolip_session_new(&s, db, lang) != EMOLIP_OK)
        die("emolip_session_new failed");
    if (emolip_session_set(s, EMOLIP_PARAM_FPS, fps) != EMOLIP_OK)
        die("fps %d: %s", fps, emolip_session_last_error(s));
    return s;
}

/* Pulls every frame that is ready into the sink; returns the last status. */
static int drain(emolip_session *s, int l, emolip_frame *buf, sink *k,
                 int64_t *frames)
{
    int rc;
    size_t n;
    while ((rc = emolip_session_pull_n(s, buf, PULL_BLOCK, &n)) == EMOLIP_OK) {
        sink_frames(k, l, buf, n);
        *frames += (int64_t)n;
    }
    if (rc < 0)
        die("emolip_session_pull_n: %s", emolip_session_last_error(s));
    return rc;
}

/* Streams `seconds` of speech at fps into the sink: sentence by sentence
 * (emolip_session_push_n), pulling what is ready after each (pull_n), then
 * finishing both sessions. The sessions are created inside the timing: a
 * caller starting an utterance pays for it. */
/* The emotion a sentence turns to in its middle with --changes: another
 * for each sentence of a language, in turn. */
static const int change_cycle[] = {
    EMOLIP_EMOTION_JOY,   EMOLIP_EMOTION_SADNESS, EMOLIP_EMOTION_SURPRISE,
    EMOLIP_EMOTION_ANGER, EMOLIP_EMOTION_NEUTRAL, EMOLIP_EMOTION_FEAR,
    EMOLIP_EMOTION_DISGUST};

static void push_block(emolip_session *s, const emolip_phoneme *ph, size_t n)
{
    size_t accepted;
    if (emolip_session_push_n(s, ph, n, &accepted) != EMOLIP_OK)
        die("push: %s", emolip_session_last_error(s));
}

static stream_result run_stream(const emolip_db *db, emolip_lang *const lang[NLANGS],
                                int fps, double seconds, int changes, sink *k)
{
    stream_result r = {0};
    double clock[NLANGS];
    size_t count = plan_stream(seconds, clock);
    emolip_frame *buf = xmalloc(PULL_BLOCK * sizeof *buf);
    emolip_session *s[NLANGS];

    double w0 = wall_s(), c0 = cpu_s();
    for (int l = 0; l < NLANGS; l++) {
        s[l] = new_session(db, lang[l], fps);
        sink_header(k, l, fps, frames_for(clock[l], fps));
    }
    for (size_t i = 0; i < count; i++) {
        const utterance *u = &utts[i % NSENTENCES];
        if (changes) {
            /* the first half, the change, the second half */
            size_t half = u->n / 2;
            int e = change_cycle[(i / NLANGS) % (sizeof change_cycle / sizeof change_cycle[0])];
            push_block(s[u->lang], u->ph, half);
            if (emolip_session_set(s[u->lang], EMOLIP_PARAM_EMOTION, e) != EMOLIP_OK)
                die("emotion: %s", emolip_session_last_error(s[u->lang]));
            push_block(s[u->lang], u->ph + half, u->n - half);
        } else {
            push_block(s[u->lang], u->ph, u->n);
        }
        drain(s[u->lang], u->lang, buf, k, &r.frames);
        r.speech_s += u->seconds;
        r.phonemes += (int64_t)u->n;
    }
    for (int l = 0; l < NLANGS; l++) {
        if (emolip_session_finish(s[l]) != EMOLIP_OK)
            die("finish: %s", emolip_session_last_error(s[l]));
        if (drain(s[l], l, buf, k, &r.frames) != EMOLIP_DONE)
            die("the stream did not end");
        text_flush(k, l);
    }
    r.wall_s = wall_s() - w0;
    r.cpu_s = cpu_s() - c0;

    for (int l = 0; l < NLANGS; l++) {
        int64_t total = emolip_session_counter(s[l], EMOLIP_COUNT_TOTAL_FRAMES);
        if (total != frames_for(clock[l], fps))
            die("%s: %lld frames, the header said %lld", langs[l], (long long)total,
                (long long)frames_for(clock[l], fps));
        r.unknown += emolip_session_counter(s[l], EMOLIP_COUNT_UNKNOWN);
        r.nearest += emolip_session_counter(s[l], EMOLIP_COUNT_NEAREST);
        emolip_session_free(s[l]);
    }
    free(buf);
    return r;
}

/* ------------------------------------------------------------------------ */
/* The machine                                                              */
/* ------------------------------------------------------------------------ */

static void cpu_model(char *buf, size_t cap)
{
    snprintf(buf, cap, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return;
    char line[512], model[256] = "", mhz[64] = "";
    while (fgets(line, sizeof line, f)) {
        char *c = strchr(line, ':');
        if (!c)
            continue;
        c++;
        while (*c == ' ' || *c == '\t')
            c++;
        c[strcspn(c, "\n")] = '\0';
        /* "model name" on x86, "Model" or "Hardware" on some ARM kernels */
        int is_model = !strncmp(line, "model name", 10) ||
                       !strncmp(line, "Model", 5) || !strncmp(line, "Hardware", 8);
        if (!model[0] && is_model)
            snprintf(model, sizeof model, "%s", c);
        else if (!mhz[0] && !strncmp(line, "cpu MHz", 7))
            snprintf(mhz, sizeof mhz, "%.0f MHz", atof(c));
    }
    fclose(f);
    if (model[0])
        snprintf(buf, cap, "%s%s%s%s", model, mhz[0] ? " (" : "", mhz, mhz[0] ? ")" : "");
}

/* The command line, quoted where the shell would need it. */
static void command_line(int argc, char **argv, char *buf, size_t cap)
{
    size_t o = 0;
    buf[0] = '\0';
    for (int i = 0; i < argc && o + 4 < cap; i++) {
        const char *a = argv[i];
        int quote = !*a || strpbrk(a, " \t\"'$\\|&;<>()*?[]#~") != NULL;
        o += (size_t)snprintf(buf + o, cap - o, "%s%s%s%s", i ? " " : "",
                              quote ? "'" : "", a, quote ? "'" : "");
        if (o >= cap)
            o = cap - 1;
    }
}

/* The first three fields of /proc/loadavg ("1.00 0.80 0.50"), or "?": other
 * processes on the machine take cores and caches from the benchmark. */
static void load_average(char *buf, size_t cap)
{
    snprintf(buf, cap, "?");
    FILE *f = fopen("/proc/loadavg", "r");
    if (!f)
        return;
    double a, b, c;
    if (fscanf(f, "%lf %lf %lf", &a, &b, &c) == 3)
        snprintf(buf, cap, "%.2f %.2f %.2f", a, b, c);
    fclose(f);
}

static void print_machine(int argc, char **argv, const options *o)
{
    char cpu[256], cmd[4096], date[64];
    cpu_model(cpu, sizeof cpu);
    command_line(argc, argv, cmd, sizeof cmd);
    struct utsname un;
    int have_un = uname(&un) == 0;
    time_t t = time(NULL);
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&t));

    printf("# emolip benchmark\n\n");
    printf("| | |\n|---|---|\n");
    printf("| command | `%s` |\n", cmd);
    printf("| date | %s |\n", date);
    printf("| CPU | %s |\n", cpu);
    printf("| cores | %ld online; the benchmark runs on one (single-threaded)%s |\n",
           sysconf(_SC_NPROCESSORS_ONLN), o->cpu >= 0 ? ", pinned" : "");
    if (have_un)
        printf("| system | %s %s %s |\n", un.sysname, un.release, un.machine);
    printf("| compiler | %s (`%s`) |\n", EMOLIP_BENCH_COMPILER,
#if defined(__VERSION__)
           __VERSION__
#else
           "?"
#endif
    );
    printf("| flags | %s build: `%s` |\n", EMOLIP_BENCH_BUILD_TYPE, EMOLIP_BENCH_CFLAGS);
    printf("| library | emolip %s (header %s), linked statically |\n",
           emolip_version_string(), EMOLIP_VERSION_STRING);
    printf("| data | %s |\n", o->data_dir);
    char load[64];
    load_average(load, sizeof load);
    printf("| load average at the start | %s (1, 5, 15 min) |\n", load);
}

static void print_corpus(void)
{
    size_t nph[NLANGS] = {0}, ns[NLANGS] = {0};
    double sec[NLANGS] = {0};
    for (size_t i = 0; i < NSENTENCES; i++) {
        nph[utts[i].lang] += utts[i].n;
        sec[utts[i].lang] += utts[i].seconds;
        ns[utts[i].lang]++;
    }
    printf("\n## Corpus\n\n");
    printf("Festival segment sequences embedded in the benchmark, pushed sentence\n"
           "after sentence (Italian and English alternating, one session per\n"
           "language), again and again until the speech wanted.\n\n");
    printf("| language | table | sentences | phonemes | speech per pass (s) | "
           "phonemes per second |\n|---|---|---:|---:|---:|---:|\n");
    for (int l = 0; l < NLANGS; l++)
        printf("| %s | lang_tables/%s.tsv | %zu | %zu | %.2f | %.1f |\n",
               l == 0 ? "Italian (voice_lp_diphone)" : "English (voice_kal_diphone)",
               langs[l], ns[l], nph[l], sec[l], (double)nph[l] / sec[l]);
}

/* ------------------------------------------------------------------------ */
/* Throughput                                                               */
/* ------------------------------------------------------------------------ */

typedef struct mode {
    const char *key;  /* for --only */
    const char *name;
    sink_kind kind;
    int to_file;
    const char *ext;
    int changes; /* the emotion changes in the middle of every sentence */
    int block;   /* text: a block of frames a call (emolip_format_frames) */
} mode;

static const mode modes[] = {
    {"frames", "frames in memory", SINK_FRAMES, 0, NULL, 0, 0},
    {"fap-text", ".fap text in memory", SINK_FAP, 0, NULL, 0, 0},
    {"fap-file", ".fap file", SINK_FAP, 1, "fap", 0, 0},
    {"csv-text", "CSV text in memory", SINK_CSV, 0, NULL, 0, 0},
    {"csv-file", "CSV file", SINK_CSV, 1, "csv", 0, 0},
    {"changes", "frames in memory, emotion changing in every sentence", SINK_FRAMES, 0,
     NULL, 1, 0},
    {"arkit", "ARKit weights in memory", SINK_ARKIT, 0, NULL, 0, 0},
    {"fap-block", ".fap text in memory, a block a call", SINK_FAP, 0, NULL, 0, 1},
    {"csv-block", "CSV text in memory, a block a call", SINK_CSV, 0, NULL, 0, 1},
};
#define MODE_CHANGES 5
#define MODE_ARKIT 6
#define NMODES (sizeof modes / sizeof modes[0])

static const int fps_list[] = {25, 100};
#define NFPS 2

/* The real-time factors, for the goals. */
typedef struct figures {
    double rtf[NFPS][NMODES];
    double db_load_ms;
    double growth_kib;
    int64_t unknown, nearest;
} figures;

static void file_name(char *buf, size_t cap, const char *dir, int l, const char *ext)
{
    if ((size_t)snprintf(buf, cap, "%s/emolip_bench_%ld_%s.%s", dir, (long)getpid(),
                         langs[l], ext) >= cap)
        die("path too long in %s", dir);
}

/* One throughput run of a mode; returns what the stream did, the text bytes
 * in *bytes and, if checksum, the hash of the frames or text in *hash. */
static stream_result run_mode(const emolip_db *db, emolip_lang *const lang[NLANGS],
                              const mode *m, int fps, double seconds,
                              const options *o, int checksum, uint64_t *bytes,
                              uint64_t *hash)
{
    sink k = {.kind = m->kind, .block = m->block, .checksum = checksum,
              .hash = 1469598103934665603ull};
    if (m->kind == SINK_ARKIT)
        k.weights = xmalloc(PULL_BLOCK * (size_t)emolip_rig_control_count(arkit_rig) *
                            sizeof *k.weights);
    char path[NLANGS][4096];
    for (int l = 0; l < NLANGS; l++) {
        if (m->kind != SINK_FRAMES && m->kind != SINK_ARKIT)
            k.text[l] = xmalloc(TEXT_CHUNK);
        if (m->to_file) {
            file_name(path[l], sizeof path[l], o->out_dir, l, m->ext);
            k.file[l] = fopen(path[l], "wb");
            if (!k.file[l])
                die("%s: %s", path[l], strerror(errno));
            setvbuf(k.file[l], NULL, _IONBF, 0); /* the sink buffers */
        }
    }
    stream_result r = run_stream(db, lang, fps, seconds, m->changes, &k);
    free(k.weights);
    for (int l = 0; l < NLANGS; l++) {
        if (k.file[l]) {
            if (fclose(k.file[l]) != 0)
                die("%s: %s", path[l], strerror(errno));
            remove(path[l]);
        }
        free(k.text[l]);
    }
    *bytes = k.bytes;
    *hash = k.hash;
    return r;
}

static void bench_throughput(const emolip_db *db, emolip_lang *const lang[NLANGS],
                             const options *o, figures *fig)
{
    double seconds = o->hours * 3600.0;
    uint64_t bytes, hash;
    /* warm up the caches and the allocator */
    run_mode(db, lang, &modes[0], 25, seconds < 60.0 ? seconds : 60.0, o, 0, &bytes,
             &hash);

    printf("\n## Throughput\n\n");
    printf("%.4g h of speech per run, %d run%s per row. Figures are the median run\n"
           "by the process's CPU time (user + system, what the computing costs);\n"
           "the wall clock beside it also counts time lost to other processes.\n"
           "x real time = seconds of speech per second of CPU time; best = the\n"
           "fastest run. Files are written through the page cache (no fsync) to\n"
           "%s and removed.%s\n\n",
           o->hours, o->reps, o->reps > 1 ? "s" : "", o->out_dir,
           o->checksum ? " Hash: FNV-1a of every frame (frames) or of the whole\n"
                         "text, from one more run, not timed." : "");
    printf("| output | fps | frames | CPU (s) | wall (s) | frames/s | x real time "
           "| best x real time | MB of text |%s\n",
           o->checksum ? " hash |" : "");
    printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|%s\n",
           o->checksum ? "---|" : "");
    double *wall = xmalloc((size_t)o->reps * sizeof *wall);
    double *cpu = xmalloc((size_t)o->reps * sizeof *cpu);
    for (int fi = 0; fi < NFPS; fi++) {
        for (size_t mi = 0; mi < NMODES; mi++) {
            stream_result r = {0};
            for (int rep = 0; rep < o->reps; rep++) {
                r = run_mode(db, lang, &modes[mi], fps_list[fi], seconds, o, 0, &bytes,
                             &hash);
                wall[rep] = r.wall_s;
                cpu[rep] = r.cpu_s;
            }
            fig->unknown = r.unknown;
            fig->nearest = r.nearest;
            double wmed = quantile(wall, (size_t)o->reps, 0.5);
            double cmed = quantile(cpu, (size_t)o->reps, 0.5);
            double cmin = cpu[0]; /* sorted by quantile */
            char g1[32], g2[32], g3[32], g4[32];
            fig->rtf[fi][mi] = r.speech_s / cmed;
            printf("| %s | %d | %s | %.4f | %.4f | %s | %s | %s | ", modes[mi].name,
                   fps_list[fi], grouped((double)r.frames, g1, sizeof g1), cmed, wmed,
                   grouped((double)r.frames / cmed, g2, sizeof g2),
                   grouped(r.speech_s / cmed, g3, sizeof g3),
                   grouped(r.speech_s / cmin, g4, sizeof g4));
            if (bytes)
                printf("%.1f |", (double)bytes / 1e6);
            else
                printf("- |");
            if (o->checksum) {
                run_mode(db, lang, &modes[mi], fps_list[fi], seconds, o, 1, &bytes,
                         &hash);
                printf(" %016llx |", (unsigned long long)hash);
            }
            printf("\n");
            fflush(stdout);
        }
    }
    free(wall);
    free(cpu);
}

/* ------------------------------------------------------------------------ */
/* Streaming latency                                                        */
/* ------------------------------------------------------------------------ */

/* The phonemes of one language's sentences, repeated to `seconds`. */
static emolip_phoneme *language_stream(int l, double seconds, size_t *n)
{
    size_t cap = 1024, count = 0;
    emolip_phoneme *ph = xmalloc(cap * sizeof *ph);
    double total = 0.0;
    while (total < seconds) {
        for (size_t i = 0; i < NSENTENCES; i++) {
            if (utts[i].lang != l)
                continue;
            for (size_t j = 0; j < utts[i].n; j++) {
                if (count == cap) {
                    cap *= 2;
                    ph = realloc(ph, cap * sizeof *ph);
                    if (!ph)
                        die("out of memory");
                }
                ph[count++] = utts[i].ph[j];
            }
            total += utts[i].seconds;
        }
    }
    *n = count;
    return ph;
}

/* Pulls what is ready; returns the time of the last frame released so far
 * (unchanged if none). */
static double drain_last(emolip_session *s, emolip_frame *buf, double last)
{
    size_t n;
    int rc;
    while ((rc = emolip_session_pull_n(s, buf, PULL_BLOCK, &n)) == EMOLIP_OK)
        last = buf[n - 1].time;
    if (rc < 0)
        die("emolip_session_pull_n: %s", emolip_session_last_error(s));
    return last;
}

static void bench_streaming(const emolip_db *db, emolip_lang *const lang[NLANGS],
                            const options *o)
{
    printf("\n## Streaming\n\n");
    printf("Each phoneme pushed alone (emolip_session_push), then every frame that\n"
           "is ready pulled, %.4g min of speech per language. Behind: after each\n"
           "push, from the end of the last pushed phoneme back to the last frame\n"
           "released, in phonemes (the last pushed phoneme's index minus that of the\n"
           "phoneme sounding at the last frame) and in ms of speech. Held back: the\n"
           "library's EMOLIP_COUNT_PENDING. CPU per push: push and pull, process CPU\n"
           "time over all pushes, without the timers; push+pull time: wall clock\n"
           "around each push and its pulls.\n\n",
           o->stream_s / 60.0);
    printf("| language | fps | pushes | behind (phonemes) mean / p95 / max "
           "| behind (ms) mean / p95 / max | held back max | CPU per push (us) "
           "| push+pull (us) median / p99 / max |\n");
    printf("|---|---:|---:|---|---|---:|---:|---|\n");
    emolip_frame *buf = xmalloc(PULL_BLOCK * sizeof *buf);
    for (int fi = 0; fi < NFPS; fi++) {
        int fps = fps_list[fi];
        for (int l = 0; l < NLANGS; l++) {
            size_t n;
            emolip_phoneme *ph = language_stream(l, o->stream_s, &n);

            /* CPU time per push, with no timer in the loop */
            emolip_session *s = new_session(db, lang[l], fps);
            double c0 = cpu_s();
            for (size_t i = 0; i < n; i++) {
                if (emolip_session_push(s, ph[i].symbol, ph[i].duration,
                                        ph[i].stress) != EMOLIP_OK)
                    die("push: %s", emolip_session_last_error(s));
                drain_last(s, buf, 0.0);
            }
            emolip_session_finish(s);
            drain_last(s, buf, 0.0);
            double cpu_per = (cpu_s() - c0) / (double)n;
            emolip_session_free(s);

            /* the lag after each push, and the time of each push */
            double *lag_ph = xmalloc(n * sizeof *lag_ph);
            double *lag_ms = xmalloc(n * sizeof *lag_ms);
            double *t_push = xmalloc(n * sizeof *t_push);
            double *ends = xmalloc(n * sizeof *ends);
            int64_t pending_max = 0;
            s = new_session(db, lang[l], fps);
            double clock = 0.0, last = -INFINITY;
            size_t at = 0; /* the phoneme sounding at the last frame */
            for (size_t i = 0; i < n; i++) {
                double w0 = wall_s();
                if (emolip_session_push(s, ph[i].symbol, ph[i].duration,
                                        ph[i].stress) != EMOLIP_OK)
                    die("push: %s", emolip_session_last_error(s));
                last = drain_last(s, buf, last);
                t_push[i] = (wall_s() - w0) * 1e6;
                clock += ph[i].duration;
                ends[i] = clock;
                /* phoneme j sounds over [end j-1, end j) */
                while (at < i && ends[at] <= last)
                    at++;
                lag_ph[i] = (double)(i - at);
                lag_ms[i] = 1000.0 * (clock - (last > 0.0 ? last : 0.0));
                int64_t pend = emolip_session_counter(s, EMOLIP_COUNT_PENDING);
                if (pend > pending_max)
                    pending_max = pend;
            }
            emolip_session_free(s);

            double ph_mean = mean(lag_ph, n), ms_mean = mean(lag_ms, n);
            double ph95 = quantile(lag_ph, n, 0.95), phmax = lag_ph[n - 1];
            double ms95 = quantile(lag_ms, n, 0.95), msmax = lag_ms[n - 1];
            double tmed = quantile(t_push, n, 0.5), t99 = quantile(t_push, n, 0.99);
            double tmax = t_push[n - 1];
            printf("| %s | %d | %zu | %.2f / %.0f / %.0f | %.0f / %.0f / %.0f | %lld "
                   "| %.2f | %.2f / %.2f / %.1f |\n",
                   langs[l], fps, n, ph_mean, ph95, phmax, ms_mean, ms95, msmax,
                   (long long)pending_max, cpu_per * 1e6, tmed, t99, tmax);
            fflush(stdout);
            free(lag_ph);
            free(lag_ms);
            free(t_push);
            free(ends);
            free(ph);
        }
    }
    free(buf);
}

/* ------------------------------------------------------------------------ */
/* Memory                                                                   */
/* ------------------------------------------------------------------------ */

/* Peak resident memory of this process in KiB: VmHWM where /proc has it,
 * else getrusage (ru_maxrss is in KiB on Linux). */
static long peak_rss_kib(long *maxrss)
{
    struct rusage ru;
    *maxrss = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
    long hwm = -1;
    FILE *f = fopen("/proc/self/status", "r");
    if (f) {
        char line[256];
        while (fgets(line, sizeof line, f))
            if (sscanf(line, "VmHWM: %ld kB", &hwm) == 1)
                break;
        fclose(f);
    }
    return hwm >= 0 ? hwm : *maxrss;
}

/* The child of one memory measurement: a fresh process loads the data and
 * streams `seconds` at 25 fps, frames in memory, then prints its peaks. */
static int memory_child(const options *o, double seconds)
{
    emolip_db *db = load_db(o->data_dir);
    emolip_lang *lang[NLANGS];
    for (int l = 0; l < NLANGS; l++)
        lang[l] = load_lang(o->data_dir, langs[l]);
    stream_result r = {0};
    if (seconds > 0.0) {
        sink k = {.kind = SINK_FRAMES};
        r = run_stream(db, lang, 25, seconds, 0, &k);
    }
    long maxrss, hwm = peak_rss_kib(&maxrss);
    printf("%ld %ld %.6f %lld\n", hwm, maxrss, r.speech_s, (long long)r.frames);
    for (int l = 0; l < NLANGS; l++)
        emolip_lang_free(lang[l]);
    emolip_db_free(db);
    return 0;
}

typedef struct mem_figure {
    long hwm, maxrss; /* KiB */
    double speech_s;
    long long frames;
    double wall_s;
} mem_figure;

/* Runs this program again as a memory child, so that each peak is its own. */
static mem_figure measure_memory(const char *self, const options *o, double seconds)
{
    int fd[2];
    if (pipe(fd) != 0)
        die("pipe: %s", strerror(errno));
    fflush(stdout);
    double w0 = wall_s();
    pid_t pid = fork();
    if (pid < 0)
        die("fork: %s", strerror(errno));
    if (pid == 0) {
        char secs[64];
        snprintf(secs, sizeof secs, "%.17g", seconds);
        dup2(fd[1], STDOUT_FILENO);
        close(fd[0]);
        close(fd[1]);
        char *args[] = {(char *)self, "--memory-child", secs, "--data-dir",
                        (char *)o->data_dir, NULL};
        execv(self, args);
        fprintf(stderr, "emolip_bench: cannot run %s: %s\n", self, strerror(errno));
        _exit(127);
    }
    close(fd[1]);
    char text[256] = "";
    size_t len = 0;
    ssize_t got;
    while (len + 1 < sizeof text &&
           (got = read(fd[0], text + len, sizeof text - 1 - len)) > 0)
        len += (size_t)got;
    text[len] = '\0';
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    mem_figure m = {0};
    m.wall_s = wall_s() - w0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        sscanf(text, "%ld %ld %lf %lld", &m.hwm, &m.maxrss, &m.speech_s, &m.frames) != 4)
        die("the memory child for %g s failed", seconds);
    return m;
}

static void duration_text(double s, char *buf, size_t cap)
{
    if (s <= 0.0)
        snprintf(buf, cap, "none (load only)");
    else if (s < 60.0)
        snprintf(buf, cap, "%.4g s", s);
    else if (s < 3600.0)
        snprintf(buf, cap, "%.4g min", s / 60.0);
    else
        snprintf(buf, cap, "%.4g h", s / 3600.0);
}

static void bench_memory(const char *self, const options *o, figures *fig)
{
    /* loading only, the short run, one between (is the growth flat?), the
     * long run */
    double which[4] = {0.0, o->mem_short_s, o->mem_mid_s, o->mem_long_s};
    mem_figure m[4];
    for (int i = 0; i < 4; i++)
        m[i] = measure_memory(self, o, which[i]);
    printf("\n## Memory\n\n");
    printf("Peak resident memory of a fresh process (this program run again) that\n"
           "loads the database and both tables and streams the corpus at 25 fps,\n"
           "frames pulled into one block of %d; VmHWM from /proc/self/status,\n"
           "ru_maxrss from getrusage.\n\n",
           PULL_BLOCK);
    printf("| speech streamed | frames | peak RSS VmHWM (KiB) | ru_maxrss (KiB) "
           "| process wall time (s) |\n|---|---:|---:|---:|---:|\n");
    for (int i = 0; i < 4; i++) {
        char d[64], g[32];
        duration_text(which[i], d, sizeof d);
        printf("| %s | %s | %ld | %ld | %.3f |\n", d,
               grouped((double)m[i].frames, g, sizeof g), m[i].hwm, m[i].maxrss,
               m[i].wall_s);
    }
    char a[64], b[64];
    duration_text(which[1], a, sizeof a);
    duration_text(which[3], b, sizeof b);
    fig->growth_kib = (double)(m[3].hwm - m[1].hwm);
    printf("\nGrowth from %s to %s: %+ld KiB; above loading only: %+ld KiB "
           "(%s), %+ld KiB (%s).\n",
           a, b, m[3].hwm - m[1].hwm, m[1].hwm - m[0].hwm, a, m[3].hwm - m[0].hwm, b);
}

/* ------------------------------------------------------------------------ */
/* Start-up                                                                 */
/* ------------------------------------------------------------------------ */

typedef enum load_what { LOAD_DB, LOAD_DB_MEM, LOAD_LANG, LOAD_SESSION } load_what;

static void bench_startup(const emolip_db *db0, emolip_lang *const lang0[NLANGS],
                          const options *o, figures *fig)
{
    char path[4096], err[512];
    path_of(path, sizeof path, o->data_dir, "data/default.emodb");
    FILE *f = fopen(path, "rb");
    if (!f)
        die("%s: %s", path, strerror(errno));
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = xmalloc((size_t)size);
    if (fread(text, 1, (size_t)size, f) != (size_t)size)
        die("%s: read error", path);
    fclose(f);

    printf("\n## Start-up\n\n");
    printf("Each load timed alone (wall clock), %d times in this process; the file\n"
           "is in the page cache after the first.\n\n",
           o->loads);
    printf("| what | first (ms) | median (ms) | min (ms) | p90 (ms) |\n"
           "|---|---:|---:|---:|---:|\n");
    struct {
        const char *name;
        load_what what;
        int lang;
    } cases[] = {
        {"emolip_db_load data/default.emodb", LOAD_DB, 0},
        {"emolip_db_load_mem of the same text (parsing only)", LOAD_DB_MEM, 0},
        {"emolip_lang_load lang_tables/it.tsv", LOAD_LANG, 0},
        {"emolip_lang_load lang_tables/en.tsv", LOAD_LANG, 1},
        {"emolip_session_new + emolip_session_free", LOAD_SESSION, 0},
    };
    double *t = xmalloc((size_t)o->loads * sizeof *t);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (int i = 0; i < o->loads; i++) {
            double w0 = wall_s();
            int rc = EMOLIP_OK;
            switch (cases[c].what) {
            case LOAD_DB: {
                emolip_db *db = NULL;
                rc = emolip_db_load(&db, path, err, sizeof err);
                emolip_db_free(db);
                break;
            }
            case LOAD_DB_MEM: {
                emolip_db *db = NULL;
                rc = emolip_db_load_mem(&db, text, (size_t)size, path, err, sizeof err);
                emolip_db_free(db);
                break;
            }
            case LOAD_LANG: {
                char lp[4096], rel[64];
                snprintf(rel, sizeof rel, "lang_tables/%s.tsv", langs[cases[c].lang]);
                path_of(lp, sizeof lp, o->data_dir, rel);
                emolip_lang *lang = NULL;
                rc = emolip_lang_load(&lang, lp, err, sizeof err);
                emolip_lang_free(lang);
                break;
            }
            case LOAD_SESSION: {
                emolip_session *s = NULL;
                rc = emolip_session_new(&s, db0, lang0[0]);
                emolip_session_free(s);
                break;
            }
            }
            if (rc != EMOLIP_OK)
                die("%s: %s", cases[c].name, err);
            t[i] = (wall_s() - w0) * 1e3;
        }
        double first = t[0];
        double med = quantile(t, (size_t)o->loads, 0.5);
        double p90 = quantile(t, (size_t)o->loads, 0.9);
        if (cases[c].what == LOAD_DB)
            fig->db_load_ms = med;
        printf("| %s | %.4f | %.4f | %.4f | %.4f |\n", cases[c].name, first, med, t[0],
               p90);
    }
    printf("\ndata/default.emodb is %ld bytes.\n", size);
    free(t);
    free(text);
}

/* ------------------------------------------------------------------------ */
/* Goals                                                                    */
/* ------------------------------------------------------------------------ */

static void print_goals(const figures *fig, const options *o)
{
    char a[32], b[32], d1[64], d2[64];
    duration_text(o->mem_short_s, d1, sizeof d1);
    duration_text(o->mem_long_s, d2, sizeof d2);
    printf("\n## Goals\n\n");
    if (o->quick)
        printf("A --quick run is a smoke test: its runs are too short for the "
               "figures to judge\nthe goals.\n\n");
    printf("| goal | measured | reached |\n|---|---:|---|\n");
    double rtf = fig->rtf[0][0];
    printf("| >= %s x real time, 25 fps, frames in memory | %s x | %s |\n",
           grouped(GOAL_RTF_MEMORY, a, sizeof a), grouped(rtf, b, sizeof b),
           rtf >= GOAL_RTF_MEMORY ? "yes" : "**no**");
    double fap = fig->rtf[0][2];
    printf("| >= %s x real time, 25 fps, writing a .fap file | %s x | %s |\n",
           grouped(GOAL_RTF_FAP, a, sizeof a), grouped(fap, b, sizeof b),
           fap >= GOAL_RTF_FAP ? "yes" : "**no**");
    printf("| memory growth %s -> %s below %.0f KiB | %+.0f KiB | %s |\n", d1, d2,
           GOAL_GROWTH_KIB, fig->growth_kib,
           fig->growth_kib < GOAL_GROWTH_KIB ? "yes" : "**no**");
    printf("| database load below %.0f ms (median) | %.3f ms | %s |\n", GOAL_LOAD_MS,
           fig->db_load_ms, fig->db_load_ms < GOAL_LOAD_MS ? "yes" : "**no**");
    double arkit = fig->rtf[0][MODE_ARKIT];
    printf("| ARKit weights, 25 fps, in memory, at least %.0f %% of the speed "
           "of frames alone | %s x (%.0f %%) | %s |\n",
           GOAL_ARKIT_FRACTION * 100.0, grouped(arkit, a, sizeof a),
           rtf > 0 ? 100.0 * arkit / rtf : 0.0,
           arkit >= GOAL_ARKIT_FRACTION * rtf ? "yes" : "**no**");
    for (int fi = 0; fi < NFPS; fi++) {
        double ch = fig->rtf[fi][MODE_CHANGES], flat = fig->rtf[fi][0];
        printf("| an emotion change in every sentence within %.0f %% of constant "
               "settings (frames in memory, %d fps) | %.1f %% | %s |\n",
               100.0 * (1.0 - GOAL_CHANGES_SHARE), fps_list[fi],
               100.0 * (ch / flat - 1.0),
               ch >= GOAL_CHANGES_SHARE * flat ? "yes" : "**no**");
    }
    if (fig->unknown || fig->nearest)
        printf("\nLookups of the corpus in the last throughput run: %lld unknown "
               "symbols, %lld nearest-viseme fallbacks.\n",
               (long long)fig->unknown, (long long)fig->nearest);
}

/* ------------------------------------------------------------------------ */

/* --only KEY: one run of one throughput row, for a profiler (the loading
 * before it is the same in every run, so a difference of two profiles is
 * the row's own). Prints the row's figures on one line. */
static void run_only(const emolip_db *db, emolip_lang *const lang[NLANGS],
                     const options *o)
{
    const mode *m = NULL;
    for (size_t i = 0; i < NMODES; i++)
        if (!strcmp(modes[i].key, o->only))
            m = &modes[i];
    if (!m)
        die("--only %s: not a row (frames, fap-text, fap-file, csv-text, csv-file, "
            "changes, arkit)", o->only);
    uint64_t bytes, hash;
    stream_result r = run_mode(db, lang, m, o->only_fps, o->hours * 3600.0, o,
                               o->checksum, &bytes, &hash);
    printf("%s, %d fps: %lld frames, %.4f s CPU, %.0f x real time",
           m->name, o->only_fps, (long long)r.frames, r.cpu_s, r.speech_s / r.cpu_s);
    if (o->checksum)
        printf(", hash %016llx", (unsigned long long)hash);
    printf("\n");
}

static void pin_cpu(int cpu)
{
#if defined(__linux__)
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0)
        die("--cpu %d: %s", cpu, strerror(errno));
#else
    die("--cpu is supported on Linux only");
#endif
}

int main(int argc, char **argv)
{
    options o;
    double child_s;
    parse_options(argc, argv, &o, &child_s);
    if (o.cpu >= 0)
        pin_cpu(o.cpu);
    parse_corpus();
    if (child_s >= 0.0) {
        int rc = memory_child(&o, child_s);
        free_corpus();
        return rc;
    }
    /* this program's own file, to run it again for the memory figures (the
     * link resolved now: a tool such as valgrind may stand in between) */
    char self[4096];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n > 0)
        self[n] = '\0';
    else
        snprintf(self, sizeof self, "%s", argv[0]);

    if (!o.only) {
        print_machine(argc, argv, &o);
        print_corpus();
    }
    emolip_db *db = load_db(o.data_dir);
    emolip_lang *lang[NLANGS];
    for (int l = 0; l < NLANGS; l++)
        lang[l] = load_lang(o.data_dir, langs[l]);
    char rig_path[4096], err[512];
    path_of(rig_path, sizeof rig_path, o.data_dir, "data/rigs/arkit.rig");
    if (emolip_rig_load(&arkit_rig, rig_path, err, sizeof err) != EMOLIP_OK)
        die("%s", err);
    int jaw = emolip_rig_control_find(arkit_rig, "jawOpen");
    if (jaw < 0)
        die("%s: no jawOpen", rig_path);
    arkit_jaw = (size_t)jaw;
    if (o.only) {
        run_only(db, lang, &o);
    } else {
        figures fig = {0};
        bench_throughput(db, lang, &o, &fig);
        bench_streaming(db, lang, &o);
        bench_memory(self, &o, &fig);
        bench_startup(db, lang, &o, &fig);
        print_goals(&fig, &o);
        char load[64];
        load_average(load, sizeof load);
        printf("\nLoad average at the end: %s.\n", load);
    }
    for (int l = 0; l < NLANGS; l++)
        emolip_lang_free(lang[l]);
    emolip_rig_free(arkit_rig);
    emolip_db_free(db);
    free_corpus();
    return 0;
}
