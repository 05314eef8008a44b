/* engine.c: a session over the library. Loads the database, the language
 * table and the emotion the options name; pushes the phonemes of each
 * utterance and hands every frame to a sink as soon as the session
 * releases it, so output streams while input is still arriving. Before
 * each phoneme it gives the session what the emotion track asks for
 * (track.c): the library blends each change in (EMOLIP_PARAM_TRANSITION). */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define DEFAULT_LANG "it"
#define BATCH_FRAMES 256

/* A loader's status as an exit status: unreadable or malformed data is
 * bad input, anything else a runtime failure. */
static int load_exit(int status)
{
    return status == EMOLIP_ERR_NOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
}

static int emotion_open_for(emolip_emotion **out, const char *spec, const char *who);

/* Whether name (not a path) names a language with tables of several phone
 * sets along the search path: some table is named name-SOMETHING (the
 * library's emolip_lang_choose looks at the same). */
static int has_family(const char *name)
{
    if (strchr(name, '/') || cli_is_file(name))
        return 0;
    size_t len = 0, n = strlen(name);
    emolip_data_list(EMOLIP_DATA_LANG, NULL, 0, &len);
    char *text = cli_xrealloc(NULL, len + 1);
    int found = 0;
    if (emolip_data_list(EMOLIP_DATA_LANG, text, len + 1, NULL) == EMOLIP_OK)
        for (char *p = text; *p && !found;) {
            size_t k = strcspn(p, "\n");
            if (k > n + 1 && p[n] == '-' && strncasecmp(p, name, n) == 0)
                found = 1;
            p += k + (p[k] == '\n');
        }
    free(text);
    return found;
}

int cli_engine_open(cli_engine *e, const cli_opts *o)
{
    memset(e, 0, sizeof *e);
    char err[1024];
    int rc = cli_find_db(e->db_path, sizeof e->db_path, o->db);
    if (rc != CLI_EXIT_OK)
        return rc;
    int st = emolip_db_load(&e->db, e->db_path, err, sizeof err);
    if (st != EMOLIP_OK)
        return cli_error(load_exit(st), "%s", err);
    const char *lang = o->lang ? o->lang : DEFAULT_LANG;
    char first[64];
    if (has_family(lang) && strlen(lang) < sizeof e->family) {
        snprintf(e->family, sizeof e->family, "%s", lang);
        /* a language without a table of its own name ("de": de-ipa,
         * de-sampa) starts with the first of its tables */
        if (emolip_data_find(EMOLIP_DATA_LANG, lang, NULL, 0, NULL) == EMOLIP_ERR_NOT_FOUND &&
            emolip_lang_choose(lang, NULL, 0, first, sizeof first, NULL) == EMOLIP_OK)
            lang = first;
    }
    rc = cli_find_lang(e->lang_path, sizeof e->lang_path, lang);
    if (rc != CLI_EXIT_OK) {
        cli_engine_close(e);
        return rc;
    }
    st = emolip_lang_load(&e->lang, e->lang_path, err, sizeof err);
    if (st != EMOLIP_OK) {
        cli_engine_close(e);
        return cli_error(load_exit(st), "%s", err);
    }
    const char *pause = emolip_lang_pause_symbol(e->lang);
    snprintf(e->pause, sizeof e->pause, "%s", pause ? pause : "");
    return CLI_EXIT_OK;
}

void cli_engine_close(cli_engine *e)
{
    emolip_lang_free(e->lang);
    emolip_db_free(e->db);
    e->lang = NULL;
    e->db = NULL;
}

int cli_emotion_open(emolip_emotion **out, const char *spec)
{
    return emotion_open_for(out, spec, "--emotion");
}

