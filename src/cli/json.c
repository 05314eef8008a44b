/* json.c: JSON for the whole program. The writer: strings and numbers as
 * every JSON output writes them (synth's, the rig formats', evaluate's, the
 * player's data). The reader: a small parser for the program's own JSON
 * output (render reads it back) and the JSON phoneme input (readers.c).
 * Strict JSON: UTF-8, no comments, nesting up to 64 deep; every value
 * remembers its line. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- writing ---- */

/* '<', '>' and '&' are escaped too: the text may sit in an HTML page's
 * script (the player) and stays valid JSON everywhere. The bytes escaped:
 * 1 for \" and \\, 2 for \u00XX. */
static const unsigned char json_escape[256] = {
    2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
    2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
    0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 2, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2};

char *cli_put_json_string(char *p, const char *s, size_t n)
{
    static const char hex[] = "0123456789abcdef";
    *p++ = '"';
    for (const unsigned char *c = (const unsigned char *)s, *end = c + n; c < end; c++) {
        switch (json_escape[*c]) {
        case 0: *p++ = (char)*c; break;
        case 1: *p++ = '\\'; *p++ = (char)*c; break;
        default:
            p = CLI_PUT_TEXT(p, "\\u00");
            *p++ = hex[*c >> 4];
            *p++ = hex[*c & 15];
        }
    }
    *p++ = '"';
    return p;
}

void cli_json_string(cli_buf *b, const char *s)
{
    size_t n = strlen(s);
    char *p = cli_buf_room(b, 6 * n + 2);
    cli_buf_done(b, cli_put_json_string(p, s, n));
}

/* cli_put_json_number is cli_put_fixed's code (util.c) with null for a
 * value that is not finite, in one function for the per-frame loops. */
void cli_json_number(cli_buf *b, double x, int decimals)
{
    char *p = cli_buf_room(b, CLI_NUMBER_MAX);
    cli_buf_done(b, cli_put_json_number(p, x, decimals));
}

/* ---- reading ---- */

typedef struct jparser {
    const char *start, *p, *end;
    char err[160];
    int depth;
    int line; /* of p */
} jparser;

void cli_json_free(cli_json *v)
{
    for (size_t i = 0; i < v->n; i++) {
        cli_json_free(&v->kid[i]);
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

static void jws(jparser *j)
{
    while (j->p < j->end && strchr(" \t\r\n", *j->p) && *j->p)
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

static void put_utf8(cli_buf *b, unsigned c)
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
    cli_buf_add(b, u, n);
}

static int jstring(jparser *j, char **out)
{
    cli_buf b = {0};
    j->p++; /* the quote */
    for (;;) {
        if (j->p >= j->end) {
            cli_buf_free(&b);
            return jfail(j, "unterminated string");
        }
        unsigned char c = (unsigned char)*j->p++;
        if (c == '"')
            break;
        if (c < 0x20) {
            cli_buf_free(&b);
            return jfail(j, "control character in a string");
        }
        if (c != '\\') {
            cli_buf_add(&b, &c, 1);
            continue;
        }
        if (j->p >= j->end) {
            cli_buf_free(&b);
            return jfail(j, "unterminated string");
        }
        char e = *j->p++;
        const char *simple = strchr("\"\\/bfnrt", e);
        if (simple && e) {
            static const char map[] = "\"\\/\b\f\n\r\t";
            cli_buf_add(&b, &map[simple - "\"\\/bfnrt"], 1);
            continue;
        }
        unsigned u;
        if (e != 'u' || j->end - j->p < 4 || hex4(j->p, &u) != 0) {
            cli_buf_free(&b);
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
            cli_buf_free(&b);
            return jfail(j, "NUL in a string");
        }
        put_utf8(&b, u);
    }
    cli_buf_add(&b, "", 0);
    *out = b.data ? b.data : cli_xrealloc(NULL, 1);
    if (!b.data)
        **out = '\0';
    return 0;
}

/* The digits at p, up to the end of the text (which need not end in a NUL:
 * the phoneme readers parse the bytes they were given). */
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
    if (cli_parse_number(buf, out) != 0)
        return jfail(j, "number out of range");
    return 0;
}

static cli_json *jadd(cli_json *v)
{
    if (v->n == v->cap) {
        v->cap = v->cap ? v->cap * 2 : 8;
        v->kid = cli_xrealloc(v->kid, v->cap * sizeof *v->kid);
        if (v->type == CLI_JSON_OBJ)
            v->key = cli_xrealloc(v->key, v->cap * sizeof *v->key);
    }
    cli_json *k = &v->kid[v->n];
    memset(k, 0, sizeof *k);
    if (v->key)
        v->key[v->n] = NULL;
    v->n++;
    return k;
}

static int jvalue(jparser *j, cli_json *v)
{
    jws(j);
    v->line = j->line;
    if (j->p >= j->end)
        return jfail(j, "unexpected end of the text");
    char c = *j->p;
    if (c == '{' || c == '[') {
        if (++j->depth > 64)
            return jfail(j, "nested too deeply");
        v->type = c == '{' ? CLI_JSON_OBJ : CLI_JSON_ARR;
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
            if (v->type == CLI_JSON_OBJ) {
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
            cli_json *k = jadd(v);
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
            return jfail(j, c == '{' ? "expected ',' or '}'"
                                     : "expected ',' or ']'");
        }
    }
    if (c == '"') {
        v->type = CLI_JSON_STR;
        return jstring(j, &v->str);
    }
    static const struct {
        const char *word;
        int type;
        double num;
    } words[] = {{"true", CLI_JSON_BOOL, 1}, {"false", CLI_JSON_BOOL, 0}, {"null", CLI_JSON_NULL, 0}};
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
        v->type = CLI_JSON_NUM;
        return jnumber(j, &v->num);
    }
    return jfail(j, "unexpected character");
}

int cli_json_parse(cli_json *root, const char *src, const char *text, size_t len)
{
    jparser j;
    memset(&j, 0, sizeof j);
    j.start = j.p = text;
    j.end = text + len;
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
        for (const char *q = text; q < j.p && q < j.end; q++)
            line += *q == '\n';
        cli_json_free(root);
        return cli_error(CLI_EXIT_USAGE, "%s:%d: JSON: %s", src, line, j.err);
    }
    return CLI_EXIT_OK;
}

const cli_json *cli_json_get(const cli_json *obj, const char *key)
{
    if (!obj || obj->type != CLI_JSON_OBJ)
        return NULL;
    for (size_t i = 0; i < obj->n; i++)
        if (strcmp(obj->key[i], key) == 0)
            return &obj->kid[i];
    return NULL;
}

int cli_json_whole(const cli_json *v, double lo, double hi, long long *out)
{
    if (!v || v->type != CLI_JSON_NUM || v->num != floor(v->num) || v->num < lo ||
        v->num > hi)
        return -1;
    *out = (long long)v->num;
    return 0;
}

