/*
 * lines.c: the formats of one record a line.
 *
 *   segs      Festival's utt.save.segs and every xlabel file (ESPS
 *             waves+, Festival's utt.save.relation, festvox's labels, Praat's
 *             xwaves export): header lines up to a '#' line, then
 *             "END COLOUR [LABEL] [; FIELDS]", END in seconds; an empty
 *             label is a silence, fields after ';' are left alone
 *   lab       HTK / MOCHA labels "START END PHONE [...]", in seconds, or in
 *             HTK's 100 ns units (detected: all times whole numbers and the
 *             last end at least 10000); time_unit names another
 *   timit     TIMIT .phn/.wrd: "START END LABEL" in samples at 16 kHz
 *             (time_unit names another rate)
 *   mlf       HTK master label files: "#!MLF!#", then for each utterance
 *             its name in quotes, its labels (100 ns), and a line ".";
 *             the one named by the utterance option, or the first
 *   hts       HTS full-context labels "START END a^b-PHONE+c=...", the
 *             centre phone taken; state-aligned lines ("...[2]" to
 *             "...[6]") merged into their phone
 *   pho       MBROLA "PHONE DURATION_MS [POS PITCH]...", ';' comments
 *   tsv       "PHONE<TAB>DURATION_MS", '#' comments, an optional header
 *             line; the track columns emotion, intensity, tension and
 *             articulation
 *   partitur  BAS Partitur (WebMAUS .par): "SAM: rate" and the tier
 *             "MAU: BEGIN DURATION WORD PHONE" in samples
 */
#include "readers.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- Festival segments and xlabel ---- */

static int segs_data_line(const rd_tokens *t)
{
    return (t->n == 3 || t->n == 2) && rd_is_number(t->tok[0]) && rd_is_whole(t->tok[1]);
}

/* Cuts an xlabel line at its ';': what follows the label are fields. */
static void xlabel_fields(rd_tokens *t)
{
    for (int i = 1; i < t->n; i++) {
        char *semi = strchr(t->tok[i], ';');
        if (semi) {
            *semi = '\0';
            t->n = t->tok[i][0] ? i + 1 : i;
            return;
        }
    }
}

static const unsigned char *skip_blanks(const unsigned char *p, const unsigned char *end)
{
    while (p < end && (*p == ' ' || *p == '\t'))
        p++;
    return p;
}

/* The usual line of segments, read once where it stands in the text: "END
 * COLOUR PHONE" or "END COLOUR", END a plain decimal (emo_plain_decimal)
 * not before the end before, COLOUR up to 18 digits, PHONE printable ASCII
 * without ';' that fits EMOLIP_MAX_SYMBOL, the fields apart by spaces and
 * tabs and the line ended by LF, CRLF or the text. Returns 1 with the line
 * read and its phoneme added as rd_read_segs adds it, a negative status
 * from rd_add_n, or 0 for any other line, left unread: rd_read_segs reads
 * that by the general rules, which also say what is wrong with it. */
static int segs_plain_line(rd *r, int64_t *prev)
{
    const unsigned char *line = (const unsigned char *)r->p, *end = (const unsigned char *)r->end;
    const unsigned char *p = skip_blanks(line, end);
    double seconds;
    size_t k = emo_plain_decimal((const char *)p, (size_t)(end - p), &seconds);
    const unsigned char *colour = skip_blanks(p + k, end);
    if (k == 0 || colour == p + k)
        return 0; /* END is not a plain decimal followed by a blank */
    p = colour;
    while (p < end && (unsigned)(*p - '0') <= 9)
        p++;
    if (p == colour || p - colour > 18)
        return 0;
    const unsigned char *symbol = skip_blanks(p, end);
    if (symbol == p && p < end && *p != '\n' && *p != '\r')
        return 0; /* COLOUR runs into something else */
    p = symbol;
    while (p < end && (unsigned)(*p - 0x21) < 0x5e && *p != ';') /* '!' to '~' */
        p++;
    size_t n = (size_t)(p - symbol); /* 0: an empty label, a silence */
    p = skip_blanks(p, end);
    const unsigned char *next = p; /* past the line's end */
    if (p < end && *p == '\n')
        next = p + 1;
    else if (p + 1 < end && *p == '\r' && p[1] == '\n')
        next = p + 2;
    else if (p < end)
        return 0; /* a fourth field, a byte not taken above, or CR alone */
    int64_t tick = rd_ticks(seconds, (double)RD_TICKS);
    if ((size_t)(p - line) > RD_MAX_LINE || tick < *prev || n >= EMOLIP_MAX_SYMBOL)
        return 0;
    r->p = (const char *)next;
    r->line++;
    int rc = rd_add_n(r, (const char *)symbol, n, tick - *prev, r->line);
    if (rc == EMOLIP_OK)
        *prev = tick;
    return rc == EMOLIP_OK ? 1 : rc;
}