static int emotion_open_for(emolip_emotion **out, const char *spec, const char *who)
{
    *out = NULL;
    int st;
    char err[1024];
    if (!spec || !*spec)
        spec = "neutral";
    if (emolip_emotion_id_find(spec) >= 0) {
        st = emolip_emotion_from_name(out, spec);
        if (st != EMOLIP_OK)
            return cli_error(CLI_EXIT_FAIL, "%s %s: %s", who, spec,
                             emolip_status_str(st));
        return CLI_EXIT_OK;
    }
    char path[1024];
    int rc = cli_find_emotion_for(path, sizeof path, spec, who);
    if (rc != CLI_EXIT_OK)
        return rc;
    st = emolip_emotion_load(out, path, err, sizeof err);
    if (st != EMOLIP_OK)
        return cli_error(load_exit(st), "%s", err);
    return CLI_EXIT_OK;
}

/* ---- runs ---- */

static int set_param(cli_run *r, int param, const char *name, double value)
{
    int st = emolip_session_set(r->s, param, value);
    if (st == EMOLIP_OK)
        return CLI_EXIT_OK;
    char num[CLI_NUMBER_MAX];
    return cli_error(st == EMOLIP_ERR_RANGE ? CLI_EXIT_USAGE : CLI_EXIT_FAIL,
                     "%s %s: %s", name, cli_fixed(num, value, 4),
                     *emolip_session_last_error(r->s)
                         ? emolip_session_last_error(r->s)
                         : emolip_status_str(st));
}

