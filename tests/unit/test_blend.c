/* test_blend.c: settings that change while the agent speaks (blend.c and
 * the session). An utterance neutral in its first half and joy in its
 * second, against the all-neutral and all-joy runs: the frames far from the
 * switch are theirs to the byte, the frames around it move no faster than
 * either; a transition of 0 against a long one; the blend each phoneme used
 * (pull_info_v2); streaming with settings between every two blocks; the
 * qualifiers and the rate override changing too; the weight function. */
#include "check.h"
#include "emolip.h"
#include "internal.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

static emolip_db *db;
static emolip_lang *lang_it, *lang_en;

/* Festival segments of two sentences (as in bench/emolip_bench.c). */
static const char it_segs[] =
    "0.3000 # 0.3617 b 0.3934 w 0.4453 o 0.4921 n 0.5843 dZ 0.6870 o1 0.7380 r "
    "0.8077 n 0.8901 o 1.1901 # 1.2971 k 1.3583 o1 1.4045 m 1.4724 e 1.5385 s "
    "1.6231 t 1.7182 a1 1.7819 i 2.1819 # 2.2575 O1 2.2938 dZ 2.3948 dZ 2.4615 i "
    "2.5085 i1 2.5551 l 2.6648 t 2.7533 E1 2.8031 m 2.8794 p 2.9703 o 3.0357 e1 "
    "3.1221 b 3.2102 E1 3.2460 l 3.2888 l 3.3640 o 3.4148 e1 3.4622 a 3.5204 n "
    "3.5797 d 3.6414 j 3.7276 a1 3.7807 m 3.8471 o 3.9093 a1 4.0177 f 4.1614 a1 "
    "4.2016 r 4.2694 e 4.3585 u1 4.4002 n 4.4732 a 4.5522 p 4.6138 a 4.6820 s "
    "4.7550 s 4.8178 e 4.8542 dZ 4.9551 dZ 5.0887 a1 5.1781 t 5.2484 a 5.6484 #";
static const char en_segs[] =
    "0.2200 pau 0.3020 g 0.3890 uh 0.4279 d 0.5069 m 0.6665 ao 0.7344 r 0.7846 n "
    "0.8352 ax 0.9173 ng 1.1373 pau 1.2044 hh 1.3871 aw 1.4809 aa 1.5312 r "
    "1.5979 y 1.7133 uw 1.8071 t 1.8626 ax 1.9432 d 2.1230 ey 2.5718 pau "
    "2.6087 dh 2.6486 ax 2.7254 w 2.8179 eh 2.8479 dh 2.9435 er 2.9869 ax "
    "3.0806 z 3.1436 l 3.2208 ah 3.2994 v 3.3580 l 3.5413 iy 3.7613 pau "
    "3.8553 ae 3.8998 n 3.9476 d 4.0046 w 4.1390 iy 4.2210 aa 4.2779 r 4.3594 g "
    "4.5086 ow 4.5526 ax 4.6288 ng 4.7170 f 4.8165 ao 4.8873 r 4.9141 ax "
    "5.0008 w 5.1878 ao 5.3468 k 5.7956 pau";

#define MAX_PH 128

typedef struct utt {
    const emolip_lang *lang;
    char sym[MAX_PH][8];
    double start[MAX_PH], dur[MAX_PH];
    int n;
} utt;

static void parse(utt *u, const emolip_lang *lang, const char *segs)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", segs);
    memset(u, 0, sizeof *u);
    u->lang = lang;
    double prev = 0.0;
    for (char *tok = strtok(buf, " "); tok && u->n < MAX_PH; tok = strtok(NULL, " ")) {
        double end = atof(tok);
        snprintf(u->sym[u->n], sizeof u->sym[0], "%s", strtok(NULL, " "));
        u->start[u->n] = prev;
        u->dur[u->n] = end - prev;
        prev = end;
        u->n++;
    }
}

/* The settings given before a phoneme: emotion (a recorded id, or -1 for
 * none given), tension and articulation (NaN: none given), transition. */
typedef struct change {
    int at; /* before phoneme `at` */
    int emotion;
    double tension, articulation, rate, transition;
} change;

