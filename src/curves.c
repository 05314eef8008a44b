/* curves.c: the model's section 7. Each labial parameter is one C1 cubic
 * Hermite curve through its target points. Tangents follow Fritsch and
 * Carlson: zero at a local extremum, otherwise a weighted harmonic mean of
 * the neighbouring slopes, which keeps the curve monotone between two
 * targets, so that it never overshoots one. */
#include "internal.h"

double emo_curve_tangent(double x0, double y0, double x1, double y1, double x2,
                         double y2)
{
    double h0 = x1 - x0, h1 = x2 - x1;
    double d0 = (y1 - y0) / h0, d1 = (y2 - y1) / h1;
    if (d0 * d1 <= 0.0)
        return 0.0;
    double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    return (w0 + w1) / (w0 / d0 + w1 / d1);
}

double emo_curve_eval(double x0, double y0, double m0, double x1, double y1,
                      double m1, double x)
{
    double h = x1 - x0;
    double s = (x - x0) / h;
    if (s <= 0.0)
        return y0;
    if (s >= 1.0)
        return y1;
    double s2 = s * s, s3 = s2 * s;
    double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    double h10 = s3 - 2.0 * s2 + s;
    double h01 = -2.0 * s3 + 3.0 * s2;
    double h11 = s3 - s2;
    return h00 * y0 + h10 * h * m0 + h01 * y1 + h11 * h * m1;
}
