/* rigout.c: the output formats written through a rig (--rig, data/rigs/).
 * The frames go through emolip_rig_apply_n (weights) or an emolip_cues
 * tracker (mouth cues) of the library; this file only writes text:
 *
 *   weights-csv   time, then one column per control, one row per frame
 *   weights-json  the controls' names once, then a weight list per frame
 *   livelink-csv  Unreal Live Link Face's CSV: Timecode, BlendShapeCount,
 *                 the 52 ARKit shapes in its column order (matched to the
 *                 rig's controls by name, any letter case), the head and eye
 *                 rotations (0)
 *   rhubarb-tsv   Rhubarb Lip Sync's TSV export: "start<TAB>shape" a cue,
 *                 and a last line at the end with the rest shape
 *   rhubarb-json  Rhubarb's JSON export: metadata (soundFile, duration) and
 *                 mouthCues (start, end, value); written at the end, as the
 *                 duration comes first
 *   events-json   (time, id) events: each cue's start, its id and name
 *
 * Weights and events stream as the frames come; a failed run leaves no
 * file (output.c removes it). */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "numbers.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct cli_rigout {
    emolip_rig *rig;
    emolip_cues *cues;
    int ncontrols;
    double *w;
    size_t wcap;
    int fps;
    int live[52];        /* livelink-csv: control of each ARKit column, -1 */
    int pending;         /* rhubarb: a cue waits for the next one's start */
    emolip_cue held;
    int64_t ncues;
    double end;          /* end of the last cue */
    cli_buf cue_json;    /* rhubarb-json: the cues, until the end */
    cli_buf text;        /* every batch of frames or cues is written here */
    size_t row_max;      /* the longest text a frame can make */
};

int cli_out_is_rig(int format)
{
    return format >= CLI_OUT_WEIGHTS_CSV && format <= CLI_OUT_EVENTS;
}

static int is_cues(int format)
{
    return format == CLI_OUT_RHUBARB_TSV || format == CLI_OUT_RHUBARB_JSON ||
           format == CLI_OUT_EVENTS;
}

static const char *format_name(int format)
{
    switch (format) {
    case CLI_OUT_WEIGHTS_CSV: return "weights-csv";
    case CLI_OUT_WEIGHTS_JSON: return "weights-json";
    case CLI_OUT_LIVELINK: return "livelink-csv";
    case CLI_OUT_RHUBARB_TSV: return "rhubarb-tsv";
    case CLI_OUT_RHUBARB_JSON: return "rhubarb-json";
    default: return "events-json";
    }
}

int cli_rig_open(emolip_rig **out, const char *spec, const char *option)
{
    *out = NULL;
    char path[1024], err[1024];
    int rc = cli_find_rig(path, sizeof path, spec);
    if (rc != CLI_EXIT_OK)
        return rc;
    int st = emolip_rig_load(out, path, err, sizeof err);
    if (st != EMOLIP_OK)
        return cli_error(st == EMOLIP_ERR_NOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE,
                         "%s: %s", option, err);
    return CLI_EXIT_OK;
}

/* ---- Live Link Face ---- */

/* Live Link Face's CSV columns after Timecode and BlendShapeCount: ARKit's
 * shapes in its order (the jaw and mouth pairs Right before Left), then the
 * head and eye rotations. */
static const char *const live_shapes[52] = {
    "EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft",
    "EyeLookUpLeft", "EyeSquintLeft", "EyeWideLeft", "EyeBlinkRight",
    "EyeLookDownRight", "EyeLookInRight", "EyeLookOutRight", "EyeLookUpRight",
    "EyeSquintRight", "EyeWideRight", "JawForward", "JawRight", "JawLeft", "JawOpen",
    "MouthClose", "MouthFunnel", "MouthPucker", "MouthRight", "MouthLeft",
    "MouthSmileLeft", "MouthSmileRight", "MouthFrownLeft", "MouthFrownRight",
    "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft", "MouthStretchRight",
    "MouthRollLower", "MouthRollUpper", "MouthShrugLower", "MouthShrugUpper",
    "MouthPressLeft", "MouthPressRight", "MouthLowerDownLeft", "MouthLowerDownRight",
    "MouthUpperUpLeft", "MouthUpperUpRight", "BrowDownLeft", "BrowDownRight",
    "BrowInnerUp", "BrowOuterUpLeft", "BrowOuterUpRight", "CheekPuff",
    "CheekSquintLeft", "CheekSquintRight", "NoseSneerLeft", "NoseSneerRight",
    "TongueOut"};
