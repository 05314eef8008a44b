/*
 * json.c: the JSON phoneme files.
 *
 *   json     {"phonemes": [{"symbol", "duration" (s), "start"?}, ...]}, or
 *            the list alone; emolip's own JSON output reads back. The track
 *            fields emotion, intensity, tension and articulation.
 *   gentle   Gentle's alignment: {"transcript", "words": [{"alignedWord",
 *            "case", "start", "end", "phones": [{"phone", "duration"}]}]};
 *            a phone's position suffix (_B, _I, _E, _S) goes; gaps between
 *            words are silences; words Gentle could not align are counted
 *            in a warning.
 *
 * The parser: strict JSON (UTF-8, no comments, nesting up to 64 deep),
 * every value remembering its line.
 */
#include "readers.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct jparser {
    const char *p, *end;
    char err[160];
    int depth;
    int line;
    int nomem;
} jparser;

void rd_json_free(rd_json *v)
{
    for (size_t i = 0; i < v->n; i++) {
        rd_json_free(&v->kid[i]);
        if (v->key)
            free(v->key[i]);
    }
    free(v->kid);
    free(v->key);
    free(v->str);
    memset(v, 0, sizeof *v);
}

static int jfail(jparser *j, const char *msg)
{
    if (!j->err[0])
        snprintf(j->err, sizeof j->err, "%s", msg);
    return -1;
}

static int joom(jparser *j)
{
    j->nomem = 1;
    return jfail(j, "out of memory");
}

static void jws(jparser *j)
{
    while (j->p < j->end && (*j->p == ' ' || *j->p == '\t' || *j->p == '\r' || *j->p == '\n'))
        j->line += *j->p++ == '\n';
}