static int configure(cli_run *r, const cli_settings *set, int fps)
{
    struct {
        int param;
        const char *name;
        double value;
    } params[] = {
        {EMOLIP_PARAM_FPS, "--fps", fps},
        {EMOLIP_PARAM_TENSION, "--tension", set->tension},
        {EMOLIP_PARAM_ARTICULATION, "--articulation", set->articulation},
        {EMOLIP_PARAM_RATE, "--rate", set->rate},
        {EMOLIP_PARAM_LEAD, "--lead", set->lead},
        {EMOLIP_PARAM_TRANSITION, "--transition",
         set->transition >= 0 ? set->transition : EMOLIP_DEFAULT_TRANSITION_S},
        {EMOLIP_PARAM_COARTICULATION, "--no-coarticulation",
         set->coarticulation},
        {EMOLIP_PARAM_CORRELATION, "--no-correlation", set->correlation},
        {EMOLIP_PARAM_INFO, "info", r->sink.phoneme != NULL},
        {EMOLIP_PARAM_FAPU_MNS0, "--fapu (MNS0)", set->fapu[0]},
        {EMOLIP_PARAM_FAPU_MW0, "--fapu (MW0)", set->fapu[1]},
        {EMOLIP_PARAM_FAPU_ENS0, "--fapu (ENS0)", set->fapu[2]},
    };
    size_t n = sizeof params / sizeof params[0];
    if (!set->has_fapu)
        n -= 3;
    for (size_t i = 0; i < n; i++) {
        int rc = set_param(r, params[i].param, params[i].name, params[i].value);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    int rc = cli_emotion_open(&r->emotion, set->emotion);
    if (rc != CLI_EXIT_OK)
        return rc;
    int st = emolip_session_set_emotion(r->s, r->emotion);
    if (st == EMOLIP_ERR_NOT_FOUND)
        return cli_error(CLI_EXIT_USAGE,
                         "--emotion %s: the database '%s' lacks an emotion it "
                         "needs (%s)",
                         emolip_emotion_name(r->emotion),
                         emolip_db_name(r->e->db),
                         emolip_session_last_error(r->s));
    if (st != EMOLIP_OK)
        return cli_error(CLI_EXIT_FAIL, "--emotion: %s",
                         emolip_status_str(st));
    cli_expr_effective(set, NULL, 0, NULL, &r->cur);
    return CLI_EXIT_OK;
}

/* "a", "t+s", or "-" for a pause: what a table makes of a symbol. */
static void describe_lookup(const emolip_db *db, const emolip_lang *lang, const char *sym,
                            char *out, size_t cap, emolip_lookup *lk)
{
    if (emolip_lang_lookup(lang, db, emolip_lang_symbol_for(lang, sym), lk) != EMOLIP_OK) {
        snprintf(out, cap, "?");
        lk->nvisemes = -1;
        return;
    }
    if (lk->nvisemes == 0)
        snprintf(out, cap, "a pause");
    else if (lk->nvisemes == 1)
        snprintf(out, cap, "%s", emolip_db_viseme_name(db, lk->viseme[0]));
    else
        snprintf(out, cap, "%s+%s", emolip_db_viseme_name(db, lk->viseme[0]),
                 emolip_db_viseme_name(db, lk->viseme[1]));
}

/* Another table of the language that knows the symbols as well as the
 * chosen one (the same shares) but reads one of them as other visemes:
 * the choice was made by the order of the tables, not by the input, and
 * is said as a warning (MFA 1.x French and SAMPA both have '@', the nasal
 * a in one and the schwa in the other). */
static void warn_if_ambiguous(const cli_run *r, const cli_engine *e, const cli_utt *u,
                              const char *const *sym, size_t n, const char *chosen)
{
    double known = 0.0, exact = 0.0;
    emolip_lang_coverage(r->lang, sym, n, &known, &exact);
    size_t len = 0, fn = strlen(e->family);
    emolip_data_list(EMOLIP_DATA_LANG, NULL, 0, &len);
    char *names = cli_xrealloc(NULL, len + 1);
    if (emolip_data_list(EMOLIP_DATA_LANG, names, len + 1, NULL) != EMOLIP_OK)
        names[0] = '\0';
    int warned = 0;
    for (char *p = names; *p && !warned;) {
        size_t k = strcspn(p, "\n");
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(k < 63 ? k : 63), p);
        p += k + (p[k] == '\n');
        int member = strncasecmp(name, e->family, fn) == 0 &&
                     (name[fn] == '\0' || (name[fn] == '-' && name[fn + 1]));
        if (!member || strcasecmp(name, chosen) == 0)
            continue;
        char path[1024], err[256];
        emolip_lang *other = NULL;
        if (emolip_data_find(EMOLIP_DATA_LANG, name, path, sizeof path, NULL) != EMOLIP_OK ||
            emolip_lang_load(&other, path, err, sizeof err) != EMOLIP_OK)
            continue;
        double k2 = 0.0, e2 = 0.0;
        emolip_lang_coverage(other, sym, n, &k2, &e2);
        for (size_t i = 0; i < n && k2 == known && e2 == exact && !warned; i++) {
            if (!*sym[i])
                continue;
            char a[80], b[80];
            emolip_lookup la, lb;
            describe_lookup(e->db, r->lang, sym[i], a, sizeof a, &la);
            describe_lookup(e->db, other, sym[i], b, sizeof b, &lb);
            if (strcmp(a, b) == 0 && la.kind == lb.kind)
                continue;
            cli_warning("%s: --lang %s: the tables %s and %s know as many of its phonemes "
                        "(%.0f%%) but read '%s' differently (%s, %s): %s was taken, the "
                        "first in their order; give --lang %s or --lang %s for the phone "
                        "set it is in", u->source, e->family, emolip_lang_name(r->lang),
                        emolip_lang_name(other), known * 100.0, sym[i], a, b,
                        emolip_lang_name(r->lang), emolip_lang_name(r->lang),
                        emolip_lang_name(other));
            warned = 1;
        }
        emolip_lang_free(other);
    }
    free(names);
}

/* The table for the utterances' symbols, among those of e->family: the
 * engine's if it is the one chosen, else loaded for the run. */