int rd_read_segs(rd *r)
{
    rd_tokens t;
    int rc, in_header = 1, first = 1, header_line = 0;
    int64_t prev = 0;
    for (;;) {
        if (!in_header && (rc = segs_plain_line(r, &prev)) != 0) {
            if (rc < 0)
                return rc;
            continue;
        }
        if ((rc = rd_next_tokens(r, 0, &t)) <= 0)
            break;
        if (in_header) {
            if (t.n == 1 && strcmp(t.tok[0], "#") == 0) {
                in_header = 0;
                continue;
            }
            /* No header at all: the file starts with its first segment. */
            xlabel_fields(&t);
            if (!(first && segs_data_line(&t))) {
                if (!header_line)
                    header_line = r->line;
                first = 0;
                continue;
            }
            in_header = 0;
        }
        first = 0;
        xlabel_fields(&t);
        if (t.n != 3 && t.n != 2)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                            "expected END_TIME COLOUR PHONE, found %d fields", t.n);
        double end;
        if (rd_number(t.tok[0], &end) != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "end time '%s' is not a number",
                            t.tok[0]);
        if (!rd_is_whole(t.tok[1]))
            return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                            "colour field '%s' is not a whole number", t.tok[1]);
        int64_t tick = rd_ticks(end, (double)RD_TICKS);
        if (tick < 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "end time '%s' is out of range",
                            t.tok[0]);
        if (tick < prev)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                            "end time %s is before the previous end time", t.tok[0]);
        /* an empty label (Praat's xwaves export) is a silence */
        if ((rc = rd_add(r, t.n == 3 ? t.tok[2] : "", tick - prev, r->line)) != EMOLIP_OK)
            return rc;
        prev = tick;
    }
    if (rc < 0)
        return rc;
    if (in_header && header_line)
        return rd_error(r, header_line, EMOLIP_ERR_PARSE,
                        "no '#' line ends the header of these segments");
    return EMOLIP_OK;
}

/* ---- HTK / MOCHA / TIMIT labels ---- */

typedef struct lab_entry {
    double start, end;
    char symbol[EMOLIP_MAX_SYMBOL];
    int line;
    int whole;
} lab_entry;

typedef struct labels {
    lab_entry *l;
    size_t n, cap;
} labels;

static int labels_add(rd *r, labels *ls, const rd_tokens *t, const char *symbol)
{
    if (strlen(symbol) >= EMOLIP_MAX_SYMBOL)
        return rd_error(r, r->line, EMOLIP_ERR_PARSE, "phoneme '%.40s...' is longer than %d "
                        "bytes", symbol, EMOLIP_MAX_SYMBOL - 1);
    if (ls->n == ls->cap) {
        size_t cap = ls->cap ? ls->cap * 2 : 64;
        lab_entry *l = realloc(ls->l, cap * sizeof *l);
        if (!l)
            return rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
        ls->l = l;
        ls->cap = cap;
    }
    lab_entry *l = &ls->l[ls->n++];
    rd_number(t->tok[0], &l->start);
    rd_number(t->tok[1], &l->end);
    strcpy(l->symbol, symbol);
    l->line = r->line;
    l->whole = rd_is_whole(t->tok[0]) && rd_is_whole(t->tok[1]);
    return EMOLIP_OK;
}

/* Whole-number times throughout and a last end of at least this many are
 * HTK's 100 ns units: 10000 units is 1 ms, while 10000 s is hours. */
#define HTK_MIN_END 10000.0