static int hex4(const char *p, unsigned *out)
{
    unsigned v = 0;
    for (int i = 0; i < 4; i++) {
        char c = p[i];
        v <<= 4;
        if (c >= '0' && c <= '9')
            v |= (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f')
            v |= (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F')
            v |= (unsigned)(c - 'A' + 10);
        else
            return -1;
    }
    *out = v;
    return 0;
}

static void put_utf8(rd_buf *b, unsigned c)
{
    unsigned char u[4];
    size_t n;
    if (c < 0x80) {
        u[0] = (unsigned char)c;
        n = 1;
    } else if (c < 0x800) {
        u[0] = (unsigned char)(0xc0 | c >> 6);
        u[1] = (unsigned char)(0x80 | (c & 0x3f));
        n = 2;
    } else if (c < 0x10000) {
        u[0] = (unsigned char)(0xe0 | c >> 12);
        u[1] = (unsigned char)(0x80 | ((c >> 6) & 0x3f));
        u[2] = (unsigned char)(0x80 | (c & 0x3f));
        n = 3;
    } else {
        u[0] = (unsigned char)(0xf0 | c >> 18);
        u[1] = (unsigned char)(0x80 | ((c >> 12) & 0x3f));
        u[2] = (unsigned char)(0x80 | ((c >> 6) & 0x3f));
        u[3] = (unsigned char)(0x80 | (c & 0x3f));
        n = 4;
    }
    rd_buf_add(b, u, n);
}

static int jstring(jparser *j, char **out)
{
    rd_buf b = {0};
    rd_buf_add(&b, "", 0);
    j->p++; /* the quote */
    for (;;) {
        if (j->p >= j->end) {
            rd_buf_free(&b);
            return jfail(j, "unterminated string");
        }
        unsigned char c = (unsigned char)*j->p++;
        if (c == '"')
            break;
        if (c < 0x20) {
            rd_buf_free(&b);
            return jfail(j, "control character in a string");
        }
        if (c != '\\') {
            rd_buf_add(&b, &c, 1);
            continue;
        }
        if (j->p >= j->end) {
            rd_buf_free(&b);
            return jfail(j, "unterminated string");
        }
        char e = *j->p++;
        const char *simple = e ? strchr("\"\\/bfnrt", e) : NULL;
        if (simple) {
            static const char map[] = "\"\\/\b\f\n\r\t";
            rd_buf_add(&b, &map[simple - "\"\\/bfnrt"], 1);
            continue;
        }
        unsigned u;
        if (e != 'u' || j->end - j->p < 4 || hex4(j->p, &u) != 0) {
            rd_buf_free(&b);
            return jfail(j, "bad escape in a string");
        }
        j->p += 4;
        if (u >= 0xd800 && u < 0xdc00 && j->end - j->p >= 6 && j->p[0] == '\\' &&
            j->p[1] == 'u') {
            unsigned lo;
            if (hex4(j->p + 2, &lo) == 0 && lo >= 0xdc00 && lo < 0xe000) {
                u = 0x10000 + ((u - 0xd800) << 10) + (lo - 0xdc00);
                j->p += 6;
            }
        }
        if (u == 0) {
            rd_buf_free(&b);
            return jfail(j, "NUL in a string");
        }
        put_utf8(&b, u);
    }
    if (b.failed) {
        rd_buf_free(&b);
        return joom(j);
    }
    *out = b.data;
    return 0;
}

static size_t jdigits(const jparser *j)
{
    size_t n = 0;
    while (j->p + n < j->end && j->p[n] >= '0' && j->p[n] <= '9')
        n++;
    return n;
}

static int jat(const jparser *j, char c)
{
    return j->p < j->end && *j->p == c;
}

static int jnumber(jparser *j, double *out)
{
    const char *s = j->p;
    if (jat(j, '-'))
        j->p++;
    size_t digits = jdigits(j);
    if (digits == 0 || (j->p[0] == '0' && digits > 1))
        return jfail(j, "bad number");
    j->p += digits;
    if (jat(j, '.')) {
        j->p++;
        digits = jdigits(j);
        if (!digits)
            return jfail(j, "bad number");
        j->p += digits;
    }
    if (jat(j, 'e') || jat(j, 'E')) {
        j->p++;
        if (jat(j, '+') || jat(j, '-'))
            j->p++;
        digits = jdigits(j);
        if (!digits)
            return jfail(j, "bad number");
        j->p += digits;
    }
    char buf[64];
    size_t n = (size_t)(j->p - s);
    if (n >= sizeof buf)
        return jfail(j, "number too long");
    memcpy(buf, s, n);
    buf[n] = '\0';
    if (rd_number(buf, out) != 0)
        return jfail(j, "number out of range");
    return 0;
}

static rd_json *jadd(jparser *j, rd_json *v)
{
    if (v->n == v->cap) {
        size_t cap = v->cap ? v->cap * 2 : 8;
        rd_json *kid = realloc(v->kid, cap * sizeof *kid);
        if (!kid) {
            joom(j);
            return NULL;
        }
        v->kid = kid;
        if (v->type == RD_JSON_OBJ) {
            char **key = realloc(v->key, cap * sizeof *key);
            if (!key) {
                joom(j);
                return NULL;
            }
            v->key = key;
        }
        v->cap = cap;
    }
    rd_json *k = &v->kid[v->n];
    memset(k, 0, sizeof *k);
    if (v->key)
        v->key[v->n] = NULL;
    v->n++;
    return k;
}

static int jvalue(jparser *j, rd_json *v)
{
    jws(j);
    v->line = j->line;
    if (j->p >= j->end)
        return jfail(j, "unexpected end of the text");
    char c = *j->p;
    if (c == '{' || c == '[') {
        if (++j->depth > 64)
            return jfail(j, "nested too deeply");
        v->type = c == '{' ? RD_JSON_OBJ : RD_JSON_ARR;
        j->p++;
        jws(j);
        if (j->p < j->end && *j->p == (c == '{' ? '}' : ']')) {
            j->p++;
            j->depth--;
            return 0;
        }
        for (;;) {
            jws(j);
            char *key = NULL;
            if (v->type == RD_JSON_OBJ) {
                if (j->p >= j->end || *j->p != '"')
                    return jfail(j, "expected a key");
                if (jstring(j, &key) != 0)
                    return -1;
                jws(j);
                if (j->p >= j->end || *j->p != ':') {
                    free(key);
                    return jfail(j, "expected ':'");
                }
                j->p++;
            }
            rd_json *k = jadd(j, v);
            if (!k) {
                free(key);
                return -1;
            }
            if (v->key)
                v->key[v->n - 1] = key;
            if (jvalue(j, k) != 0)
                return -1;
            jws(j);
            if (j->p >= j->end)
                return jfail(j, "unexpected end of the text");
            if (*j->p == ',') {
                j->p++;
                continue;
            }
            if (*j->p == (c == '{' ? '}' : ']')) {
                j->p++;
                j->depth--;
                return 0;
            }
            return jfail(j, c == '{' ? "expected ',' or '}'" : "expected ',' or ']'");
        }
    }
    if (c == '"') {
        v->type = RD_JSON_STR;
        return jstring(j, &v->str);
    }
    static const struct {
        const char *word;
        int type;
        double num;
    } words[] = {{"true", RD_JSON_BOOL, 1}, {"false", RD_JSON_BOOL, 0}, {"null", RD_JSON_NULL, 0}};
    for (size_t i = 0; i < 3; i++) {
        size_t n = strlen(words[i].word);
        if ((size_t)(j->end - j->p) >= n && memcmp(j->p, words[i].word, n) == 0) {
            v->type = words[i].type;
            v->num = words[i].num;
            j->p += n;
            return 0;
        }
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
        v->type = RD_JSON_NUM;
        return jnumber(j, &v->num);
    }
    return jfail(j, "unexpected character");
}

int rd_json_parse(rd *r, rd_json *root)
{
    jparser j;
    memset(&j, 0, sizeof j);
    j.p = r->p;
    j.end = r->end;
    j.line = 1;
    memset(root, 0, sizeof *root);
    int rc = jvalue(&j, root);
    if (rc == 0) {
        jws(&j);
        if (j.p < j.end)
            rc = jfail(&j, "text after the JSON value");
    }
    if (rc != 0) {
        int line = 1;
        for (const char *q = r->p; q < j.p && q < j.end; q++)
            line += *q == '\n';
        rd_json_free(root);
        if (j.nomem)
            return rd_error(r, 0, EMOLIP_ERR_NOMEM, "out of memory");
        return rd_error(r, line, EMOLIP_ERR_PARSE, "JSON: %s", j.err);
    }
    return EMOLIP_OK;
}

const rd_json *rd_json_get(const rd_json *obj, const char *key)
{
    if (!obj || obj->type != RD_JSON_OBJ)
        return NULL;
    for (size_t i = 0; i < obj->n; i++)
        if (obj->key[i] && strcmp(obj->key[i], key) == 0)
            return &obj->kid[i];
    return NULL;
}

/* ---- emolip's JSON ---- */

static int json_level(rd *r, const rd_json *v, int articulation, double *out, size_t i)
{
    const char *what = articulation ? "articulation" : "tension";
    char num[64];
    const char *text = v->type == RD_JSON_STR ? v->str : NULL;
    if (v->type == RD_JSON_NUM) {
        snprintf(num, sizeof num, "%.17g", v->num);
        text = num;
    }
    if (!text || rd_level(text, articulation, out) != 0)
        return rd_error(r, v->line, EMOLIP_ERR_PARSE, "phonemes[%zu].%s: %s", i, what,
                        articulation ? "not hypo, medium, hyper or a number from -1 to 1"
                                     : "not light, normal, strong or a number from -1 to 1");
    return EMOLIP_OK;
}

static int json_track(rd *r, const rd_json *p, size_t i)
{
    const rd_json *emo = rd_json_get(p, "emotion"), *in = rd_json_get(p, "intensity"),
                  *te = rd_json_get(p, "tension"), *ar = rd_json_get(p, "articulation");
    rd_expr x;
    rd_expr_clear(&x);
    int given = 0, rc;
    char why[256];
    if (emo && emo->type != RD_JSON_NULL) {
        if (emo->type != RD_JSON_STR || rd_expr_emotion(&x, emo->str, why, sizeof why) != 0)
            return rd_error(r, emo->line, EMOLIP_ERR_PARSE, "phonemes[%zu].emotion: %s", i,
                            emo->type != RD_JSON_STR ? "not a string" : why);
        x.line = p->line;
        given = 1;
    }
    if (in && in->type != RD_JSON_NULL) {
        if (in->type != RD_JSON_NUM || !(in->num >= 0.0 && in->num <= 1.0))
            return rd_error(r, in->line, EMOLIP_ERR_PARSE, "phonemes[%zu].intensity: not a "
                            "number from 0 to 1", i);
        if (!x.emotion[0])
            return rd_error(r, in->line, EMOLIP_ERR_PARSE, "phonemes[%zu].intensity: an "
                            "intensity needs an emotion", i);
        x.intensity = in->num;
    }
    if (te && te->type != RD_JSON_NULL) {
        if ((rc = json_level(r, te, 0, &x.tension, i)) != EMOLIP_OK)
            return rc;
        given = 1;
    }
    if (ar && ar->type != RD_JSON_NULL) {
        if ((rc = json_level(r, ar, 1, &x.articulation, i)) != EMOLIP_OK)
            return rc;
        given = 1;
    }
    if (!given)
        return EMOLIP_OK;
    if (!x.line)
        x.line = p->line;
    return rd_set_expr(r, r->out->n - 1, &x);
}

int rd_read_json(rd *r)
{
    rd_json root;
    int rc = rd_json_parse(r, &root);
    if (rc != EMOLIP_OK)
        return rc;
    const rd_json *list = root.type == RD_JSON_ARR ? &root : rd_json_get(&root, "phonemes");
    if (!list || list->type != RD_JSON_ARR) {
        rc = rd_error(r, root.line, EMOLIP_ERR_PARSE, "JSON: expected {\"phonemes\": [...]} "
                      "or a list of phonemes");
        rd_json_free(&root);
        return rc;
    }
    int64_t prev = 0;
    rd_reserve(r, 2 * list->n); /* each phoneme, and a silence before it */
    for (size_t i = 0; rc == EMOLIP_OK && i < list->n; i++) {
        const rd_json *p = &list->kid[i];
        const rd_json *sym = rd_json_get(p, "symbol"), *du = rd_json_get(p, "duration"),
                      *st = rd_json_get(p, "start");
        if (!sym || sym->type != RD_JSON_STR || !du || du->type != RD_JSON_NUM) {
            rc = rd_error(r, p->line, EMOLIP_ERR_PARSE, "phonemes[%zu]: needs \"symbol\" (a "
                          "string) and \"duration\" (seconds)", i);
            break;
        }
        int64_t ticks = rd_ticks(du->num, (double)RD_TICKS);
        if (ticks < 0) {
            rc = rd_error(r, du->line, EMOLIP_ERR_PARSE, "phonemes[%zu].duration: not a "
                          "duration in seconds", i);
            break;
        }
        if (st && st->type != RD_JSON_NULL) {
            int64_t a = st->type == RD_JSON_NUM ? rd_ticks(st->num, (double)RD_TICKS) : -1;
            if (a < 0) {
                rc = rd_error(r, st->line, EMOLIP_ERR_PARSE, "phonemes[%zu].start: not a "
                              "time in seconds", i);
                break;
            }
            if (a < prev - 1) { /* a tick of rounding is not an overlap */
                rc = rd_error(r, st->line, EMOLIP_ERR_PARSE, "phonemes[%zu] starts before "
                              "the one before it ends", i);
                break;
            }
            if (a > prev + 1) {
                if ((rc = rd_add(r, "", a - prev, p->line)) != EMOLIP_OK)
                    break;
                prev = a;
            }
        }
        if ((rc = rd_add(r, sym->str, ticks, p->line)) != EMOLIP_OK)
            break;
        prev += ticks;
        rc = json_track(r, p, i);
    }
    rd_json_free(&root);
    return rc;
}

/* ---- Gentle ---- */

/* "dh_B" -> "dh": Gentle marks a phone's place in its word. */
static void gentle_phone(const char *phone, char *out, size_t cap)
{
    size_t n = strlen(phone);
    if (n > 2 && phone[n - 2] == '_' && strchr("BIES", phone[n - 1]))
        n -= 2;
    if (n >= cap)
        n = cap - 1;
    memcpy(out, phone, n);
    out[n] = '\0';
}

int rd_read_gentle(rd *r)
{
    rd_json root;
    int rc = rd_json_parse(r, &root);
    if (rc != EMOLIP_OK)
        return rc;
    const rd_json *words = rd_json_get(&root, "words");
    if (!words || words->type != RD_JSON_ARR) {
        rc = rd_error(r, root.line, EMOLIP_ERR_PARSE, "Gentle JSON: expected {\"words\": "
                      "[...]}");
        rd_json_free(&root);
        return rc;
    }
    size_t unaligned = 0, aligned = 0;
    int first_unaligned = 0;
    for (size_t i = 0; rc == EMOLIP_OK && i < words->n; i++) {
        const rd_json *w = &words->kid[i];
        const rd_json *cs = rd_json_get(w, "case"), *st = rd_json_get(w, "start"),
                      *ph = rd_json_get(w, "phones");
        if (w->type != RD_JSON_OBJ) {
            rc = rd_error(r, w->line, EMOLIP_ERR_PARSE, "words[%zu]: not an object", i);
            break;
        }
        if ((cs && cs->type == RD_JSON_STR && strcmp(cs->str, "success") != 0) || !st ||
            st->type != RD_JSON_NUM || !ph || ph->type != RD_JSON_ARR) {
            if (!unaligned)
                first_unaligned = w->line;
            unaligned++;
            continue;
        }
        int64_t a = rd_ticks(st->num, (double)RD_TICKS);
        if (a < 0) {
            rc = rd_error(r, st->line, EMOLIP_ERR_PARSE, "words[%zu].start: not a time in "
                          "seconds", i);
            break;
        }
        int64_t prev = r->out->end;
        if (a < prev - 1) {
            rc = rd_error(r, st->line, EMOLIP_ERR_PARSE, "words[%zu] starts before the word "
                          "before it ends", i);
            break;
        }
        if (a > prev + 1 && (rc = rd_add(r, "", a - prev, w->line)) != EMOLIP_OK)
            break;
        aligned++;
        for (size_t k = 0; rc == EMOLIP_OK && k < ph->n; k++) {
            const rd_json *p = &ph->kid[k];
            const rd_json *name = rd_json_get(p, "phone"), *du = rd_json_get(p, "duration");
            if (!name || name->type != RD_JSON_STR || !du || du->type != RD_JSON_NUM) {
                rc = rd_error(r, p->line, EMOLIP_ERR_PARSE, "words[%zu].phones[%zu]: needs "
                              "\"phone\" (a string) and \"duration\" (seconds)", i, k);
                break;
            }
            int64_t ticks = rd_ticks(du->num, (double)RD_TICKS);
            if (ticks < 0) {
                rc = rd_error(r, du->line, EMOLIP_ERR_PARSE, "words[%zu].phones[%zu]."
                              "duration: not a duration in seconds", i, k);
                break;
            }
            char sym[RD_MAX_LINE];
            gentle_phone(name->str, sym, sizeof sym);
            rc = rd_add(r, sym, ticks, p->line);
        }
    }
    if (rc == EMOLIP_OK && aligned == 0)
        rc = rd_error(r, root.line, EMOLIP_ERR_PARSE, "Gentle JSON: no word was aligned (%zu "
                      "words)", words->n);
    if (rc == EMOLIP_OK && unaligned)
        rc = rd_warn(r, first_unaligned, "%zu of %zu words were not aligned (Gentle could not "
                     "find them in the audio): their phonemes are missing, a silence or a "
                     "neighbour stands for them", unaligned, words->n);
    rd_json_free(&root);
    return rc;
}