static int choose_lang(cli_run *r, const cli_engine *e, const cli_utt *utts, size_t nutts)
{
    const cli_utt *u = NULL;
    for (size_t i = 0; i < nutts && !u; i++)
        if (utts[i].n > 0)
            u = &utts[i];
    if (!u)
        return CLI_EXIT_OK;
    const char **sym = cli_xrealloc(NULL, u->n * sizeof *sym);
    for (size_t i = 0; i < u->n; i++)
        sym[i] = u->phone[i].symbol;
    char name[64];
    double known = 0.0;
    int st = emolip_lang_choose(e->family, sym, u->n, name, sizeof name, &known);
    if (st != EMOLIP_OK) {
        free(sym);
        return CLI_EXIT_OK; /* keep the engine's table */
    }
    r->known = known;
    const char *have = emolip_lang_name(e->lang);
    if (strcasecmp(name, have) != 0) {
        char path[1024], err[1024];
        if (emolip_data_find(EMOLIP_DATA_LANG, name, path, sizeof path, NULL) != EMOLIP_OK) {
            free(sym);
            return CLI_EXIT_OK;
        }
        st = emolip_lang_load(&r->own_lang, path, err, sizeof err);
        if (st != EMOLIP_OK) {
            free(sym);
            return cli_error(load_exit(st), "%s", err);
        }
        r->lang = r->own_lang;
        const char *pause = emolip_lang_pause_symbol(r->lang);
        snprintf(r->pause, sizeof r->pause, "%s", pause ? pause : "");
    }
    if (cli_verbose())
        cli_note("%s: --lang %s: the table %s knows %.0f%% of its phonemes, the most of "
                 "the tables of '%s' (its phone set: %s; --lang %s always takes it)",
                 u->source, e->family, emolip_lang_name(r->lang), known * 100.0,
                 e->family, emolip_lang_phoneset(r->lang), emolip_lang_name(r->lang));
    warn_if_ambiguous(r, e, u, sym, u->n, name);
    free(sym);
    return CLI_EXIT_OK;
}

int cli_run_start(cli_run *r, const cli_engine *e, const cli_settings *set,
                  int fps, cli_sink sink)
{
    return cli_run_start_utt(r, e, set, fps, sink, NULL, 0);
}

const char *cli_run_lang_name(const cli_run *r)
{
    return emolip_lang_name(r->lang ? r->lang : r->e->lang);
}

