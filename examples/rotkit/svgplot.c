/* svgplot.c -- see svgplot.h. */
#include "svgplot.h"

#include <math.h>
#include <string.h>

static void put_text(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

/* A "nice" tick step (1, 2 or 5 times a power of ten) giving about
 * `want` intervals over span. */
static double nice_step(double span, int want)
{
    if (!(span > 0))
        return 1.0;
    double raw = span / want;
    double p = pow(10.0, floor(log10(raw)));
    double m = raw / p;
    double s = m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10;
    return s * p;
}

static void fmt_tick(char *buf, size_t size, double v, double step)
{
    if (fabs(v) < step * 1e-9)
        v = 0.0;
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (dec > 6)
        snprintf(buf, size, "%.3g", v);
    else
        snprintf(buf, size, "%.*f", dec, v);
}

/* Range of x (use_x) or of y over the points with x in [x0, x1]. */
static void range_of(const svg_series *s, size_t ns, double *lo, double *hi, int use_x,
                     double x0, double x1)
{
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (size_t k = 0; k < ns; k++)
        for (size_t i = 0; i < s[k].n; i++) {
            if (!use_x && !(s[k].x[i] >= x0 && s[k].x[i] <= x1))
                continue;
            double v = use_x ? s[k].x[i] : s[k].y[i];
            if (isfinite(v)) {
                *lo = fmin(*lo, v);
                *hi = fmax(*hi, v);
            }
        }
    if (!isfinite(*lo)) {
        *lo = 0;
        *hi = 1;
    }
    if (*hi - *lo <= 1e-12 * fmax(1.0, fabs(*hi))) {
        double c = *lo, d = fmax(fabs(c) * 0.05, 1e-3);
        *lo = c - d;
        *hi = c + d;
    }
}

typedef struct frame { double x0, y0, w, h, xmin, xmax, ymin, ymax; } frame;

static double px(const frame *fr, double x) { return fr->x0 + (x - fr->xmin) / (fr->xmax - fr->xmin) * fr->w; }
static double py(const frame *fr, double y) { return fr->y0 + fr->h - (y - fr->ymin) / (fr->ymax - fr->ymin) * fr->h; }

static void point(FILE *f, const frame *fr, double x, double y, int *first)
{
    fprintf(f, "%s%.1f,%.1f", *first ? "" : " ", px(fr, x), py(fr, y));
    *first = 0;
}

static void polyline(FILE *f, const frame *fr, const svg_series *s)
{
    fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.2g\"%s points=\"",
            s->color ? s->color : "#000", s->stroke > 0 ? s->stroke : 1.2,
            s->dashed ? " stroke-dasharray=\"5,3\"" : "");
    int first = 1;
    size_t cols = (size_t)fr->w;
    if (s->n <= 2 * cols) {
        for (size_t i = 0; i < s->n; i++)
            if (isfinite(s->y[i]) && s->x[i] >= fr->xmin && s->x[i] <= fr->xmax)
                point(f, fr, s->x[i], s->y[i], &first);
    } else {
        size_t i = 0;
        while (i < s->n) {
            if (!isfinite(s->y[i]) || s->x[i] < fr->xmin || s->x[i] > fr->xmax) {
                i++;
                continue;
            }
            long col = (long)floor(px(fr, s->x[i]));
            size_t imin = i, imax = i, j = i;
            while (j < s->n && (long)floor(px(fr, s->x[j])) == col) {
                if (isfinite(s->y[j])) {
                    if (s->y[j] < s->y[imin])
                        imin = j;
                    if (s->y[j] > s->y[imax])
                        imax = j;
                }
                j++;
            }
            size_t a = imin < imax ? imin : imax, b = imin < imax ? imax : imin;
            point(f, fr, s->x[a], s->y[a], &first);
            if (b != a)
                point(f, fr, s->x[b], s->y[b], &first);
            i = j;
        }
    }
    fputs("\"/>\n", f);
}

int svg_write(FILE *f, const svg_plot *p) { return svg_write_labelled(f, p, NULL); }