static change no_change(int at)
{
    change c = {at, -1, NAN, NAN, NAN, NAN};
    return c;
}

static void apply(emolip_session *s, const change *c)
{
    if (!isnan(c->transition))
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TRANSITION, c->transition),
                     EMOLIP_OK);
    if (c->emotion >= 0)
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_EMOTION, c->emotion), EMOLIP_OK);
    if (!isnan(c->tension))
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TENSION, c->tension), EMOLIP_OK);
    if (!isnan(c->articulation))
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_ARTICULATION, c->articulation),
                     EMOLIP_OK);
    if (!isnan(c->rate))
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_RATE, c->rate), EMOLIP_OK);
}

typedef struct result {
    emolip_frame *f;
    size_t n, cap;
    emolip_phoneme_info info[MAX_PH];
    emolip_phoneme_settings set[MAX_PH];
    int ninfo;
} result;

static void take(emolip_session *s, result *r, size_t block)
{
    for (;;) {
        if (r->n + block > r->cap) {
            r->cap = (r->n + block) * 2;
            r->f = realloc(r->f, r->cap * sizeof *r->f);
        }
        size_t got = 0;
        int rc = emolip_session_pull_n(s, r->f + r->n, block, &got);
        r->n += got;
        if (rc != EMOLIP_OK)
            break;
    }
    while (r->ninfo < MAX_PH &&
           emolip_session_pull_info_v2(s, &r->info[r->ninfo], &r->set[r->ninfo]) ==
               EMOLIP_OK)
        r->ninfo++;
}

/* Runs u with the changes c[0 .. nc-1] (sorted by phoneme), pushing blocks
 * of `block` phonemes (a block also ends at every change) and pulling
 * `pull` frames at a time after each block (0: only at the end). */
static result run(const utt *u, const change *c, int nc, int block, size_t pull)
{
    result r;
    memset(&r, 0, sizeof r);
    emolip_session *s = NULL;
    CHECK_STATUS(emolip_session_new(&s, db, u->lang), EMOLIP_OK);
    if (!s)
        return r;
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_FPS, 100), EMOLIP_OK);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_INFO, 1), EMOLIP_OK);
    int k = 0, i = 0;
    while (i < u->n) {
        while (k < nc && c[k].at == i)
            apply(s, &c[k++]);
        emolip_phoneme ph[MAX_PH];
        int n = 0;
        while (i + n < u->n && n < block && !(n > 0 && k < nc && c[k].at == i + n)) {
            ph[n].symbol = u->sym[i + n];
            ph[n].duration = u->dur[i + n];
            ph[n].stress = EMOLIP_STRESS_AUTO;
            ph[n].reserved = 0;
            n++;
        }
        size_t acc = 0;
        CHECK_STATUS(emolip_session_push_n(s, ph, (size_t)n, &acc), EMOLIP_OK);
        i += n;
        if (pull)
            take(s, &r, pull);
    }
    CHECK_STATUS(emolip_session_finish(s), EMOLIP_OK);
    take(s, &r, pull ? pull : 4096);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_TOTAL_FRAMES) == (int64_t)r.n);
    emolip_session_free(s);
    return r;
}

static int same_frame(const emolip_frame *a, const emolip_frame *b)
{
    return memcmp(a, b, sizeof *a) == 0;
}

/* The largest frame-to-frame change of each parameter and FAP over frames
 * [from, to). */
typedef struct steps {
    double lip[EMOLIP_NLIPS];
    double fap[EMOLIP_NFAPS];
} steps;

static steps max_steps(const result *r, size_t from, size_t to)
{
    steps m;
    memset(&m, 0, sizeof m);
    for (size_t i = from + 1; i < to && i < r->n; i++) {
        for (int p = 0; p < EMOLIP_NLIPS; p++) {
            double d = fabs(r->f[i].lip[p] - r->f[i - 1].lip[p]);
            if (d > m.lip[p])
                m.lip[p] = d;
        }
        for (int k = 0; k < EMOLIP_NFAPS; k++) {
            double d = fabs((double)r->f[i].fap[k] - (double)r->f[i - 1].fap[k]);
            if (d > m.fap[k])
                m.fap[k] = d;
        }
    }
    return m;
}