int cli_run_start_utt(cli_run *r, const cli_engine *e, const cli_settings *set,
                      int fps, cli_sink sink, const cli_utt *utts, size_t nutts)
{
    memset(r, 0, sizeof *r);
    r->e = e;
    r->sink = sink;
    r->set = *set;
    r->lang = e->lang;
    r->known = -1.0;
    snprintf(r->pause, sizeof r->pause, "%s", e->pause);
    if (e->family[0] && nutts > 0) {
        int rc = choose_lang(r, e, utts, nutts);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    int st = emolip_session_new(&r->s, e->db, r->lang);
    if (st != EMOLIP_OK)
        return cli_error(CLI_EXIT_FAIL, "cannot start a session: %s",
                         emolip_status_str(st));
    r->batch_cap = BATCH_FRAMES;
    r->batch = cli_xrealloc(NULL, r->batch_cap * sizeof *r->batch);
    int rc = configure(r, set, fps);
    if (rc != CLI_EXIT_OK)
        cli_run_free(r);
    return rc;
}

void cli_run_free(cli_run *r)
{
    emolip_session_free(r->s);
    emolip_lang_free(r->own_lang);
    r->own_lang = NULL;
    r->lang = NULL;
    emolip_emotion_free(r->emotion);
    for (size_t i = 0; i < r->nemo; i++)
        emolip_emotion_free(r->emo[i].e);
    free(r->emo);
    free(r->given);
    free(r->batch);
    cli_buf_free(&r->warned);
    r->s = NULL;
    r->emotion = NULL;
    r->emo = NULL;
    r->nemo = 0;
    r->given = NULL;
    r->ngiven = r->given_head = r->given_cap = 0;
    r->batch = NULL;
}

void cli_run_set_track(cli_run *r, const cli_track *track)
{
    r->track = track;
}

const char *cli_run_emotion_name(const cli_run *r)
{
    return r->emotion ? emolip_emotion_name(r->emotion) : "neutral";
}

static int session_failure(const cli_run *r, int st, const char *what)
{
    const char *msg = emolip_session_last_error(r->s);
    return cli_error(CLI_EXIT_FAIL, "%s: %s", what,
                     *msg ? msg : emolip_status_str(st));
}

/* Hands every frame and phoneme the session has released to the sink. */
static int drain(cli_run *r)
{
    for (;;) {
        size_t n = 0;
        int st = emolip_session_pull_n(r->s, r->batch, r->batch_cap, &n);
        if (st == EMOLIP_AGAIN || st == EMOLIP_DONE)
            break;
        if (st != EMOLIP_OK)
            return session_failure(r, st, "pulling frames");
        int rc = r->sink.frames(r->sink.ctx, r->batch, n);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    if (!r->sink.phoneme)
        return CLI_EXIT_OK;
    for (;;) {
        emolip_phoneme_info info;
        emolip_phoneme_settings used;
        int st = emolip_session_pull_info_v2(r->s, &info, &used);
        if (st == EMOLIP_AGAIN || st == EMOLIP_DONE)
            return CLI_EXIT_OK;
        if (st != EMOLIP_OK)
            return session_failure(r, st, "pulling phoneme details");
        /* what the phoneme was given; those of zero duration have no info */
        while (r->given_head < r->ngiven && r->given[r->given_head].phoneme < info.index)
            r->given_head++;
        cli_phoneme_more more = {NULL, &used};
        if (r->given_head < r->ngiven && r->given[r->given_head].phoneme == info.index)
            more.given = &r->given[r->given_head].x;
        int rc = r->sink.phoneme(r->sink.ctx, &info, &more);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
}

/* The emotion of an expression: its emotion mixed with neutral by its
 * intensity, made once per run. */
static int expr_emotion(cli_run *r, const cli_expr *x, emolip_emotion **out)
{
    for (size_t i = 0; i < r->nemo; i++)
        if (strcmp(r->emo[i].spec, x->emotion) == 0 &&
            r->emo[i].intensity == x->intensity) {
            *out = r->emo[i].e;
            return CLI_EXIT_OK;
        }
    emolip_emotion *e = NULL;
    int rc = emotion_open_for(&e, x->emotion, x->where[0] ? x->where : "emotion");
    if (rc != CLI_EXIT_OK)
        return rc;
    if (x->intensity < 1.0) {
        double m[49];
        emolip_emotion_matrix(e, m);
        for (int p = 0; p < EMOLIP_NLIPS; p++) {
            for (int row = 0; row < EMOLIP_NEMOTIONS; row++)
                m[row * EMOLIP_NLIPS + p] *= x->intensity;
            m[EMOLIP_EMOTION_NEUTRAL * EMOLIP_NLIPS + p] += 1.0 - x->intensity;
        }
        char name[64], err[256];
        snprintf(name, sizeof name, "%.50s %.0f%%", emolip_emotion_name(e),
                 x->intensity * 100.0);
        emolip_emotion *mixed = NULL;
        int st = emolip_emotion_from_matrix(&mixed, name, m, err, sizeof err);
        emolip_emotion_free(e);
        if (st != EMOLIP_OK)
            return cli_error(CLI_EXIT_USAGE, "%s: emotion %s at %.0f%%: %s", x->where,
                             x->emotion, x->intensity * 100.0, err);
        e = mixed;
    }
    r->emo = cli_xrealloc(r->emo, (r->nemo + 1) * sizeof *r->emo);
    struct cli_run_emotion *slot = &r->emo[r->nemo++];
    snprintf(slot->spec, sizeof slot->spec, "%s", x->emotion);
    slot->intensity = x->intensity;
    slot->e = e;
    *out = e;
    return CLI_EXIT_OK;
}

/* Gives the session the expression x, where it differs from what the
 * session has. */
static int give(cli_run *r, const cli_expr *x)
{
    if (strcmp(x->emotion, r->cur.emotion) != 0 || x->intensity != r->cur.intensity) {
        emolip_emotion *e = NULL;
        int rc = expr_emotion(r, x, &e);
        if (rc != CLI_EXIT_OK)
            return rc;
        int st = emolip_session_set_emotion(r->s, e);
        if (st != EMOLIP_OK)
            return cli_error(st == EMOLIP_ERR_NOT_FOUND ? CLI_EXIT_USAGE : CLI_EXIT_FAIL,
                             "%s: emotion %s: %s", x->where, x->emotion,
                             emolip_session_last_error(r->s));
    }
    struct {
        int param;
        double want, have;
        const char *name;
    } q[2] = {{EMOLIP_PARAM_TENSION, x->tension, r->cur.tension, "tension"},
              {EMOLIP_PARAM_ARTICULATION, x->articulation, r->cur.articulation,
               "articulation"}};
    for (int i = 0; i < 2; i++)
        if (q[i].want != q[i].have) {
            int st = emolip_session_set(r->s, q[i].param, q[i].want);
            if (st != EMOLIP_OK)
                return cli_error(CLI_EXIT_USAGE, "%s: %s: %s", x->where, q[i].name,
                                 emolip_session_last_error(r->s));
        }
    r->cur = *x;
    return CLI_EXIT_OK;
}

/* Remembers what a pushed phoneme was given, for its info. */
static void remember_given(cli_run *r, const cli_expr *x)
{
    if (!r->sink.phoneme)
        return;
    if (r->given_head > 0 && r->given_head == r->ngiven)
        r->given_head = r->ngiven = 0;
    if (r->ngiven == r->given_cap) {
        if (r->given_head > 0) { /* move the rest to the front */
            memmove(r->given, r->given + r->given_head,
                    (r->ngiven - r->given_head) * sizeof *r->given);
            r->ngiven -= r->given_head;
            r->given_head = 0;
        }
        if (r->ngiven == r->given_cap) {
            r->given_cap = r->given_cap ? r->given_cap * 2 : 64;
            r->given = cli_xrealloc(r->given, r->given_cap * sizeof *r->given);
        }
    }
    r->given[r->ngiven].phoneme = r->pushed;
    r->given[r->ngiven].x = *x;
    r->ngiven++;
}

/* The symbol to push: silences the reader added, or spelled the way
 * another phone set does, become the table's pause (the library's rule,
 * which the builder and the evaluation follow too). */
static const char *resolve(const cli_run *r, const char *symbol)
{
    return emolip_lang_symbol_for(r->lang, symbol);
}

/* Bytes of symbols remembered for the warnings. Each phoneme that falls
 * back scans them, so an unbounded list made a file of distinct unknown
 * symbols quadratic (40000 of them took 14 s; see docs/ROBUSTNESS.md). */
#define MAX_WARNED_BYTES 4096

static int already_warned(cli_run *r, const char *symbol)
{
    if (r->warned.len > MAX_WARNED_BYTES)
        return 1; /* the list is full, and the user was told */
    for (size_t i = 0; i < r->warned.len; i += strlen(r->warned.data + i) + 1)
        if (strcmp(r->warned.data + i, symbol) == 0)
            return 1;
    size_t n = strlen(symbol) + 1;
    if (r->warned.len + n > MAX_WARNED_BYTES) {
        cli_warning("more symbols fall back to other visemes; they are not "
                    "listed one by one");
        /* past the limit: from now on every symbol counts as warned */
        while (r->warned.len <= MAX_WARNED_BYTES)
            if (cli_buf_add(&r->warned, "", 1) != 0)
                break;
        return 1;
    }
    cli_buf_add(&r->warned, symbol, n);
    return 0;
}

/* One warning per symbol that fell back to another viseme: always for a
 * symbol the table does not list; with -v also for the nearest-viseme
 * fallbacks, which tables use by design (English ng, Italian j). */
static void warn_fallback(cli_run *r, const cli_utt *u, const cli_phone *ph,
                          const char *symbol)
{
    int64_t unknown = emolip_session_counter(r->s, EMOLIP_COUNT_UNKNOWN);
    int64_t nearest = emolip_session_counter(r->s, EMOLIP_COUNT_NEAREST);
    int warn = unknown > r->unknown || (nearest > r->nearest && cli_verbose());
    r->unknown = unknown;
    r->nearest = nearest;
    if (!warn)
        return;
    if (already_warned(r, symbol))
        return;
    const char *msg = emolip_session_last_warning(r->s);
    if (*msg)
        cli_warning("%s:%d: %s", u->source, ph->line, msg);
    else
        cli_warning("%s:%d: '%s' is not in the language table '%s'; using a "
                    "fallback viseme",
                    u->source, ph->line, symbol, emolip_lang_name(r->lang));
}

/* Most of an utterance's symbols unknown to the table: the wrong --lang,
 * or words where phones were meant (a TextGrid's word tier). */
static void warn_unknown_share(const cli_run *r, const cli_utt *u, int64_t unknown,
                               size_t sounds)
{
    if (unknown <= 0 || (size_t)unknown * 2 < sounds)
        return;
    cli_buf names = {0};
    cli_data_names(EMOLIP_DATA_LANG, &names);
    if (r->known >= 0.0) /* the table was chosen: none of the language's knows them */
        cli_warning("%s: %lld of its %zu phonemes are not in the language table '%s', the "
                    "one of '%s' that knows most of them: is --lang right (found: %s), are "
                    "they phones (not the words of a TextGrid: --tier), and of a phone set "
                    "with a table (lang_tables/README.md)?", u->source, (long long)unknown,
                    sounds, emolip_lang_name(r->lang), r->e->family,
                    names.len ? names.data : "none");
    else
        cli_warning("%s: %lld of its %zu phonemes are not in the language table '%s': is "
                    "--lang right (found: %s), and are they phones (not the words of a "
                    "TextGrid: --tier)?", u->source, (long long)unknown, sounds,
                    emolip_lang_name(r->lang), names.len ? names.data : "none");
    cli_buf_free(&names);
}

int cli_run_push(cli_run *r, const cli_utt *u)
{
    int64_t unknown_before = emolip_session_counter(r->s, EMOLIP_COUNT_UNKNOWN);
    size_t sounds = 0;
    cli_expr x;
    int x_of = -2; /* the expr index x was made from: -2 none yet */
    for (size_t i = 0; i < u->n; i++) {
        const cli_phone *ph = &u->phone[i];
        const char *symbol = resolve(r, ph->symbol);
        double seconds = (double)ph->ticks / (double)CLI_TICKS_PER_SECOND;
        int of = ph->expr >= 0 && (size_t)ph->expr < u->nexpr ? ph->expr : -1;
        /* without an --emotion-track, what a phoneme asks for depends on its
         * own expression alone: a run of phonemes with the same one asks for
         * the same (and give() has nothing to change) */
        if (r->track || of != x_of) {
            cli_expr_effective(&r->set, r->track, r->ticks + ph->ticks / 2,
                               of >= 0 ? &u->expr[of] : NULL, &x);
            int rc0 = give(r, &x);
            if (rc0 != CLI_EXIT_OK)
                return rc0;
            x_of = of;
        }
        remember_given(r, &x);
        r->ticks += ph->ticks;
        r->pushed++;
        int st = emolip_session_push(r->s, symbol, seconds, EMOLIP_STRESS_AUTO);
        if (st < 0) {
            const char *msg = emolip_session_last_error(r->s);
            int bad_input = st == EMOLIP_ERR_RANGE || st == EMOLIP_ERR_ARG ||
                            st == EMOLIP_ERR_LIMIT;
            return cli_error(bad_input ? CLI_EXIT_USAGE : CLI_EXIT_FAIL,
                             "%s:%d: '%s': %s", u->source, ph->line, symbol,
                             *msg ? msg : emolip_status_str(st));
        }
        warn_fallback(r, u, ph, symbol);
        sounds += strcmp(symbol, r->pause) != 0;
        int rc = drain(r);
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    warn_unknown_share(r, u, emolip_session_counter(r->s, EMOLIP_COUNT_UNKNOWN) - unknown_before,
                       sounds);
    r->utterances++;
    r->seconds += cli_utt_seconds(u);
    cli_progress(r->utterances, r->seconds);
    return CLI_EXIT_OK;
}

int cli_run_finish(cli_run *r)
{
    int st = emolip_session_finish(r->s);
    if (st < 0)
        return session_failure(r, st, "finishing the utterance");
    int rc = drain(r);
    cli_progress_end();
    return rc;
}
