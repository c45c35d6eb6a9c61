#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace ihi::cli {
namespace {

struct range {
    double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    bool valid() const { return lo <= hi; }
};

double nice_step(double span, int target) {
    if (!(span > 0.0)) return 1.0;
    const double raw = span / target;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10.0 * p;
}

void pad(range& r) {
    if (!r.valid()) {
        r.lo = 0.0;
        r.hi = 1.0;
    }
    // One point, or all points equal to within rounding: a span of +-10 % around the value (+-1 at
    // zero), never an axis of width ~0 with ticks in the sixth decimal.
    const double mag = std::max(std::abs(r.hi), std::abs(r.lo));
    if (r.hi - r.lo <= 1e-6 * mag || (mag == 0.0 && r.hi == r.lo)) {
        const double mid = 0.5 * (r.lo + r.hi);
        const double d = mid != 0.0 ? 0.1 * std::abs(mid) : 1.0;
        r.lo = mid - d;
        r.hi = mid + d;
    }
}

// Room for markers: data at the very edge of a nicely rounded range would be cut by the frame.
void pad_for_markers(range& r) {
    const double d = 0.04 * (r.hi - r.lo);
    r.lo -= d;
    r.hi += d;
}

struct legend_item {
    const series* s;
    double x, y;  // baseline of the text row, left of the sample line
};

std::string tick_label(double v, double step) {
    if (std::abs(v) < 1e-12 * step) v = 0.0;
    int dec = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    // A step of 2.5 x 10^k needs one decimal more than its magnitude (0.25 is not "0.2").
    const double scaled = step * std::pow(10.0, dec);
    if (std::abs(scaled - std::round(scaled)) > 1e-6 * scaled) ++dec;
    return fmt::format("{:.{}f}", v, std::min(dec, 6));
}

}  // namespace

std::string html_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
            case '&': o += "&amp;"; break;
            case '<': o += "&lt;"; break;
            case '>': o += "&gt;"; break;
            case '"': o += "&quot;"; break;
            default: o += c;
        }
    }
    return o;
}