static int kind_of(const utt *u, int i)
{
    emolip_lookup lk;
    if (emolip_lang_lookup(u->lang, db, u->sym[i], &lk) != EMOLIP_OK)
        return -1;
    return lk.kind;
}

static int is_vowel(const utt *u, int i) { return kind_of(u, i) == EMOLIP_KIND_VOWEL; }

/* The start of the nth vowel or pause at or after phoneme i (n from 1). */
static double anchor_after(const utt *u, int i, int nth)
{
    for (; i < u->n; i++)
        if (kind_of(u, i) != EMOLIP_KIND_CONSONANT && --nth == 0)
            return u->start[i];
    return u->start[u->n - 1] + u->dur[u->n - 1];
}

/* Where the last frame that a change before phoneme i cannot reach lies:
 * the change reaches back to the vowel before i (its last point is pulled
 * by the consonant after it), and through inertia and the tangents to the
 * point before that vowel; less the lead and a margin. */
static double unreached_before(const utt *u, int i)
{
    for (i--; i >= 0; i--)
        if (is_vowel(u, i))
            return (i > 0 ? u->start[i - 1] : 0.0) - 0.06;
    return 0.0;
}

/* The first phoneme starting at or after t. */
static int phoneme_from(const utt *u, double t)
{
    for (int i = 0; i < u->n; i++)
        if (u->start[i] >= t - 1e-9)
            return i;
    return u->n;
}

/* Neutral, then joy from phoneme `sw` on: the frames far from the switch
 * are those of the pure runs, to the byte; around it, no frame moves more
 * from the one before than the most either pure run moves. */