/* The ticks of a unit for labels read without a time_unit. */
static double labels_unit(rd *r, const labels *ls, int format)
{
    if (r->unit > 0)
        return r->unit;
    if (format == RD_TIMIT)
        return 1e7 / 16000.0;
    if (format == RD_MLF || format == RD_HTS)
        return 1.0;
    int whole = 1;
    for (size_t i = 0; i < ls->n; i++)
        whole = whole && ls->l[i].whole;
    return whole && ls->n && ls->l[ls->n - 1].end >= HTK_MIN_END ? 1.0 : (double)RD_TICKS;
}

static int labels_emit(rd *r, const labels *ls, double unit)
{
    int rc;
    rd_reserve(r, 2 * ls->n); /* each label, and a silence before it */
    for (size_t i = 0; i < ls->n; i++) {
        const lab_entry *l = &ls->l[i];
        int64_t a = rd_ticks(l->start, unit), b = rd_ticks(l->end, unit);
        if (a < 0 || b < 0)
            return rd_error(r, l->line, EMOLIP_ERR_PARSE, "time out of range");
        if ((rc = rd_add_span(r, l->symbol, a, b, l->line)) != EMOLIP_OK)
            return rc;
    }
    return EMOLIP_OK;
}

int rd_read_lab(rd *r, int format)
{
    rd_tokens t;
    labels ls = {0};
    int rc, status = EMOLIP_OK;
    while ((rc = rd_next_tokens(r, 0, &t)) > 0) {
        if (strcmp(t.tok[0], "#!MLF!#") == 0) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "an HTK master label file, not "
                              "one utterance's labels: read it as format \"mlf\"");
            break;
        }
        if (t.n < 3 || !rd_is_number(t.tok[0]) || !rd_is_number(t.tok[1])) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "expected START END PHONE");
            break;
        }
        if ((status = labels_add(r, &ls, &t, t.tok[2])) != EMOLIP_OK)
            break;
    }
    if (rc < 0)
        status = rc;
    if (status == EMOLIP_OK)
        status = labels_emit(r, &ls, labels_unit(r, &ls, format));
    free(ls.l);
    return status;
}

/* ---- HTS full-context labels ---- */

int rd_hts_centre(const char *label, char *out, size_t cap)
{
    const char *caret = strchr(label, '^');
    const char *from = caret ? caret + 1 : label;
    const char *minus = strchr(from, '-');
    if (!minus)
        return -1;
    const char *plus = strchr(minus + 1, '+');
    if (!plus || plus == minus + 1)
        return -1;
    /* the context goes on after the right phone: "+c=d..." or "+c/..." */
    if (!caret && !strpbrk(plus, "=/@"))
        return -1;
    size_t n = (size_t)(plus - minus - 1);
    if (n >= cap)
        return -1;
    memcpy(out, minus + 1, n);
    out[n] = '\0';
    return 0;
}

/* A state-aligned line ends in "[N]": N, or -1. */
static int hts_state(char *label)
{
    size_t n = strlen(label);
    if (n < 3 || label[n - 1] != ']')
        return -1;
    size_t k = n - 1;
    while (k > 0 && label[k - 1] >= '0' && label[k - 1] <= '9')
        k--;
    if (k == n - 1 || k == 0 || label[k - 1] != '[')
        return -1;
    int state = atoi(label + k);
    label[k - 1] = '\0';
    return state;
}

int rd_read_hts(rd *r)
{
    rd_tokens t;
    labels ls = {0};
    int rc, status = EMOLIP_OK, last_state = -1;
    char last_context[RD_MAX_LINE + 1] = "";
    while ((rc = rd_next_tokens(r, 0, &t)) > 0) {
        if (t.n == 1) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "a full-context label without "
                              "times (labels for synthesis, not aligned): nothing gives the "
                              "durations");
            break;
        }
        if (t.n < 3 || !rd_is_number(t.tok[0]) || !rd_is_number(t.tok[1])) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "expected START END "
                              "a^b-PHONE+c=... (a full-context label)");
            break;
        }
        int state = hts_state(t.tok[2]);
        char centre[EMOLIP_MAX_SYMBOL];
        if (rd_hts_centre(t.tok[2], centre, sizeof centre) != 0) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "'%.60s' is not a full-context "
                              "label (a^b-PHONE+c=...)", t.tok[2]);
            break;
        }
        /* the states of one phone: one label from the first's start */
        if (state >= 0 && last_state >= 0 && state > last_state && ls.n &&
            strcmp(last_context, t.tok[2]) == 0) {
            double end;
            rd_number(t.tok[1], &end);
            ls.l[ls.n - 1].end = end;
            ls.l[ls.n - 1].whole = ls.l[ls.n - 1].whole && rd_is_whole(t.tok[1]);
            last_state = state;
            continue;
        }
        if ((status = labels_add(r, &ls, &t, centre)) != EMOLIP_OK)
            break;
        last_state = state;
        snprintf(last_context, sizeof last_context, "%s", t.tok[2]);
    }
    if (rc < 0)
        status = rc;
    if (status == EMOLIP_OK)
        status = labels_emit(r, &ls, labels_unit(r, &ls, RD_HTS));
    free(ls.l);
    return status;
}

