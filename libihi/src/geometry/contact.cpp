#include "geometry/contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ihi::geometry {
namespace {

double cross(const vec2& o, const vec2& a, const vec2& b) noexcept {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double point_segment_distance(const vec2& p, const vec2& a, const vec2& b) noexcept {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double l2 = dx * dx + dy * dy;
    double t = l2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

void add_ring(std::vector<channel_edges::edge>& edges, const ring& r) {
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i) {
        const vec2& a = r[i];
        const vec2& b = r[(i + 1) % n];
        edges.push_back({a, b, std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y),
                         std::max(a.y, b.y)});
    }
}

}  // namespace

channel_edges::channel_edges(const std::vector<polygon_with_holes>& channel) {
    for (const auto& p : channel) {
        add_ring(edges_, p.outer);
        for (const auto& h : p.holes) add_ring(edges_, h);
    }
}

bool channel_edges::contains(const vec2& p) const noexcept {
    // Even-odd crossing number with a ray towards +x; half-open rule on y avoids double counting
    // at vertices. Holes are clockwise rings and count like any other boundary.
    bool inside = false;
    for (const edge& e : edges_) {
        if (e.xmax < p.x) continue;
        const bool a_above = e.a.y > p.y;
        const bool b_above = e.b.y > p.y;
        if (a_above == b_above) continue;
        const double x_at = e.a.x + (p.y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
        if (x_at > p.x) inside = !inside;
    }
    return inside;
}

double channel_edges::distance(const vec2& p, double cap) const noexcept {
    double d = cap;
    for (const edge& e : edges_) {
        if (e.xmin > p.x + d || e.xmax < p.x - d || e.ymin > p.y + d || e.ymax < p.y - d) continue;
        d = std::min(d, point_segment_distance(p, e.a, e.b));
    }
    return d;
}

void clip_segment(const channel_edges& channel, const vec2& a, const vec2& b, double tol, double cap,
                  std::vector<contact_piece>& out) {
    const double xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
    const double ymin = std::min(a.y, b.y), ymax = std::max(a.y, b.y);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    if (len2 <= 0.0) return;

    // Crossing parameters along [a, b].
    double ts[64];
    int nt = 0;
    auto push = [&](double t) {
        if (t > 0.0 && t < 1.0 && nt < 64) ts[nt++] = t;
    };
    for (const auto& e : channel.edges()) {
        if (e.xmin > xmax || e.xmax < xmin || e.ymin > ymax || e.ymax < ymin) continue;
        const double d1 = cross(e.a, e.b, a);
        const double d2 = cross(e.a, e.b, b);
        const double d3 = cross(a, b, e.a);
        const double d4 = cross(a, b, e.b);
        if (d1 == 0.0 && d2 == 0.0) {
            // Collinear overlap: the edge's end points split the segment.
            push(((e.a.x - a.x) * dx + (e.a.y - a.y) * dy) / len2);
            push(((e.b.x - a.x) * dx + (e.b.y - a.y) * dy) / len2);
            continue;
        }
        if ((d1 > 0.0) == (d2 > 0.0) && d1 != 0.0 && d2 != 0.0) continue;
        if ((d3 > 0.0) == (d4 > 0.0) && d3 != 0.0 && d4 != 0.0) continue;
        push(d1 / (d1 - d2));
    }
    std::sort(ts, ts + nt);

    // Walk the pieces between consecutive crossings.
    auto at = [&](double t) { return vec2{a.x + t * dx, a.y + t * dy}; };
    auto penetration = [&](double t, bool is_crossing) {
        return is_crossing ? 0.0 : channel.distance(at(t), cap);
    };
    double t_prev = 0.0;
    for (int k = 0; k <= nt; ++k) {
        const double t_next = k < nt ? ts[k] : 1.0;
        if (t_next - t_prev > 1e-12) {
            const double tm = 0.5 * (t_prev + t_next);
            const vec2 m = at(tm);
            if (!channel.contains(m)) {
                const double dm = channel.distance(m, cap);
                if (dm > tol) {
                    out.push_back({t_prev, t_next, penetration(t_prev, k > 0), dm,
                                   penetration(t_next, k < nt)});
                }
            }
        }
        t_prev = t_next;
    }
}

}  // namespace ihi::geometry

namespace ihi::geometry {
double channel_width_at(const channel_edges& channel, const vec2& p, const vec2& n) noexcept {
    if (!channel.contains(p)) return 0.0;
    double s_neg = -std::numeric_limits<double>::infinity(), s_pos = std::numeric_limits<double>::infinity();
    for (const auto& e : channel.edges()) {
        // Solve p + s n = a + t (b - a), t in [0, 1).
        const double ex = e.b.x - e.a.x, ey = e.b.y - e.a.y;
        const double den = n.x * (-ey) - n.y * (-ex);
        if (den == 0.0) continue;
        const double rx = e.a.x - p.x, ry = e.a.y - p.y;
        const double s = (rx * (-ey) - ry * (-ex)) / den;
        const double t = (n.x * ry - n.y * rx) / den;
        if (t < 0.0 || t >= 1.0) continue;
        if (s > 0.0) s_pos = std::min(s_pos, s);
        if (s < 0.0) s_neg = std::max(s_neg, s);
    }
    if (!std::isfinite(s_neg) || !std::isfinite(s_pos)) return 0.0;
    return s_pos - s_neg;
}
}  // namespace ihi::geometry