static void check_switch(const utt *u, const char *what, double transition)
{
    int sw = u->n / 2;
    while (!is_vowel(u, sw)) /* a switch before a consonant cluster's vowel */
        sw++;
    sw--;
    change neutral = no_change(0), joy = no_change(0), mixed[2];
    neutral.emotion = EMOLIP_EMOTION_NEUTRAL;
    neutral.transition = transition;
    joy.emotion = EMOLIP_EMOTION_JOY;
    joy.transition = transition;
    mixed[0] = neutral;
    mixed[1] = no_change(sw);
    mixed[1].emotion = EMOLIP_EMOTION_JOY;
    result n = run(u, &neutral, 1, 1, 7);
    result j = run(u, &joy, 1, 1, 7);
    result m = run(u, mixed, 2, 1, 7);
    CHECK(n.n == m.n && j.n == m.n);
    if (n.n != m.n || j.n != m.n)
        return;
    double T = u->start[sw];
    /* before: up to the vowel before the switch's stretch, less the two
     * points a curve interval needs on either side and the lead */
    double before = unreached_before(u, sw);
    /* after: past the transition, the vowel whose first point the last
     * blended consonant pulls, and the points its inertia and tangents
     * reach */
    double after = anchor_after(u, phoneme_from(u, T + transition), 3);
    size_t equal_before = 0, equal_after = 0, differ = 0;
    for (size_t i = 0; i < m.n; i++) {
        double t = m.f[i].time;
        if (t < before) {
            CHECK_MSG(same_frame(&m.f[i], &n.f[i]), "%s: frame %zu (%.2f s) is not "
                      "the neutral run's", what, i, t);
            equal_before++;
        } else if (t > after) {
            CHECK_MSG(same_frame(&m.f[i], &j.f[i]), "%s: frame %zu (%.2f s) is not "
                      "the joy run's", what, i, t);
            equal_after++;
        } else if (!same_frame(&m.f[i], &n.f[i]) && !same_frame(&m.f[i], &j.f[i])) {
            differ++;
        }
    }
    CHECK_MSG(equal_before > 50 && equal_after > 50 && differ > 10,
              "%s: %zu frames as neutral, %zu as joy, %zu between", what,
              equal_before, equal_after, differ);
    /* around the switch, no faster than either pure run anywhere */
    steps sn = max_steps(&n, 0, n.n), sj = max_steps(&j, 0, j.n);
    size_t from = (size_t)(before * 100), to = (size_t)(after * 100) + 1;
    steps sm = max_steps(&m, from, to);
    for (int p = 0; p < EMOLIP_NLIPS; p++) {
        double lim = sn.lip[p] > sj.lip[p] ? sn.lip[p] : sj.lip[p];
        CHECK_MSG(sm.lip[p] <= lim + 1e-9, "%s, transition %.2f s: %s moves %.4f "
                  "mm a frame, the pure runs at most %.4f", what, transition,
                  emolip_lip_name(p), sm.lip[p], lim);
    }
    for (int k = 2; k < EMOLIP_NFAPS; k++) {
        double lim = sn.fap[k] > sj.fap[k] ? sn.fap[k] : sj.fap[k];
        CHECK_MSG(sm.fap[k] <= lim, "%s, transition %.2f s: FAP %d moves %.0f a "
                  "frame, the pure runs at most %.0f", what, transition, k + 1,
                  sm.fap[k], lim);
    }
    /* what each phoneme used: neutral before, joy once the transition is
     * over, a rising share of joy in between */
    CHECK(m.ninfo == n.ninfo);
    double last_weight = -1.0;
    for (int i = 0; i < m.ninfo; i++) {
        const emolip_phoneme_settings *ps = &m.set[i];
        const emolip_phoneme_info *in = &m.info[i];
        CHECK(ps->index == in->index);
        double mid = in->start + 0.5 * in->duration;
        int e_want = in->index < sw ? EMOLIP_EMOTION_NEUTRAL : EMOLIP_EMOTION_JOY;
        CHECK(ps->change == (in->index < sw ? 0 : 1));
        if (in->index < sw || mid >= T + transition) {
            for (int e = 0; e < EMOLIP_NEMOTIONS; e++)
                for (int p = 0; p < EMOLIP_NLIPS; p++)
                    CHECK(ps->emotion[e][p] == (e == e_want ? 1.0 : 0.0));
            CHECK(ps->weight == 1.0);
        } else {
            double w = emo_change_weight(&(emo_change){.at = T, .transition = transition},
                                         mid);
            CHECK_NEAR(ps->weight, w, 1e-12);
            CHECK_NEAR(ps->emotion[EMOLIP_EMOTION_JOY][0], w, 1e-12);
            CHECK_NEAR(ps->emotion[EMOLIP_EMOTION_NEUTRAL][0], 1.0 - w, 1e-12);
            CHECK(ps->weight > last_weight);
            last_weight = ps->weight;
        }
    }
    CHECK(transition == 0.0 || last_weight > 0.0);
    free(n.f);
    free(j.f);
    free(m.f);
}

static void test_switch(void)
{
    utt it, en;
    parse(&it, lang_it, it_segs);
    parse(&en, lang_en, en_segs);
    check_switch(&it, "Italian", EMOLIP_DEFAULT_TRANSITION_S);
    check_switch(&en, "English", EMOLIP_DEFAULT_TRANSITION_S);
    check_switch(&it, "Italian", 0.6);
    check_switch(&en, "English", 0.6);
}

/* A transition of 0 switches at the phoneme boundary; a long one spreads
 * the change over the phonemes after it, and moves the lips less from one
 * frame to the next. */