/* ---- HTK master label files ---- */

/* "*\/dir/sa1.lab" -> "sa1" */
static void mlf_name(const char *pattern, char *out, size_t cap)
{
    const char *s = pattern;
    size_t n = strlen(s);
    if (n && *s == '"') {
        s++;
        n--;
    }
    if (n && s[n - 1] == '"')
        n--;
    const char *base = s;
    for (size_t i = 0; i < n; i++)
        if (s[i] == '/' || s[i] == '\\')
            base = s + i + 1;
    size_t m = (size_t)(s + n - base);
    const char *dot = NULL;
    for (size_t i = 0; i < m; i++)
        if (base[i] == '.')
            dot = base + i;
    if (dot)
        m = (size_t)(dot - base);
    if (m >= cap)
        m = cap - 1;
    memcpy(out, base, m);
    out[m] = '\0';
}

int rd_read_mlf(rd *r)
{
    rd_tokens t;
    labels ls = {0};
    rd_buf names = {0};
    int rc, status = EMOLIP_OK, in_utt = 0, taking = 0, taken = 0, header = 0;
    size_t count = 0;
    char first[256] = "", name[256];
    while ((rc = rd_next_tokens(r, 0, &t)) > 0) {
        if (!header) {
            if (strcmp(t.tok[0], "#!MLF!#") != 0) {
                status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "an HTK master label file "
                                  "starts with #!MLF!#");
                break;
            }
            header = 1;
            continue;
        }
        if (!in_utt) {
            if (t.tok[0][0] != '"') {
                status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "expected an utterance's "
                                  "name in quotes (\"*/NAME.lab\")");
                break;
            }
            if (t.n > 1 && (strcmp(t.tok[1], "->") == 0 || strcmp(t.tok[1], "=>") == 0)) {
                status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "labels kept in other files "
                                  "(%s): read those files", t.tok[1]);
                break;
            }
            mlf_name(t.tok[0], name, sizeof name);
            if (!count)
                snprintf(first, sizeof first, "%s", name);
            if (count < 12) {
                if (count)
                    rd_buf_add(&names, ", ", 2);
                rd_buf_add(&names, name, strlen(name));
            }
            count++;
            taking = !taken && (r->utterance ? strcmp(name, r->utterance) == 0 ||
                                                   strcmp(t.tok[0], r->utterance) == 0
                                             : count == 1);
            if (taking)
                snprintf(r->out->tier, sizeof r->out->tier, "%s", name);
            in_utt = 1;
            continue;
        }
        if (t.n == 1 && strcmp(t.tok[0], ".") == 0) {
            in_utt = 0;
            taken = taken || taking;
            taking = 0;
            continue;
        }
        if (!taking)
            continue;
        if (t.n == 1 || !rd_is_number(t.tok[0])) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "labels without times (a "
                              "transcription, not an alignment): nothing gives the durations");
            break;
        }
        if (t.n < 3 || !rd_is_number(t.tok[1])) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "expected START END PHONE");
            break;
        }
        if ((status = labels_add(r, &ls, &t, t.tok[2])) != EMOLIP_OK)
            break;
    }
    if (rc < 0)
        status = rc;
    if (status == EMOLIP_OK && !header)
        status = rd_error(r, 0, EMOLIP_ERR_PARSE, "empty: no phonemes");
    if (status == EMOLIP_OK && count == 0)
        status = rd_error(r, 1, EMOLIP_ERR_PARSE, "the master label file holds no utterance");
    if (status == EMOLIP_OK && !taken && !taking)
        status = rd_error(r, 0, EMOLIP_ERR_NOT_FOUND, "no utterance named '%s' (utterances: "
                          "%s%s)", r->utterance ? r->utterance : "", names.data ? names.data : "",
                          count > 12 ? ", ..." : "");
    if (status == EMOLIP_OK && !r->utterance && count > 1)
        status = rd_warn(r, 0, "%zu utterances: the first, '%s', is read (utterances: %s%s); "
                         "name another with the utterance option", count, first,
                         names.data ? names.data : "", count > 12 ? ", ..." : "");
    if (status == EMOLIP_OK)
        status = labels_emit(r, &ls, labels_unit(r, &ls, RD_MLF));
    free(ls.l);
    rd_buf_free(&names);
    return status;
}

