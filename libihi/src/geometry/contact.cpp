#include "geometry/contact.hpp"

#include "geometry/channel.hpp"
#include "internal_assert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ihi::geometry {
namespace {

double cross(const vec2& o, const vec2& a, const vec2& b) noexcept {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

}  // namespace

template <class Index>
std::size_t clip_segment(const Index& channel, const vec2& a, const vec2& b, double tol, double cap,
                         std::vector<contact_piece>& out, double* da, double* db) {
    const double xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
    const double ymin = std::min(a.y, b.y), ymax = std::max(a.y, b.y);
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    if (len2 <= 0.0) return 0;

    // Crossing parameters along [a, b]: at most 64 (a segment is shorter than the channel's
    // scallops by far); those beyond are dropped and counted (the caller's warning).
    constexpr int max_crossings = 64;
    double ts[max_crossings];
    int nt = 0;
    std::size_t dropped = 0;
    auto push = [&](double t) {
        if (!(t > 0.0 && t < 1.0)) return;
        if (nt < max_crossings)
            ts[nt++] = t;
        else
            ++dropped;
    };
    channel.for_each_in_box(xmin, xmax, ymin, ymax, [&](const auto& e) {
        if (e.xmin > xmax || e.xmax < xmin || e.ymin > ymax || e.ymax < ymin) return;
        const double d1 = cross(e.a, e.b, a);
        const double d2 = cross(e.a, e.b, b);
        const double d3 = cross(a, b, e.a);
        const double d4 = cross(a, b, e.b);
        if (d1 == 0.0 && d2 == 0.0) {
            // Collinear overlap: the edge's end points split the segment.
            push(((e.a.x - a.x) * dx + (e.a.y - a.y) * dy) / len2);
            push(((e.b.x - a.x) * dx + (e.b.y - a.y) * dy) / len2);
            return;
        }
        if ((d1 > 0.0) == (d2 > 0.0) && d1 != 0.0 && d2 != 0.0) return;
        if ((d3 > 0.0) == (d4 > 0.0) && d3 != 0.0 && d4 != 0.0) return;
        push(d1 / (d1 - d2));
    });
    std::sort(ts, ts + nt);
    const std::size_t first_out = out.size();

    // Walk the pieces between consecutive crossings.
    auto at = [&](double t) { return vec2{a.x + t * dx, a.y + t * dy}; };
    // The end points' distances are shared with the neighbouring segments (cached by the caller
    // when da / db are given: NaN = not yet known).
    auto end_distance = [&](double* cache, const vec2& p) {
        if (!cache) return channel.distance(p, cap);
        if (std::isnan(*cache)) *cache = channel.distance(p, cap);
        return *cache;
    };
    auto penetration = [&](double t, bool is_crossing) {
        if (is_crossing) return 0.0;
        if (t == 0.0) return end_distance(da, a);
        if (t == 1.0) return end_distance(db, b);
        return channel.distance(at(t), cap);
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
    // The pieces: ordered along [a, b], each a proper sub-interval of [0, 1], penetrations in [0, cap].
    for (std::size_t k = first_out; k < out.size(); ++k) {
        const contact_piece& pc = out[k];
        IHI_ASSERT(0.0 <= pc.t0 && pc.t0 < pc.t1 && pc.t1 <= 1.0);
        IHI_ASSERT(k == first_out || out[k - 1].t1 <= pc.t0);
        IHI_ASSERT(pc.d0 >= 0.0 && pc.dm >= 0.0 && pc.d1 >= 0.0 && pc.d0 <= cap && pc.dm <= cap && pc.d1 <= cap);
    }
    return dropped;
}

template std::size_t clip_segment<channel_edges>(const channel_edges&, const vec2&, const vec2&, double, double,
                                                 std::vector<contact_piece>&, double*, double*);
template std::size_t clip_segment<channel_index>(const channel_index&, const vec2&, const vec2&, double, double,
                                                 std::vector<contact_piece>&, double*, double*);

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