static void test_transition_length(void)
{
    utt u;
    parse(&u, lang_it, it_segs);
    int sw = 11; /* /k/ of "come" */
    change c[2] = {no_change(0), no_change(sw)};
    c[1].emotion = EMOLIP_EMOTION_JOY;
    c[0].transition = 0.0;
    result zero = run(&u, c, 2, 1, 7);
    c[0].transition = 1.5;
    result slow = run(&u, c, 2, 1, 7);
    change j = no_change(0);
    j.emotion = EMOLIP_EMOTION_JOY;
    result joy = run(&u, &j, 1, 1, 7);
    CHECK(zero.ninfo == slow.ninfo && zero.n == slow.n && zero.n == joy.n);
    double T = u.start[sw];
    int inside = 0;
    for (int i = 0; i < zero.ninfo && i < slow.ninfo; i++) {
        const emolip_phoneme_info *in = &zero.info[i];
        double mid = in->start + 0.5 * in->duration;
        if (in->index < sw) {
            CHECK(zero.set[i].emotion[EMOLIP_EMOTION_NEUTRAL][3] == 1.0);
            CHECK(slow.set[i].emotion[EMOLIP_EMOTION_NEUTRAL][3] == 1.0);
            continue;
        }
        /* 0: joy from the switch on, its targets those of the all-joy run
         * once past the stretch that holds the switch */
        CHECK(zero.set[i].weight == 1.0);
        CHECK(zero.set[i].emotion[EMOLIP_EMOTION_JOY][3] == 1.0);
        if (mid < T + 1.5) {
            CHECK(slow.set[i].weight < 1.0);
            inside++;
        } else {
            CHECK(slow.set[i].weight == 1.0);
        }
        if (in->start > anchor_after(&u, sw, 2) + 0.05 && in->kind != EMOLIP_KIND_PAUSE)
            CHECK_MSG(memcmp(zero.info[i].target_value, joy.info[i].target_value,
                             sizeof zero.info[i].target_value) == 0,
                      "phoneme %d '%s' has not the all-joy targets", i, in->symbol);
    }
    CHECK_MSG(inside >= 10, "%d phonemes inside the long transition", inside);
    /* the lip corners, which joy raises, rise faster with 0 than with the
     * long transition */
    size_t w0 = (size_t)((T - 0.1) * 100), w1 = (size_t)((T + 0.3) * 100);
    steps sz = max_steps(&zero, w0, w1), ss = max_steps(&slow, w0, w1);
    CHECK_MSG(ss.lip[EMOLIP_LIP_LC] < 0.6 * sz.lip[EMOLIP_LIP_LC],
              "LC moves %.4f mm a frame with the long transition, %.4f with 0",
              ss.lip[EMOLIP_LIP_LC], sz.lip[EMOLIP_LIP_LC]);
    /* the lip corners, which joy raises, rise later with the long one */
    size_t at = (size_t)((T + 0.3) * 100);
    CHECK(at < zero.n);
    if (at < zero.n)
        CHECK_MSG(slow.f[at].lip[EMOLIP_LIP_LC] < zero.f[at].lip[EMOLIP_LIP_LC],
                  "LC %.3f (long) against %.3f (0)", slow.f[at].lip[EMOLIP_LIP_LC],
                  zero.f[at].lip[EMOLIP_LIP_LC]);
    free(zero.f);
    free(slow.f);
    free(joy.f);
}

/* A script of changes on every few phonemes: emotions, qualifiers, rate,
 * transitions. */
static int script(const utt *u, int every, change *c, int cap)
{
    static const int emotions[] = {EMOLIP_EMOTION_JOY, EMOLIP_EMOTION_SADNESS,
                                   EMOLIP_EMOTION_ANGER, EMOLIP_EMOTION_NEUTRAL,
                                   EMOLIP_EMOTION_SURPRISE};
    int n = 0;
    for (int i = 0; i < u->n && n < cap; i += every, n++) {
        c[n] = no_change(i);
        c[n].emotion = emotions[n % 5];
        c[n].tension = n % 3 == 1 ? 0.8 : n % 3 == 2 ? -0.6 : 0.0;
        c[n].articulation = n % 4 == 1 ? 1.0 : n % 4 == 3 ? -1.0 : 0.0;
        c[n].rate = n % 5 == 2 ? 1.5 : 0.0;
        c[n].transition = n % 2 ? 0.0 : 0.35;
    }
    return n;
}

/* The same interleaving of settings and phonemes gives the same bytes
 * whatever the blocks and however the frames are pulled. */