int svg_write_labelled(FILE *f, const svg_plot *p, const char *vline_label)
{
    int width = p->width > 0 ? p->width : 960;
    int ph = p->panel_height > 0 ? p->panel_height : 220;
    double left = 70, right = 20, top = p->title ? 52 : 22, gap = 52, bottom = 50;
    double height = top + (double)p->npanels * ph + (double)(p->npanels ? p->npanels - 1 : 0) * gap + bottom;
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" "
               "height=\"%.0f\" viewBox=\"0 0 %d %.0f\" font-family=\"sans-serif\" "
               "font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            width, height, width, height);
    if (p->title) {
        fprintf(f, "<text x=\"%d\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">", width / 2);
        put_text(f, p->title);
        fputs("</text>\n", f);
    }
    double gx0 = HUGE_VAL, gx1 = -HUGE_VAL;
    if (p->xmin != 0 || p->xmax != 0) {
        gx0 = p->xmin;
        gx1 = p->xmax;
    } else {
        for (size_t k = 0; k < p->npanels; k++) {
            double lo, hi;
            range_of(p->panels[k].series, p->panels[k].nseries, &lo, &hi, 1, 0, 0);
            gx0 = fmin(gx0, lo);
            gx1 = fmax(gx1, hi);
        }
    }
    for (size_t k = 0; k < p->npanels; k++) {
        const svg_panel *pn = &p->panels[k];
        frame fr;
        fr.x0 = left;
        fr.y0 = top + (double)k * (ph + gap);
        fr.w = width - left - right;
        fr.h = ph;
        fr.xmin = gx0;
        fr.xmax = gx1;
        if (pn->xmin != 0 || pn->xmax != 0) {
            fr.xmin = pn->xmin;
            fr.xmax = pn->xmax;
        }
        double lo, hi;
        range_of(pn->series, pn->nseries, &lo, &hi, 0, fr.xmin, fr.xmax);
        double pad = 0.05 * (hi - lo);
        fr.ymin = lo - pad;
        fr.ymax = hi + pad;
        /* clip region for this panel */
        fprintf(f, "<clipPath id=\"c%zu\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/></clipPath>\n",
                k, fr.x0, fr.y0, fr.w, fr.h);
        fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#444\"/>\n",
                fr.x0, fr.y0, fr.w, fr.h);
        char buf[64];
        double ys = nice_step(fr.ymax - fr.ymin, 5);
        for (double v = ceil(fr.ymin / ys) * ys; v <= fr.ymax + 1e-9 * ys; v += ys) {
            double y = py(&fr, v);
            fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#e4e4e4\"/>\n",
                    fr.x0, fr.x0 + fr.w, y, y);
            fmt_tick(buf, sizeof buf, v, ys);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", fr.x0 - 5,
                    y + 4, buf);
        }
        double xs = nice_step(fr.xmax - fr.xmin, 10);
        for (double v = ceil(fr.xmin / xs) * xs; v <= fr.xmax + 1e-9 * xs; v += xs) {
            double x = px(&fr, v);
            fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#e4e4e4\"/>\n",
                    x, x, fr.y0, fr.y0 + fr.h);
            fmt_tick(buf, sizeof buf, v, xs);
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%s</text>\n", x,
                    fr.y0 + fr.h + 16, buf);
        }
        for (size_t i = 0; i < pn->nvlines; i++) {
            double x = px(&fr, pn->vlines[i]);
            if (x >= fr.x0 && x <= fr.x0 + fr.w) {
                fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#999\" stroke-dasharray=\"2,3\"/>\n",
                        x, x, fr.y0, fr.y0 + fr.h);
                if (vline_label) {
                    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" fill=\"#666\" font-size=\"10\">", x + 3,
                            fr.y0 + 11);
                    put_text(f, vline_label);
                    fputs("</text>\n", f);
                }
            }
        }
        fprintf(f, "<g clip-path=\"url(#c%zu)\">\n", k);
        for (size_t s = 0; s < pn->nseries; s++)
            polyline(f, &fr, &pn->series[s]);
        fputs("</g>\n", f);
        if (pn->ylabel) {
            fprintf(f, "<text transform=\"translate(16,%.1f) rotate(-90)\" text-anchor=\"middle\">",
                    fr.y0 + fr.h / 2);
            put_text(f, pn->ylabel);
            fputs("</text>\n", f);
        }
        /* legend: one row above the panel's top edge, right aligned */
        double lx = fr.x0 + fr.w;
        for (size_t s = pn->nseries; s-- > 0;) {
            const svg_series *se = &pn->series[s];
            if (!se->label)
                continue;
            double tw = 7.0 * (double)strlen(se->label);
            lx -= tw;
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">", lx, fr.y0 - 6);
            put_text(f, se->label);
            fputs("</text>\n", f);
            lx -= 24;
            fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"2\"%s/>\n",
                    lx, lx + 20, fr.y0 - 10, fr.y0 - 10, se->color ? se->color : "#000",
                    se->dashed ? " stroke-dasharray=\"5,3\"" : "");
            lx -= 14;
        }
    }
    if (p->xlabel) {
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", left + (width - left - right) / 2,
                height - 12);
        put_text(f, p->xlabel);
        fputs("</text>\n", f);
    }
    fputs("</svg>\n", f);
    return ferror(f) ? -1 : 0;
}
