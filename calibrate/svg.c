/*
** svg.c — scatter plots as SVG, written by hand: axes with ticks, one
** colour per series, a least-squares line per series, R² and mean
** absolute percentage error in the legend.  Enough for the study's
** figures; no plotting library.
*/
#include "calibrate/calibrate.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *palette[] = {
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
    "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22",
    "#000000", "#6b8e23", "#00008b", "#ff1493",       /* 12+ series (the study) */
};
#define NPAL (sizeof palette / sizeof palette[0])

/* A "nice" tick step for a range. */
static double tick_step(double range)
{
    double e = pow(10, floor(log10(range / 5))), f = range / 5 / e;
    return e * (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10);
}

/* Ordinary least squares y = a + b x; r2 of that line. */
static void line_fit(const double *x, const double *y, int n, double *a, double *b, double *r2)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, d;
    int i;
    for (i = 0; i < n; i++) {
        sx += x[i]; sy += y[i];
        sxx += x[i] * x[i]; sxy += x[i] * y[i]; syy += y[i] * y[i];
    }
    d = n * sxx - sx * sx;
    *b = d != 0 ? (n * sxy - sx * sy) / d : 0;
    *a = n ? (sy - *b * sx) / n : 0;
    {
        double st = syy - sy * sy / (n ? n : 1), sr = 0;
        for (i = 0; i < n; i++) {
            double r = y[i] - (*a + *b * x[i]);
            sr += r * r;
        }
        *r2 = st > 0 ? 1 - sr / st : 1;
    }
}

int cal_svg_scatter(const char *path, const char *title, const char *xlabel,
                    const char *ylabel, const CalSeries *s, int ns, int diagonal,
                    RcErr *err)
{
    const double W = 720, H = 520, L = 80, R = 250, T = 50, B = 60;
    double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL, st;
    FILE *fp;
    int i, k;
    for (k = 0; k < ns; k++)
        for (i = 0; i < s[k].n; i++) {
            if (s[k].x[i] < xmin) xmin = s[k].x[i];
            if (s[k].x[i] > xmax) xmax = s[k].x[i];
            if (s[k].y[i] < ymin) ymin = s[k].y[i];
            if (s[k].y[i] > ymax) ymax = s[k].y[i];
        }
    if (xmin > xmax) { xmin = 0; xmax = 1; ymin = 0; ymax = 1; }
    if (diagonal) {                 /* same range on both axes */
        xmin = ymin = fmin(xmin, ymin);
        xmax = ymax = fmax(xmax, ymax);
    }
    if (xmin > 0 && xmin < 0.5 * xmax) xmin = 0;
    if (ymin > 0 && ymin < 0.5 * ymax) ymin = 0;
    if (xmax - xmin <= 0) xmax = xmin + 1;
    if (ymax - ymin <= 0) ymax = ymin + 1;
    xmax += 0.05 * (xmax - xmin);
    ymax += 0.05 * (ymax - ymin);
    fp = fopen(path, "w");
    if (fp == NULL)
        return rc_fail(err, path, 0, "cannot write plot");
#define PX(v) (L + ((v) - xmin) / (xmax - xmin) * (W - L - R))
#define PY(v) (H - B - ((v) - ymin) / (ymax - ymin) * (H - T - B))
    fprintf(fp, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" "
                "font-family=\"sans-serif\" font-size=\"12\">\n", W, H);
    fprintf(fp, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    fprintf(fp, "<text x=\"%g\" y=\"28\" font-size=\"16\" text-anchor=\"middle\">%s</text>\n",
            (L + W - R) / 2, title);
    fprintf(fp, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n",
            L, T, W - L - R, H - T - B);
    st = tick_step(xmax - xmin);
    for (double v = ceil(xmin / st) * st; v <= xmax; v += st)
        fprintf(fp, "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"black\"/>"
                    "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%g</text>\n",
                PX(v), H - B, PX(v), H - B + 5, PX(v), H - B + 18, v);
    st = tick_step(ymax - ymin);
    for (double v = ceil(ymin / st) * st; v <= ymax; v += st)
        fprintf(fp, "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"black\"/>"
                    "<text x=\"%g\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                L - 5, PY(v), L, PY(v), L - 8, PY(v) + 4, v);
    fprintf(fp, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%s</text>\n",
            (L + W - R) / 2, H - 20, xlabel);
    fprintf(fp, "<text x=\"20\" y=\"%g\" text-anchor=\"middle\" transform=\"rotate(-90 20 %g)\">%s</text>\n",
            (T + H - B) / 2, (T + H - B) / 2, ylabel);
    if (diagonal)
        fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\" "
                    "stroke-dasharray=\"4 4\"/>\n", PX(xmin), PY(xmin), PX(xmax), PY(xmax));
    for (k = 0; k < ns; k++) {
        const char *c = palette[k % NPAL];
        double a, b, r2, mape = 0;
        for (i = 0; i < s[k].n; i++) {
            fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"%s\"/>\n",
                    PX(s[k].x[i]), PY(s[k].y[i]), c);
            if (s[k].y[i] != 0)
                mape += fabs(s[k].x[i] - s[k].y[i]) / fabs(s[k].y[i]);
        }
        mape = s[k].n ? 100 * mape / s[k].n : 0;
        line_fit(s[k].x, s[k].y, s[k].n, &a, &b, &r2);
        if (s[k].n >= 2) {
            double x0 = xmin, x1 = xmax, y0 = a + b * x0, y1 = a + b * x1;
            /* keep the line inside the frame */
            if (y0 < ymin && b != 0) { x0 = (ymin - a) / b; y0 = ymin; }
            if (y0 > ymax && b != 0) { x0 = (ymax - a) / b; y0 = ymax; }
            if (y1 > ymax && b != 0) { x1 = (ymax - a) / b; y1 = ymax; }
            if (y1 < ymin && b != 0) { x1 = (ymin - a) / b; y1 = ymin; }
            fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
                    PX(x0), PY(y0), PX(x1), PY(y1), c);
        }
        fprintf(fp, "<circle cx=\"%g\" cy=\"%g\" r=\"4\" fill=\"%s\"/>"
                    "<text x=\"%g\" y=\"%g\">%s</text>\n",
                W - R + 20, T + 10 + 34.0 * k, c, W - R + 30, T + 14 + 34.0 * k, s[k].name);
        if (diagonal)
            fprintf(fp, "<text x=\"%g\" y=\"%g\" font-size=\"10\">R²=%.3f MAPE=%.1f%%</text>\n",
                    W - R + 30, T + 27 + 34.0 * k, r2, mape);
        else
            fprintf(fp, "<text x=\"%g\" y=\"%g\" font-size=\"10\">R²=%.3f slope=%.3g</text>\n",
                    W - R + 30, T + 27 + 34.0 * k, r2, b);
    }
#undef PX
#undef PY
    fprintf(fp, "</svg>\n");
    if (fclose(fp) != 0)
        return rc_fail(err, path, 0, "cannot write plot");
    return 0;
}