static void test_streaming(void)
{
    const utt *us[2];
    utt it, en;
    parse(&it, lang_it, it_segs);
    parse(&en, lang_en, en_segs);
    us[0] = &it;
    us[1] = &en;
    for (int k = 0; k < 2; k++) {
        const utt *u = us[k];
        for (int every = 1; every <= 9; every += 4) {
            change c[MAX_PH];
            int nc = script(u, every, c, MAX_PH);
            result one = run(u, c, nc, 1, 1);
            static const struct {
                int block;
                size_t pull;
            } ways[] = {{1, 0}, {3, 5}, {8, 64}, {MAX_PH, 0}, {5, 1}};
            for (size_t w = 0; w < sizeof ways / sizeof ways[0]; w++) {
                /* blocks end at every change anyway: with a change on every
                 * phoneme and blocks of 3, each boundary has one */
                result r = run(u, c, nc, ways[w].block, ways[w].pull);
                CHECK_MSG(r.n == one.n && memcmp(r.f, one.f, one.n * sizeof *one.f) == 0,
                          "changes every %d, blocks of %d, pulls of %zu: frames differ",
                          every, ways[w].block, ways[w].pull);
                CHECK(r.ninfo == one.ninfo &&
                      memcmp(r.set, one.set, (size_t)one.ninfo * sizeof *one.set) == 0 &&
                      memcmp(r.info, one.info, (size_t)one.ninfo * sizeof *one.info) == 0);
                free(r.f);
            }
            free(one.f);
        }
    }
}

/* The qualifiers and the rate override change too; far from the change the
 * frames are those of a run with the new settings throughout. */
static void test_qualifiers(void)
{
    utt u;
    parse(&u, lang_en, en_segs);
    int sw = 27; /* "is lovely" */
    change after = no_change(0);
    after.emotion = EMOLIP_EMOTION_ANGER;
    after.tension = 1.0;
    after.articulation = 1.0;
    after.rate = 1.3;
    change c[2] = {no_change(0), after};
    c[1].at = sw;
    result m = run(&u, c, 2, 1, 3);
    result pure = run(&u, &after, 1, 1, 3);
    change base = no_change(0);
    result plain = run(&u, &base, 1, 1, 3);
    double after_t = anchor_after(&u, phoneme_from(&u, u.start[sw] + 0.25), 3);
    double before_t = unreached_before(&u, sw);
    int same_after = 1, same_before = 1, counted = 0;
    for (size_t i = 0; i < m.n && i < pure.n; i++) {
        if (m.f[i].time > after_t) {
            same_after &= same_frame(&m.f[i], &pure.f[i]);
            counted++;
        }
        if (m.f[i].time < before_t)
            same_before &= same_frame(&m.f[i], &plain.f[i]);
    }
    CHECK(same_after && same_before && counted > 50);
    /* the reported settings: the rate given, the ratio it makes */
    for (int i = 0; i < m.ninfo; i++)
        if (m.info[i].index >= sw && m.set[i].weight == 1.0 &&
            m.info[i].kind != EMOLIP_KIND_PAUSE) {
            CHECK(m.set[i].rate == 1.3 && m.set[i].tension == 1.0 &&
                  m.set[i].articulation == 1.0);
            CHECK_NEAR(m.set[i].ratio, 1.0 / 1.3, 1e-12);
        }
    free(m.f);
    free(pure.f);
    free(plain.f);
}

/* Changes between the same two pushes are one; settings equal to those in
 * force change nothing; a refused setting says why. */