/* ---- MBROLA .pho ---- */

int rd_read_pho(rd *r)
{
    rd_tokens t;
    int rc;
    while ((rc = rd_next_tokens(r, ';', &t)) > 0) {
        /* A '#' alone flushes MBROLA's output: no phoneme. */
        if (t.n == 1 && strcmp(t.tok[0], "#") == 0)
            continue;
        if (t.n < 2)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                            "expected PHONE DURATION_MS [POSITION PITCH]...");
        double ms;
        if (rd_number(t.tok[1], &ms) != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "duration '%s' is not a number",
                            t.tok[1]);
        if (ms < 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "negative duration %s ms", t.tok[1]);
        if ((t.n - 2) % 2 != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                            "pitch points come in pairs (POSITION PITCH)");
        for (int i = 2; i < t.n; i += 2) {
            double pos, hz;
            if (rd_number(t.tok[i], &pos) != 0 || pos < 0 || pos > 100)
                return rd_error(r, r->line, EMOLIP_ERR_PARSE, "pitch position '%s' is not a "
                                "percentage (0 to 100)", t.tok[i]);
            if (rd_number(t.tok[i + 1], &hz) != 0 || hz <= 0)
                return rd_error(r, r->line, EMOLIP_ERR_PARSE,
                                "pitch '%s' is not a positive frequency", t.tok[i + 1]);
        }
        int64_t ticks = rd_ticks(ms, (double)RD_TICKS / 1000.0);
        if (ticks < 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "duration %s ms is out of range",
                            t.tok[1]);
        if ((rc = rd_add(r, t.tok[0], ticks, r->line)) != EMOLIP_OK)
            return rc;
    }
    return rc < 0 ? rc : EMOLIP_OK;
}

/* ---- TSV ---- */

static int same(const char *a, const char *b)
{
    while (*a && *b && (*a | 0x20) == (*b | 0x20))
        a++, b++;
    return *a == '\0' && *b == '\0';
}

static int tsv_header(const rd_tokens *t)
{
    static const char *const names[] = {"phone", "phoneme", "symbol", "label", "segment"};
    if (t->n < 2 || rd_is_number(t->tok[1]))
        return 0;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (same(t->tok[0], names[i]))
            return 1;
    return 0;
}

enum { TSV_EMOTION, TSV_INTENSITY, TSV_TENSION, TSV_ARTICULATION, TSV_NCOLS };
static const char *const tsv_cols[TSV_NCOLS] = {"emotion", "intensity", "tension",
                                                "articulation"};

static int tsv_columns(rd *r, const rd_tokens *t, int col[TSV_NCOLS])
{
    for (int c = 0; c < TSV_NCOLS; c++)
        col[c] = -1;
    for (int i = 2; i < t->n; i++) {
        int c = 0;
        while (c < TSV_NCOLS && !same(t->tok[i], tsv_cols[c]))
            c++;
        if (c == TSV_NCOLS)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "unknown column '%s' (after the "
                            "phone and its duration: emotion, intensity, tension, "
                            "articulation)", t->tok[i]);
        if (col[c] >= 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "column '%s' given twice",
                            t->tok[i]);
        col[c] = i;
    }
    return EMOLIP_OK;
}