static const char *const live_rotations[9] = {
    "HeadYaw",     "HeadPitch",    "HeadRoll",      "LeftEyeYaw", "LeftEyePitch",
    "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};

/* A part of a timecode as "%02lld" writes it: two digits at least. */
static char *put_2digits(char *p, long long v)
{
    if (v >= 0 && v < 100) {
        *p++ = (char)('0' + (int)(v / 10));
        *p++ = (char)('0' + (int)(v % 10));
        return p;
    }
    return cli_put_int(p, v);
}

/* The Live Link timecode of frame i at fps: HH:MM:SS:FF.fff, FF the frame
 * within its second and .fff the sub-frame (0: frames fall on frames). At
 * most 4 CLI_INT_MAX + 8 bytes. */
static char *put_timecode(char *p, int64_t i, int fps)
{
    int64_t s = i / fps, ff = i % fps;
    p = put_2digits(p, (long long)(s / 3600));
    *p++ = ':';
    p = put_2digits(p, (long long)(s / 60 % 60));
    *p++ = ':';
    p = put_2digits(p, (long long)(s % 60));
    *p++ = ':';
    p = put_2digits(p, (long long)ff);
    return CLI_PUT_TEXT(p, ".000");
}

/* ---- open, begin ---- */

int cli_rigout_open(cli_output *out)
{
    const cli_opts *o = out->o;
    struct cli_rigout *r = calloc(1, sizeof *r);
    if (!r)
        return cli_error(CLI_EXIT_FAIL, "out of memory");
    out->rig = r;
    const char *spec = o->rig ? o->rig : o->format_rig;
    if (!spec)
        spec = out->format == CLI_OUT_RHUBARB_TSV || out->format == CLI_OUT_RHUBARB_JSON
                   ? "rhubarb"
               : out->format == CLI_OUT_EVENTS ? "azure"
                                               : "arkit";
    int rc = cli_rig_open(&r->rig, spec, "--rig");
    if (rc != CLI_EXIT_OK)
        return rc;
    int kind = emolip_rig_kind(r->rig);
    /* --rig without --format: a discrete rig writes its cues as events */
    if (o->format == CLI_OUT_AUTO && out->format == CLI_OUT_WEIGHTS_JSON &&
        kind == EMOLIP_RIG_DISCRETE)
        out->format = CLI_OUT_EVENTS;
    if (is_cues(out->format) && kind != EMOLIP_RIG_DISCRETE)
        return cli_error(CLI_EXIT_USAGE, "--format %s writes mouth cues: it needs a "
                         "discrete rig, and '%s' is continuous (try --rig rhubarb, "
                         "azure or mpeg4)",
                         format_name(out->format), emolip_rig_name(r->rig));
    r->ncontrols = emolip_rig_control_count(r->rig);
    r->fps = o->fps;
    /* a number and a separator for the time and each control (and Live
     * Link's 52 columns), the index, the phoneme, the timecode, the rest */
    r->row_max = (size_t)(r->ncontrols + 52 + 1) * (CLI_NUMBER_MAX + 2) + 6 * CLI_INT_MAX + 128;
    if (out->format == CLI_OUT_LIVELINK) {
        int found = 0;
        for (int k = 0; k < 52; k++) {
            r->live[k] = -1;
            for (int c = 0; c < r->ncontrols; c++)
                if (cli_strcasecmp(emolip_rig_control_name(r->rig, c),
                                   live_shapes[k]) == 0)
                    r->live[k] = c;
            found += r->live[k] >= 0;
        }
        if (!found)
            return cli_error(CLI_EXIT_USAGE, "--format livelink-csv: the rig '%s' has "
                             "none of ARKit's 52 names (try --rig arkit)",
                             emolip_rig_name(r->rig));
    }
    if (is_cues(out->format)) {
        int st = emolip_cues_new(&r->cues, r->rig);
        if (st != EMOLIP_OK)
            return cli_error(CLI_EXIT_FAIL, "cue tracker: %s", emolip_status_str(st));
    }
    return CLI_EXIT_OK;
}

static int put_buf(cli_output *out, cli_buf *b)
{
    int rc = b->data ? cli_output_put(out, out->out, b->data, b->len) : CLI_EXIT_OK;
    b->len = 0;
    return rc;
}

static void json_header(cli_buf *b, const cli_output *out, const char *kind)
{
    const emolip_rig *rig = out->rig->rig;
    cli_buf_printf(b, "{\n\"generator\": \"emolip %s\",\n\"format\": \"%s\",\n\"rig\": ",
                   emolip_version_string(), kind);
    cli_json_string(b, emolip_rig_name(rig));
    cli_buf_puts(b, ",\n\"title\": ");
    cli_json_string(b, emolip_rig_title(rig));
    cli_buf_printf(b, ",\n\"fps\": %d,\n\"emotion\": ", out->o->fps);
    cli_json_string(b, out->emotion ? out->emotion : "neutral");
}

int cli_rigout_begin(cli_output *out)
{
    struct cli_rigout *r = out->rig;
    cli_buf b = {0};
    switch (out->format) {
    case CLI_OUT_WEIGHTS_CSV:
        cli_buf_puts(&b, "time");
        for (int c = 0; c < r->ncontrols; c++)
            cli_buf_printf(&b, ",%s", emolip_rig_control_name(r->rig, c));
        cli_buf_puts(&b, "\n");
        break;
    case CLI_OUT_WEIGHTS_JSON:
        json_header(&b, out, "weights");
        cli_buf_printf(&b, ",\n\"kind\": \"%s\",\n\"controls\": [",
                       emolip_rig_kind(r->rig) == EMOLIP_RIG_DISCRETE ? "discrete"
                                                                     : "continuous");
        for (int c = 0; c < r->ncontrols; c++) {
            cli_buf_puts(&b, c ? ", " : "");
            cli_json_string(&b, emolip_rig_control_name(r->rig, c));
        }
        cli_buf_puts(&b, "],\n\"frames\": [");
        break;
    case CLI_OUT_LIVELINK:
        cli_buf_puts(&b, "Timecode,BlendShapeCount");
        for (int k = 0; k < 52; k++)
            cli_buf_printf(&b, ",%s", live_shapes[k]);
        for (int k = 0; k < 9; k++)
            cli_buf_printf(&b, ",%s", live_rotations[k]);
        cli_buf_puts(&b, "\n");
        break;
    case CLI_OUT_EVENTS:
        json_header(&b, out, "events");
        cli_buf_puts(&b, ",\n\"shapes\": [");
        for (int c = 0; c < r->ncontrols; c++) {
            cli_buf_printf(&b, "%s{\"id\": %d, \"name\": ", c ? ", " : "",
                           emolip_rig_control_id(r->rig, c));
            cli_json_string(&b, emolip_rig_control_name(r->rig, c));
            cli_buf_puts(&b, "}");
        }
        cli_buf_puts(&b, "],\n\"events\": [");
        break;
    default: /* Rhubarb: nothing before the first cue */
        break;
    }
    int rc = put_buf(out, &b);
    cli_buf_free(&b);
    return rc;
}

/* ---- cues ---- */

/* Rhubarb's times: centiseconds, truncated as Rhubarb truncates them. */
static char *put_centi(char *p, double t)
{
    return cli_put_fixed(p, floor(t * 100.0 + 1e-6) / 100.0, 2);
}

static const char *centi(char *buf, double t)
{
    *put_centi(buf, t) = '\0';
    return buf;
}

/* Writes the held Rhubarb cue, ending at end. */
static void rhubarb_cue(cli_output *out, cli_buf *b, double end)
{
    struct cli_rigout *r = out->rig;
    const char *name = emolip_rig_control_name(r->rig, r->held.shape);
    size_t n = strlen(name);
    if (out->format == CLI_OUT_RHUBARB_TSV) {
        char *p = cli_buf_room(b, CLI_NUMBER_MAX + n + 2);
        p = put_centi(p, r->held.start);
        *p++ = '\t';
        p = cli_put_bytes(p, name, n);
        *p++ = '\n';
        cli_buf_done(b, p);
        return;
    }
    char *p = cli_buf_room(&r->cue_json, 64 + 2 * CLI_NUMBER_MAX + 6 * n);
    p = r->ncues ? CLI_PUT_TEXT(p, ",\n    { \"start\": ") : CLI_PUT_TEXT(p, "    { \"start\": ");
    p = put_centi(p, r->held.start);
    p = CLI_PUT_TEXT(p, ", \"end\": ");
    p = put_centi(p, end);
    p = CLI_PUT_TEXT(p, ", \"value\": ");
    p = cli_put_json_string(p, name, n);
    cli_buf_done(&r->cue_json, CLI_PUT_TEXT(p, " }"));
    r->ncues++;
}

/* One cue from the tracker into b. Rhubarb's cues wait for the next one:
 * a cue whose start truncates to the next one's (above 100 fps) is left
 * out, so that times in the file always increase. */
static void take_cue(cli_output *out, cli_buf *b, const emolip_cue *cue)
{
    struct cli_rigout *r = out->rig;
    r->end = cue->end;
    if (out->format == CLI_OUT_EVENTS) {
        const char *name = emolip_rig_control_name(r->rig, cue->shape);
        size_t n = strlen(name);
        char *p = cli_buf_room(b, 96 + 2 * CLI_NUMBER_MAX + 2 * CLI_INT_MAX + 6 * n);
        p = r->ncues ? CLI_PUT_TEXT(p, ",\n{\"time\": ") : CLI_PUT_TEXT(p, "\n{\"time\": ");
        p = cli_put_fixed(p, cue->start, 4);
        p = CLI_PUT_TEXT(p, ", \"audioOffset\": ");
        p = cli_put_int(p, llround(cue->start * CLI_TICKS_PER_SECOND));
        p = CLI_PUT_TEXT(p, ", \"id\": ");
        p = cli_put_int(p, cue->id);
        p = CLI_PUT_TEXT(p, ", \"name\": ");
        p = cli_put_json_string(p, name, n);
        p = CLI_PUT_TEXT(p, ", \"duration\": ");
        p = cli_put_fixed(p, cue->end - cue->start, 4);
        cli_buf_done(b, CLI_PUT_TEXT(p, "}"));
        r->ncues++;
        return;
    }
    if (r->pending) {
        char a[CLI_NUMBER_MAX], n[CLI_NUMBER_MAX];
        centi(a, r->held.start);
        centi(n, cue->start);
        if (strcmp(a, n) != 0)
            rhubarb_cue(out, b, cue->start);
    }
    r->held = *cue;
    r->pending = 1;
}

static int drain_cues(cli_output *out)
{
    struct cli_rigout *r = out->rig;
    emolip_cue cue;
    int st;
    while ((st = emolip_cues_pull(r->cues, &cue)) == EMOLIP_OK)
        take_cue(out, &r->text, &cue);
    if (st < 0) {
        r->text.len = 0;
        return cli_error(CLI_EXIT_FAIL, "cues: %s", emolip_status_str(st));
    }
    return put_buf(out, &r->text);
}

/* ---- frames ---- */

int cli_rigout_frames(cli_output *out, const emolip_frame *f, size_t n)
{
    struct cli_rigout *r = out->rig;
    out->nframes += (int64_t)n;
    if (r->cues) {
        int st = emolip_cues_push(r->cues, f, n);
        if (st != EMOLIP_OK)
            return cli_error(CLI_EXIT_FAIL, "cues: %s", emolip_status_str(st));
        return drain_cues(out);
    }
    size_t need = n * (size_t)r->ncontrols;
    if (need > r->wcap) {
        r->wcap = need;
        r->w = cli_xrealloc(r->w, need * sizeof *r->w);
    }
    int st = emolip_rig_apply_n(r->rig, f, n, r->w, r->wcap);
    if (st != EMOLIP_OK)
        return cli_error(CLI_EXIT_FAIL, "rig: %s", emolip_status_str(st));
    cli_buf *b = &r->text;
    for (size_t i = 0; i < n; i++) {
        const double *w = r->w + i * (size_t)r->ncontrols;
        char *p = cli_buf_room(b, r->row_max);
        if (out->format == CLI_OUT_WEIGHTS_CSV) {
            p = CLI_PUT_FIXED(p, f[i].time, 4);
            for (int c = 0; c < r->ncontrols; c++) {
                *p++ = ',';
                p = CLI_PUT_FIXED(p, w[c], 4);
            }
            *p++ = '\n';
        } else if (out->format == CLI_OUT_WEIGHTS_JSON) {
            p = f[i].index ? CLI_PUT_TEXT(p, ",\n{\"index\": ")
                           : CLI_PUT_TEXT(p, "\n{\"index\": ");
            p = cli_put_int(p, f[i].index);
            p = CLI_PUT_TEXT(p, ", \"time\": ");
            p = CLI_PUT_FIXED(p, f[i].time, 6);
            p = CLI_PUT_TEXT(p, ", \"phoneme\": ");
            p = cli_put_int(p, f[i].phoneme);
            p = CLI_PUT_TEXT(p, ", \"weights\": [");
            for (int c = 0; c < r->ncontrols; c++) {
                if (c)
                    p = CLI_PUT_TEXT(p, ", ");
                p = CLI_PUT_FIXED(p, w[c], 4);
            }
            p = CLI_PUT_TEXT(p, "]}");
        } else { /* Live Link Face */
            p = put_timecode(p, f[i].index, r->fps);
            p = CLI_PUT_TEXT(p, ",61");
            for (int k = 0; k < 52; k++) {
                *p++ = ',';
                p = CLI_PUT_FIXED(p, r->live[k] >= 0 ? w[r->live[k]] : 0.0, 6);
            }
            p = CLI_PUT_TEXT(p, ",0,0,0,0,0,0,0,0,0\n");
        }
        cli_buf_done(b, p);
    }
    return put_buf(out, b);
}

/* ---- close ---- */

static int finish(cli_output *out)
{
    struct cli_rigout *r = out->rig;
    char t[CLI_NUMBER_MAX];
    if (r->cues) {
        int st = emolip_cues_finish(r->cues);
        int rc = st == EMOLIP_OK ? drain_cues(out)
                                 : cli_error(CLI_EXIT_FAIL, "cues: %s",
                                             emolip_status_str(st));
        if (rc != CLI_EXIT_OK)
            return rc;
    }
    cli_buf b = {0};
    switch (out->format) {
    case CLI_OUT_WEIGHTS_JSON:
        cli_buf_puts(&b, "\n]\n}\n");
        break;
    case CLI_OUT_EVENTS:
        cli_buf_printf(&b, "\n],\n\"duration\": %s\n}\n", cli_fixed(t, r->end, 4));
        break;
    case CLI_OUT_RHUBARB_TSV:
        if (r->pending)
            rhubarb_cue(out, &b, r->end);
        /* the end of the recording, with the closed mouth */
        cli_buf_printf(&b, "%s\t%s\n", centi(t, r->end),
                       emolip_rig_control_name(r->rig, emolip_rig_rest(r->rig)));
        break;
    case CLI_OUT_RHUBARB_JSON:
        if (r->pending)
            rhubarb_cue(out, &b, r->end);
        cli_buf_puts(&b, "{\n  \"metadata\": {\n    \"soundFile\": ");
        cli_json_string(&b, out->o->wav ? out->o->wav : "");
        cli_buf_printf(&b, ",\n    \"duration\": %s\n  },\n  \"mouthCues\": [\n",
                       centi(t, r->end));
        if (r->cue_json.data)
            cli_buf_add(&b, r->cue_json.data, r->cue_json.len);
        cli_buf_puts(&b, "\n  ]\n}\n");
        break;
    default:
        break;
    }
    int rc = put_buf(out, &b);
    cli_buf_free(&b);
    return rc;
}

int cli_rigout_close(cli_output *out, int status)
{
    struct cli_rigout *r = out->rig;
    if (!r)
        return status;
    if (status == CLI_EXIT_OK && out->out)
        status = finish(out);
    emolip_cues_free(r->cues);
    emolip_rig_free(r->rig);
    free(r->w);
    cli_buf_free(&r->cue_json);
    cli_buf_free(&r->text);
    free(r);
    out->rig = NULL;
    return status;
}