static void test_changes(void)
{
    emolip_session *s = NULL;
    CHECK_STATUS(emolip_session_new(&s, db, lang_it), EMOLIP_OK);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_INFO, 1), EMOLIP_OK);
    double v;
    CHECK_STATUS(emolip_session_get(s, EMOLIP_PARAM_TRANSITION, &v), EMOLIP_OK);
    CHECK(v == EMOLIP_DEFAULT_TRANSITION_S);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TENSION, 0.5), EMOLIP_OK);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 0); /* before a push */
    CHECK_STATUS(emolip_session_push(s, "#", 0.3, -1), EMOLIP_OK);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TENSION, 0.5), EMOLIP_OK);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 0); /* the same */
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_EMOTION, EMOLIP_EMOTION_JOY),
                 EMOLIP_OK);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TENSION, 0.0), EMOLIP_OK);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 1);
    /* back to what was in force: no change at all */
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_EMOTION, EMOLIP_EMOTION_NEUTRAL),
                 EMOLIP_OK);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TENSION, 0.5), EMOLIP_OK);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 0);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_EMOTION, EMOLIP_EMOTION_SADNESS),
                 EMOLIP_OK);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TRANSITION, 0.0), EMOLIP_OK);
    CHECK_STATUS(emolip_session_push(s, "m", 0.06, -1), EMOLIP_OK);
    CHECK_STATUS(emolip_session_push(s, "a1", 0.12, -1), EMOLIP_OK);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 1);
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_FPS, 50), EMOLIP_ERR_STATE);
    CHECK_CONTAINS(emolip_session_last_error(s), "whole utterance");
    CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_FAPU_MNS0, 31), EMOLIP_ERR_STATE);
    CHECK_CONTAINS(emolip_session_last_error(s), "FAPU");
    CHECK_STATUS(emolip_session_push(s, "#", 0.3, -1), EMOLIP_OK);
    CHECK_STATUS(emolip_session_finish(s), EMOLIP_OK);
    emolip_phoneme_info in;
    emolip_phoneme_settings ps;
    int n = 0;
    while (emolip_session_pull_info_v2(s, &in, &ps) == EMOLIP_OK) {
        /* the transition of 0 set after the emotion, before the push, is
         * the change's: sadness in full from /m/ */
        CHECK(ps.change == (in.index == 0 ? 0 : 1));
        CHECK(ps.tension == 0.5);
        CHECK(ps.emotion[in.index == 0 ? EMOLIP_EMOTION_NEUTRAL : EMOLIP_EMOTION_SADNESS]
                        [0] == 1.0);
        n++;
    }
    CHECK(n == 4);
    CHECK(emolip_session_pull_info_v2(s, &in, NULL) == EMOLIP_DONE);
    /* reset keeps the settings in force as those of the new utterance */
    CHECK_STATUS(emolip_session_reset(s), EMOLIP_OK);
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 0);
    CHECK_STATUS(emolip_session_get(s, EMOLIP_PARAM_EMOTION, &v), EMOLIP_OK);
    CHECK(v == EMOLIP_EMOTION_SADNESS);
    CHECK_STATUS(emolip_session_push(s, "a1", 0.12, -1), EMOLIP_OK);
    CHECK_STATUS(emolip_session_finish(s), EMOLIP_OK);
    CHECK(emolip_session_pull_info_v2(s, &in, &ps) == EMOLIP_OK);
    CHECK(ps.change == 0 && ps.emotion[EMOLIP_EMOTION_SADNESS][3] == 1.0);
    CHECK(emolip_phoneme_settings_size() == sizeof(emolip_phoneme_settings));
    emolip_session_free(s);
}

#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
static size_t heap_in_use(void) { return mallinfo2().uordblks; }
#else
static size_t heap_in_use(void) { return 0; }
#endif

/* A long stream with a change in every sentence keeps its memory flat:
 * the changes no blend can reach any more are dropped. */
static void test_long_stream(void)
{
    utt u;
    parse(&u, lang_it, it_segs);
    emolip_session *s = NULL;
    CHECK_STATUS(emolip_session_new(&s, db, lang_it), EMOLIP_OK);
    emolip_frame f[64];
    size_t n, heap50 = 0;
    for (int rep = 0; rep < 300; rep++) {
        if (rep == 50)
            heap50 = heap_in_use();
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_EMOTION, rep % 7), EMOLIP_OK);
        CHECK_STATUS(emolip_session_set(s, EMOLIP_PARAM_TENSION, (rep % 3) - 1.0),
                     EMOLIP_OK);
        for (int i = 0; i < u.n; i++) {
            CHECK_STATUS(emolip_session_push(s, u.sym[i], u.dur[i], -1), EMOLIP_OK);
            while (emolip_session_pull_n(s, f, 64, &n) == EMOLIP_OK)
                ;
        }
    }
    CHECK(emolip_session_counter(s, EMOLIP_COUNT_CHANGES) == 299);
    /* 250 changes kept would take over 300 KiB */
    CHECK_MSG(heap_in_use() < heap50 + 64 * 1024, "heap %zu after 50 sentences, "
              "%zu after 300", heap50, heap_in_use());
    emolip_session_free(s);
}

/* The weight: 0 before the change, smooth, 1 at the end of the transition;
 * a step for 0; blends of overlapping changes weigh 1 in all. */
