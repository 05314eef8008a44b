/* blend.c: settings that change while the agent speaks.
 *
 * The emotion, the two qualifiers and the rate override may change between
 * pushes. Each change holds from the next pushed phoneme on, starting at
 * that phoneme's start `at`; over the session's transition time the
 * settings in force move from those before the change to the new ones by
 * the weight w(t) = 3x^2 - 2x^3, x = (t - at) / transition clamped to
 * [0, 1] (a step at `at` for a transition of 0). When changes overlap, each
 * mixes the blend before it with its own settings: the blend is a weighted
 * sum of the settings given so far, the weights summing to 1, and the
 * newest change alone once its transition is complete.
 *
 * Nothing here looks forward: a blend at time t needs only the changes made
 * before the phonemes sounding at t were pushed, so the frames stay final as
 * soon as they are released, and a blend is a function of the input alone.
 * Who reads the blend, and at which time, is in docs/MODEL.md (section 10). */
#include "internal.h"

#include <math.h>

double emo_change_weight(const emo_change *c, double t)
{
    if (!(t >= c->at))
        return 0.0;
    if (c->transition <= 0.0)
        return 1.0;
    double x = (t - c->at) / c->transition;
    if (x >= 1.0)
        return 1.0;
    return x * x * (3.0 - 2.0 * x);
}

void emo_blend_at(const emo_changes *c, int64_t last, double t, emo_blend *out)
{
    double rest = 1.0; /* what the changes before this one still weigh */
    out->n = 0;
    for (int64_t k = last;; k--) {
        const emo_change *ch = emo_change_at(c, k);
        double w = k <= c->base || out->n == EMO_MAX_BLEND - 1
                       ? 1.0
                       : emo_change_weight(ch, t);
        if (w > 0.0) {
            out->ch[out->n] = ch;
            out->w[out->n] = w >= 1.0 ? rest : rest * w;
            out->n++;
        }
        if (w >= 1.0)
            return;
        rest *= 1.0 - w;
    }
}

void emo_blend_column(const emo_blend *b, int p, double w[EMO_NE])
{
    for (int e = 0; e < EMO_NE; e++) {
        double sum = 0.0;
        for (int k = 0; k < b->n; k++)
            sum += b->w[k] * b->ch[k]->x.m[e][p];
        w[e] = sum;
    }
}

void emo_blend_matrix(const emo_blend *b, double m[EMO_NE][EMO_NL])
{
    /* every entry the sum emo_blend_column makes, in its order; with one
     * set of settings (every phoneme outside a transition) that is
     * 0 + w x, the whole matrix in one pass */
    if (b->n == 1) {
        const double w = b->w[0];
        const double(*x)[EMO_NL] = b->ch[0]->x.m;
        for (int e = 0; e < EMO_NE; e++)
            for (int p = 0; p < EMO_NL; p++)
                m[e][p] = 0.0 + w * x[e][p];
        return;
    }
    for (int p = 0; p < EMO_NL; p++) {
        double w[EMO_NE];
        emo_blend_column(b, p, w);
        for (int e = 0; e < EMO_NE; e++)
            m[e][p] = w[e];
    }
}

double emo_blend_tension(const emo_blend *b)
{
    double sum = 0.0;
    for (int k = 0; k < b->n; k++)
        sum += b->w[k] * b->ch[k]->x.tension;
    return sum;
}

double emo_blend_articulation(const emo_blend *b)
{
    double sum = 0.0;
    for (int k = 0; k < b->n; k++)
        sum += b->w[k] * b->ch[k]->x.articulation;
    return sum;
}
