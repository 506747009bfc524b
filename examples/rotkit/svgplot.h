/* svgplot.h -- a small line-plot writer (stacked panels sharing the x axis)
 * for the example programs. Plain SVG 1.1 that any browser opens. */
#ifndef ROTKIT_SVGPLOT_H
#define ROTKIT_SVGPLOT_H

#include <stddef.h>
#include <stdio.h>

typedef struct svg_series {
    const char *label;
    const char *color;  /* CSS colour, e.g. "#1f77b4" */
    const double *x, *y;
    size_t n;
    double stroke;      /* line width in px (0: 1.2) */
    int dashed;
} svg_series;

typedef struct svg_panel {
    const char *ylabel;
    const svg_series *series;
    size_t nseries;
    const double *vlines; /* thin grey vertical lines (e.g. key times) */
    size_t nvlines;
    double xmin, xmax;    /* this panel's x range (a zoom); both 0: the
                             plot's */
} svg_panel;

typedef struct svg_plot {
    const char *title;
    const char *xlabel;
    const svg_panel *panels;
    size_t npanels;
    int width;          /* px (0: 960) */
    int panel_height;   /* px (0: 220) */
    double xmin, xmax;  /* x range; both 0: from the data */
} svg_plot;

/* Writes the plot; series with more points than twice the plot width are
 * decimated per pixel column keeping each column's minimum and maximum (so
 * spikes stay visible). Returns 0, or -1 on a write error. */
int svg_write(FILE *f, const svg_plot *plot);

/* svg_write, and vline_label (when not NULL) written beside each panel's
 * vertical lines at the panel's top (e.g. "gap"). */
int svg_write_labelled(FILE *f, const svg_plot *plot, const char *vline_label);

#endif