std::string render_svg(const chart& c) {
    const double W = c.width, H0 = c.height;
    const double ml = 70, mr = c.y2.on ? 70 : 20, mt = c.x2.on ? 58 : 34, mb = 48;
    // Legend below the plot area (outside it: it never covers data), items flowing in rows.
    std::vector<legend_item> items;
    double lx = ml, ly = H0 + 8;
    for (const auto& s : c.data) {
        if (!s.legend || s.name.empty()) continue;
        const double w = 40.0 + 6.6 * static_cast<double>(s.name.size());
        if (lx > ml && lx + w > W - 8) {
            lx = ml;
            ly += 16;
        }
        items.push_back({&s, lx, ly});
        lx += w + 10;
    }
    const double H = items.empty() ? H0 : ly + 12;
    range xr, yr;
    for (const auto& s : c.data) {
        for (double v : s.x) xr.add(v);
        for (double v : s.y) yr.add(v);
        for (double v : s.lo) yr.add(v);
        for (double v : s.hi) yr.add(v);
    }
    if (c.zero_line) yr.add(0.0);
    pad(xr);
    pad(yr);
    bool markers = false;
    for (const auto& s : c.data) markers = markers || (s.markers && !s.x.empty());
    if (markers) {
        pad_for_markers(xr);
        pad_for_markers(yr);
    }
    if (c.xmin < c.xmax) xr = {c.xmin, c.xmax};
    if (c.ymin < c.ymax) yr = {c.ymin, c.ymax};
    double pw = W - ml - mr, ph = H0 - mt - mb;
    if (c.equal_aspect) {
        // Same metres per pixel on both axes: widen the tighter range.
        const double sx = (xr.hi - xr.lo) / pw, sy = (yr.hi - yr.lo) / ph;
        if (sx > sy) {
            const double mid = 0.5 * (yr.lo + yr.hi), half = 0.5 * sx * ph;
            yr.lo = mid - half;
            yr.hi = mid + half;
        } else {
            const double mid = 0.5 * (xr.lo + xr.hi), half = 0.5 * sy * pw;
            xr.lo = mid - half;
            xr.hi = mid + half;
        }
    }
    const double xs = nice_step(xr.hi - xr.lo, 6), ys = nice_step(yr.hi - yr.lo, 5);
    if (!c.equal_aspect) {
        // Out to whole steps, unless that adds more than 8 % of the span on a side (a 0.02-0.6 m/s
        // sweep would get an axis from -0.2 to 0.8): then the data range stays, the ticks inside it,
        // with 3 % room so that a line is not drawn on the frame (markers have theirs already).
        const double room = markers ? 0.0 : 0.03;
        auto snap = [room](range& r, double step) {
            const double span = r.hi - r.lo, lo = std::floor(r.lo / step) * step, hi = std::ceil(r.hi / step) * step;
            r.lo = r.lo - lo <= 0.08 * span ? lo : r.lo - room * span;
            r.hi = hi - r.hi <= 0.08 * span ? hi : r.hi + room * span;
        };
        snap(xr, xs);
        snap(yr, ys);
    }
    auto X = [&](double v) { return ml + (v - xr.lo) / (xr.hi - xr.lo) * pw; };
    auto Y = [&](double v) { return mt + ph - (v - yr.lo) / (yr.hi - yr.lo) * ph; };
    std::string o = fmt::format(
        "<svg class=\"figure\" id=\"{}\" xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
        "font-family=\"sans-serif\" font-size=\"12\">\n",
        html_escape(c.id), W, H, W, H);
    o += fmt::format("<rect x=\"0\" y=\"0\" width=\"{:.0f}\" height=\"{:.0f}\" fill=\"white\"/>\n", W, H);
    o += fmt::format("<text x=\"{:.1f}\" y=\"16\" text-anchor=\"middle\" font-weight=\"bold\">{}</text>\n", W / 2, html_escape(c.title));
    // Grid, ticks and labels.
    o += "<g class=\"axes\" stroke=\"#ccc\" stroke-width=\"1\">\n";
    for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-9 * xs; v += xs)
        o += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>", X(v), mt, mt + ph);
    for (double v = std::ceil(yr.lo / ys) * ys; v <= yr.hi + 1e-9 * ys; v += ys)
        o += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\"/>", ml, Y(v), ml + pw);
    o += "\n</g>\n<g class=\"labels\" fill=\"#222\">\n";
    for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-9 * xs; v += xs)
        o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>", X(v), mt + ph + 16, tick_label(v, xs));
    for (double v = std::ceil(yr.lo / ys) * ys; v <= yr.hi + 1e-9 * ys; v += ys)
        o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>", ml - 6, Y(v) + 4, tick_label(v, ys));
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>", ml + pw / 2, H0 - 8,
                     html_escape(c.xlabel));
    o += fmt::format("<text transform=\"translate(16,{:.1f}) rotate(-90)\" text-anchor=\"middle\">{}</text>", mt + ph / 2,
                     html_escape(c.ylabel));
    if (c.x2.on) {
        const double s2 = nice_step((xr.hi - xr.lo) * std::abs(c.x2.factor), 6);
        const double a = std::min(xr.lo, xr.hi) * c.x2.factor, b = std::max(xr.lo, xr.hi) * c.x2.factor;
        for (double v = std::ceil(std::min(a, b) / s2) * s2; v <= std::max(a, b) + 1e-9 * s2; v += s2)
            o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"#666\">{}</text>", X(v / c.x2.factor), mt - 6,
                             tick_label(v, s2));
        o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"#666\">{}</text>", ml + pw / 2, mt - 24,
                         html_escape(c.x2.label));
    }
    if (c.y2.on) {
        const double a = yr.lo * c.y2.factor, b = yr.hi * c.y2.factor;
        const double s2 = nice_step(std::abs(b - a), 5);
        for (double v = std::ceil(std::min(a, b) / s2) * s2; v <= std::max(a, b) + 1e-9 * s2; v += s2)
            o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#666\">{}</text>", ml + pw + 6, Y(v / c.y2.factor) + 4, tick_label(v, s2));
        o += fmt::format("<text transform=\"translate({:.1f},{:.1f}) rotate(90)\" text-anchor=\"middle\" fill=\"#666\">{}</text>", W - 12,
                         mt + ph / 2, html_escape(c.y2.label));
    }
    o += "\n</g>\n";
    o += fmt::format(
        "<rect class=\"frame\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
        "stroke=\"#444\"/>\n",
        ml, mt, pw, ph);
    if (c.zero_line && yr.lo < 0 && yr.hi > 0)
        o += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#888\"/>\n", ml, Y(0.0), ml + pw);
    // Data, clipped to the plot area.
    o += fmt::format("<clipPath id=\"clip-{0}\"><rect x=\"{1:.1f}\" y=\"{2:.1f}\" width=\"{3:.1f}\" height=\"{4:.1f}\"/></clipPath>\n",
                     html_escape(c.id), ml, mt, pw, ph);
    o += fmt::format("<g class=\"data\" clip-path=\"url(#clip-{})\">\n", html_escape(c.id));
    for (const auto& s : c.data) {
        if (s.line && s.x.size() >= 2) {
            std::string pts;
            for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
                if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts += fmt::format("{:.1f},{:.1f} ", X(s.x[i]), Y(s.y[i]));
            if (s.closed && !s.fill.empty())
                o += fmt::format("<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.2\" stroke=\"none\"/>\n", pts, s.fill);
            else
                o += fmt::format("<{} points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{}/>\n", s.closed ? "polygon" : "polyline",
                                 pts, s.color, s.dashed ? " stroke-dasharray=\"6,4\"" : s.dotted ? " stroke-dasharray=\"1.5,3\"" : "");
        }
        for (std::size_t i = 0; i < s.lo.size() && i < s.hi.size() && i < s.x.size(); ++i)
            o += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\"/>", X(s.x[i]), Y(s.lo[i]),
                             Y(s.hi[i]), s.color);
        if (s.markers)
            for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
                if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
                    o += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>", X(s.x[i]), Y(s.y[i]), s.color);
        o += "\n";
    }
    o += "</g>\n";
    bool any = false;
    for (const auto& s : c.data) any = any || !s.x.empty();
    if (!any)
        o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" fill=\"#b00\">no data: no case of this figure was run</text>\n",
                         ml + pw / 2, mt + ph / 2);
    // Legend (below the plot area).
    o += "<g class=\"legend\">\n";
    if (!items.empty())
        o += fmt::format(
            "<rect class=\"legend-box\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"white\" "
            "stroke=\"#ddd\"/>\n",
            ml - 4, H0, W - ml - 4, H - H0 - 2);
    for (const legend_item& it : items) {
        const series& s = *it.s;
        const double x = it.x + 4, y = it.y + 4;
        if (s.closed && !s.fill.empty())
            o += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"22\" height=\"8\" fill=\"{}\" fill-opacity=\"0.2\"/>", x, y - 8, s.fill);
        else if (s.line)
            o += fmt::format(
                "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2\"{}/>", x,
                y - 4, x + 22, y - 4, s.color, s.dashed ? " stroke-dasharray=\"6,4\"" : s.dotted ? " stroke-dasharray=\"1.5,3\"" : "");
        if (s.markers)
            o += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>", x + 11, y - 4, s.color);
        o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", x + 28, y, html_escape(s.name));
    }
    o += "</g>\n</svg>\n";
    return o;
}

}  // namespace ihi::cli
