/* speech_rate.c: the model's section 6. At fast speech the lips do not
 * reach their targets: each target is scaled toward rest by a factor of the
 * duration ratio (actual duration / the database's reference duration). The
 * curve of that factor is data (the `rate` and `rate-floor` lines). */
#include "internal.h"

double emo_rate_factor(const emo_rules *r, double ratio)
{
    double f;
    if (r->nrate == 0) {
        f = 1.0;
    } else if (ratio <= r->rate_x[0]) {
        f = r->rate_y[0];
    } else if (ratio >= r->rate_x[r->nrate - 1]) {
        f = r->rate_y[r->nrate - 1];
    } else {
        int i = 1;
        while (ratio > r->rate_x[i])
            i++;
        double x0 = r->rate_x[i - 1], x1 = r->rate_x[i];
        double y0 = r->rate_y[i - 1], y1 = r->rate_y[i];
        f = y0 + (y1 - y0) * (ratio - x0) / (x1 - x0);
    }
    if (f < r->rate_floor)
        f = r->rate_floor;
    if (f > 1.0)
        f = 1.0;
    return f;
}