static int tsv_cells(rd *r, const rd_tokens *t, const int col[TSV_NCOLS])
{
    rd_expr x;
    rd_expr_clear(&x);
    int given = 0;
    for (int c = 0; c < TSV_NCOLS; c++) {
        int i = col[c];
        if (i < 0 || i >= t->n || strcmp(t->tok[i], "-") == 0)
            continue;
        const char *v = t->tok[i];
        char why[256];
        given = 1;
        if (c == TSV_EMOTION) {
            if (rd_expr_emotion(&x, v, why, sizeof why) != 0)
                return rd_error(r, r->line, EMOLIP_ERR_PARSE, "%s", why);
            x.line = r->line;
        }
        if (c == TSV_INTENSITY && rd_share(v, &x.intensity) != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "intensity '%s' is not from 0 to 1 "
                            "(or 0%% to 100%%)", v);
        if (c == TSV_TENSION && rd_level(v, 0, &x.tension) != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "tension '%s' is not light, normal, "
                            "strong or a number from -1 to 1", v);
        if (c == TSV_ARTICULATION && rd_level(v, 1, &x.articulation) != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "articulation '%s' is not hypo, "
                            "medium, hyper or a number from -1 to 1", v);
    }
    if (!given)
        return EMOLIP_OK;
    if (!x.emotion[0] && col[TSV_INTENSITY] >= 0 && col[TSV_INTENSITY] < t->n &&
        strcmp(t->tok[col[TSV_INTENSITY]], "-") != 0)
        return rd_error(r, r->line, EMOLIP_ERR_PARSE, "an intensity needs an emotion");
    return rd_set_expr(r, r->out->n - 1, &x);
}

int rd_read_tsv(rd *r)
{
    rd_tokens t;
    int rc, seen_data = 0, ncols = 4;
    int col[TSV_NCOLS] = {2, 3, -1, -1}; /* without a header: emotion, intensity */
    while ((rc = rd_next_tokens(r, 0, &t)) > 0) {
        /* '#' starts a comment, except for the pause phoneme "#\t300". */
        if (t.tok[0][0] == '#' &&
            !(t.n >= 2 && strcmp(t.tok[0], "#") == 0 && rd_is_number(t.tok[1])))
            continue;
        if (!seen_data && tsv_header(&t)) {
            seen_data = 1;
            if ((rc = tsv_columns(r, &t, col)) != EMOLIP_OK)
                return rc;
            ncols = t.n;
            continue;
        }
        seen_data = 1;
        if (t.n < 2 || t.n > ncols)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, ncols == 4
                                ? "expected PHONE<TAB>DURATION_MS (and perhaps EMOTION, "
                                  "INTENSITY), found %d fields"
                                : "expected PHONE<TAB>DURATION_MS and the columns of the "
                                  "header, found %d fields",
                            t.n);
        double ms;
        if (rd_number(t.tok[1], &ms) != 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "duration '%s' is not a number",
                            t.tok[1]);
        if (ms < 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "negative duration %s ms", t.tok[1]);
        int64_t ticks = rd_ticks(ms, (double)RD_TICKS / 1000.0);
        if (ticks < 0)
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "duration %s ms is out of range",
                            t.tok[1]);
        if ((rc = rd_add(r, t.tok[0], ticks, r->line)) != EMOLIP_OK)
            return rc;
        if ((rc = tsv_cells(r, &t, col)) != EMOLIP_OK)
            return rc;
    }
    return rc < 0 ? rc : EMOLIP_OK;
}

/* ---- BAS Partitur ---- */

/* MAUS marks pauses <p:> (and <p> in older files): a silence. */
static const char *partitur_symbol(const char *label)
{
    return strcmp(label, "<p:>") == 0 || strcmp(label, "<p>") == 0 ? "" : label;
}