static void test_weight(void)
{
    emo_change c;
    memset(&c, 0, sizeof c);
    c.at = 1.0;
    c.transition = 0.5;
    CHECK(emo_change_weight(&c, 0.99) == 0.0);
    CHECK(emo_change_weight(&c, 1.0) == 0.0);
    CHECK_NEAR(emo_change_weight(&c, 1.25), 0.5, 1e-15);
    CHECK(emo_change_weight(&c, 1.5) == 1.0);
    CHECK(emo_change_weight(&c, 9.0) == 1.0);
    double prev = 0.0;
    for (int i = 1; i <= 100; i++) {
        double w = emo_change_weight(&c, 1.0 + 0.005 * i);
        CHECK(w >= prev);
        prev = w;
    }
    c.transition = 0.0;
    CHECK(emo_change_weight(&c, 0.999) == 0.0 && emo_change_weight(&c, 1.0) == 1.0);

    emo_change ch[4];
    memset(ch, 0, sizeof ch);
    for (int i = 0; i < 4; i++) {
        ch[i].at = 0.1 * i;
        ch[i].transition = 1.0;
        ch[i].x.tension = i;
    }
    emo_changes list = {ch, 4, 4, 0};
    emo_blend b;
    emo_blend_at(&list, 3, 0.65, &b);
    CHECK(b.n == 4);
    double sum = 0.0;
    for (int i = 0; i < b.n; i++)
        sum += b.w[i];
    CHECK_NEAR(sum, 1.0, 1e-12);
    CHECK(b.ch[0] == &ch[3] && b.ch[3] == &ch[0]);
    emo_blend_at(&list, 3, 1.35, &b); /* change 3 complete */
    CHECK(b.n == 1 && b.w[0] == 1.0 && emo_blend_tension(&b) == 3.0);
    emo_blend_at(&list, 2, 0.65, &b); /* a phoneme pushed under change 2 */
    CHECK(b.n == 3 && b.ch[0] == &ch[2]);

    /* the whole matrix is its columns bit for bit, -0 entries (which the
     * sums make +0) and all, for one set of settings (its own path) and for
     * a blend of several */
    for (int i = 0; i < 4; i++)
        for (int e = 0; e < EMO_NE; e++)
            for (int p = 0; p < EMO_NL; p++)
                ch[i].x.m[e][p] = (e + p + i) % 3 == 0 ? -0.0 : (e - 3.5) * (p + 1) / (i + 7.0);
    for (int k = 0; k < 2; k++) {
        emo_blend_at(&list, 3, k ? 0.65 : 1.35, &b);
        CHECK(b.n == (k ? 4 : 1));
        double m[EMO_NE][EMO_NL], col[EMO_NE];
        emo_blend_matrix(&b, m);
        int same = 1;
        for (int p = 0; p < EMO_NL; p++) {
            emo_blend_column(&b, p, col);
            for (int e = 0; e < EMO_NE; e++)
                same &= memcmp(&m[e][p], &col[e], sizeof col[e]) == 0;
        }
        CHECK(same);
        if (!k) /* change 3 alone: its -0 made +0 */
            CHECK(!signbit(m[0][0]) && m[0][0] == 0.0);
    }
}

int main(void)
{
    char err[512], path[1024];
    snprintf(path, sizeof path, "%s/data/default.emodb", EMOLIP_SOURCE_DIR);
    if (emolip_db_load(&db, path, err, sizeof err) != EMOLIP_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    snprintf(path, sizeof path, "%s/lang_tables/it.tsv", EMOLIP_SOURCE_DIR);
    if (emolip_lang_load(&lang_it, path, err, sizeof err) != EMOLIP_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    snprintf(path, sizeof path, "%s/lang_tables/en.tsv", EMOLIP_SOURCE_DIR);
    if (emolip_lang_load(&lang_en, path, err, sizeof err) != EMOLIP_OK) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    test_weight();
    test_switch();
    test_transition_length();
    test_streaming();
    test_qualifiers();
    test_changes();
    test_long_stream();
    emolip_lang_free(lang_it);
    emolip_lang_free(lang_en);
    emolip_db_free(db);
    return check_report("test_blend");
}
