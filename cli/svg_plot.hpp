#pragma once
// Minimal self-contained SVG charts for the validation report (no network, no scripts needed).
#include <string>
#include <vector>

namespace ihi::cli {

struct series {
    std::string name;
    std::vector<double> x, y;
    std::string color = "#1f77b4";
    bool line = true;      ///< polyline through the points
    bool markers = false;  ///< a circle at each point
    bool dashed = false;
    bool closed = false;   ///< closed outline (polygon)
    std::string fill;      ///< closed only: fill colour (translucent, no outline), e.g. an uncertainty band
    bool dotted = false;   ///< a dotted line (a median)
    std::vector<double> lo, hi;  ///< optional vertical error bars (absolute y values)
    bool legend = true;
};

/// Secondary axis: value on it = primary value x factor.
struct secondary_axis {
    bool on = false;
    double factor = 1.0;
    std::string label;
};

struct chart {
    std::string id;       ///< element id (figure check in the browser test)
    std::string title;
    std::string xlabel, ylabel;
    std::vector<series> data;
    secondary_axis x2, y2;  ///< top and right axes
    bool equal_aspect = false;
    bool zero_line = false;  ///< draw y = 0
    double xmin = 0, xmax = 0, ymin = 0, ymax = 0;  ///< fixed ranges when xmin < xmax (ymin < ymax)
    int width = 620, height = 360;
};

/// The chart as an inline <svg class="figure" id=...>; plotted content is inside <g class="data">.
std::string render_svg(const chart& c);

/// Escapes &, <, > and quotes for HTML.
std::string html_escape(const std::string& s);

}  // namespace ihi::cli