int rd_read_partitur(rd *r)
{
    rd_tokens t;
    labels ls = {0};
    rd_buf keys = {0};
    int rc, status = EMOLIP_OK;
    double rate = 0;
    /* the tier: the one asked for, else MAU, else the manual PHO, else SAP */
    static const char *const segment_tiers[] = {"MAU", "PHO", "SAP"};
    const char *want = r->tier;
    int found = 0;
    /* two passes: the tiers there are, then the one taken */
    const char *p0 = r->p;
    int line0 = r->line;
    while ((rc = rd_next_tokens(r, 0, &t)) > 0) {
        size_t n = strlen(t.tok[0]);
        if (n < 2 || t.tok[0][n - 1] != ':')
            continue;
        t.tok[0][n - 1] = '\0';
        if (strcmp(t.tok[0], "SAM") == 0 && t.n >= 2 &&
            (rd_number(t.tok[1], &rate) != 0 || !(rate >= 1 && rate <= 1e7))) {
            rd_buf_free(&keys);
            return rd_error(r, r->line, EMOLIP_ERR_PARSE, "SAM: '%s' is not a sample rate",
                            t.tok[1]);
        }
        char mark[16];
        snprintf(mark, sizeof mark, " %s ", t.tok[0]);
        if (!keys.data || !strstr(keys.data, mark))
            rd_buf_add(&keys, mark + (keys.len ? 1 : 0), strlen(mark) - (keys.len ? 1 : 0));
    }
    if (rc < 0) {
        rd_buf_free(&keys);
        return rc;
    }
    if (!want)
        for (size_t k = 0; k < 3 && !want; k++) {
            char mark[16];
            snprintf(mark, sizeof mark, " %s ", segment_tiers[k]);
            if (keys.data && strstr(keys.data, mark))
                want = segment_tiers[k];
        }
    char want_mark[16] = "";
    if (want)
        snprintf(want_mark, sizeof want_mark, " %s ", want);
    if (!want || strlen(want) > 8 || !keys.data || !strstr(keys.data, want_mark)) {
        char list[512];
        snprintf(list, sizeof list, "%s", keys.data ? keys.data + 1 : "");
        for (char *c = list; *c; c++)
            if (*c == ' ' && c[1] && c[1] != ' ')
                *c = ',';
        size_t n = strlen(list);
        while (n && list[n - 1] == ' ')
            list[--n] = '\0';
        rd_buf_free(&keys);
        if (!n)
            return rd_error(r, 0, EMOLIP_ERR_PARSE, "no tiers (KEY: lines): not a BAS "
                            "Partitur file");
        if (r->tier)
            return rd_error(r, 0, EMOLIP_ERR_NOT_FOUND, "no tier named '%s' (tiers: %s)",
                            r->tier, list);
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "no tier of segments with times (MAU, PHO "
                        "or SAP; tiers: %s)", list);
    }
    rd_buf_free(&keys);
    if (!(rate > 0) && !(r->unit > 0))
        return rd_error(r, 0, EMOLIP_ERR_PARSE, "no SAM: line gives the sample rate of the "
                        "times");
    snprintf(r->out->tier, sizeof r->out->tier, "%s", want);
    r->p = p0;
    r->line = line0;
    while ((rc = rd_next_tokens(r, 0, &t)) > 0) {
        size_t n = strlen(t.tok[0]);
        if (n < 2 || t.tok[0][n - 1] != ':' || strncmp(t.tok[0], want, n - 1) != 0 ||
            want[n - 1] != '\0')
            continue;
        found = 1;
        if (t.n != 5 || !rd_is_whole(t.tok[1]) || !rd_is_whole(t.tok[2]) ||
            !rd_is_whole(t.tok[3])) {
            status = rd_error(r, r->line, EMOLIP_ERR_PARSE, "expected %s: BEGIN DURATION "
                              "WORD PHONE (samples)", want);
            break;
        }
        /* DURATION counts the samples after BEGIN: the segment ends at
         * BEGIN + DURATION + 1 */
        double begin, dur;
        rd_number(t.tok[1], &begin);
        rd_number(t.tok[2], &dur);
        char end[64];
        snprintf(end, sizeof end, "%.0f", begin + dur + 1);
        rd_tokens span;
        span.n = 2;
        span.tok[0] = t.tok[1];
        span.tok[1] = end;
        if ((status = labels_add(r, &ls, &span, partitur_symbol(t.tok[4]))) != EMOLIP_OK)
            break;
    }
    if (rc < 0)
        status = rc;
    if (status == EMOLIP_OK && !found)
        status = rd_error(r, 0, EMOLIP_ERR_PARSE, "the tier %s holds no segments", want);
    if (status == EMOLIP_OK)
        status = labels_emit(r, &ls, r->unit > 0 ? r->unit : 1e7 / rate);
    free(ls.l);
    return status;
}
