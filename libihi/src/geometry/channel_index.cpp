// The channel's edge index (geometry/channel_index.hpp).
#include "geometry/channel_index.hpp"


#include <algorithm>
#include <cmath>
#include <limits>

namespace ihi::geometry {
namespace {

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

channel_edges::channel_edges(const std::vector<polygon_with_holes>& channel, double cell) {
    for (const auto& p : channel) {
        add_ring(edges_, p.outer);
        for (const auto& h : p.holes) add_ring(edges_, h);
    }
    if (edges_.empty()) return;
    double xmin = edges_[0].xmin, xmax = edges_[0].xmax, ymin = edges_[0].ymin, ymax = edges_[0].ymax;
    double len = 0.0;
    for (const auto& e : edges_) {
        xmin = std::min(xmin, e.xmin);
        xmax = std::max(xmax, e.xmax);
        ymin = std::min(ymin, e.ymin);
        ymax = std::max(ymax, e.ymax);
        len += std::hypot(e.b.x - e.a.x, e.b.y - e.a.y);
    }
    // Cell size: as asked, else about four mean edge lengths; at most ~1M cells.
    h_ = cell > 0.0 ? cell : 4.0 * len / static_cast<double>(edges_.size());
    const double w = std::max(xmax - xmin, 1e-12), hgt = std::max(ymax - ymin, 1e-12);
    while ((w / h_ + 1) * (hgt / h_ + 1) > 1e6) h_ *= 2.0;
    x0_ = xmin;
    y0_ = ymin;
    nx_ = static_cast<int>(w / h_) + 1;
    ny_ = static_cast<int>(hgt / h_) + 1;
    std::vector<int> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    auto cells = [&](const edge& e, auto&& g) {
        for (int j = cell_y(e.ymin); j <= cell_y(e.ymax); ++j)
            for (int i = cell_x(e.xmin); i <= cell_x(e.xmax); ++i) g(j * nx_ + i);
    };
    for (const auto& e : edges_) cells(e, [&](int c) { ++count[c + 1]; });
    start_.assign(count.size(), 0);
    for (std::size_t c = 1; c < count.size(); ++c) start_[c] = start_[c - 1] + count[c];
    items_.resize(static_cast<std::size_t>(start_.back()));
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < edges_.size(); ++k) cells(edges_[k], [&](int c) { items_[fill[c]++] = static_cast<int>(k); });
    stamp_.assign(edges_.size(), 0u);
}

int channel_edges::cell_x(double x) const noexcept {
    const double f = std::floor((x - x0_) / h_);
    return static_cast<int>(std::clamp(f, -1.0, static_cast<double>(nx_)));
}

int channel_edges::cell_y(double y) const noexcept {
    const double f = std::floor((y - y0_) / h_);
    return static_cast<int>(std::clamp(f, -1.0, static_cast<double>(ny_)));
}

bool channel_edges::contains(const vec2& p) const noexcept {
    // Even-odd crossing number with a ray towards +x; half-open rule on y avoids double counting
    // at vertices. Holes are clockwise rings and count like any other boundary.
    bool inside = false;
    for_each_in_box(p.x, x0_ + nx_ * h_, p.y, p.y, [&](const edge& e) {
        if (e.xmax < p.x) return;
        const bool a_above = e.a.y > p.y;
        const bool b_above = e.b.y > p.y;
        if (a_above == b_above) return;
        const double x_at = e.a.x + (p.y - e.a.y) * (e.b.x - e.a.x) / (e.b.y - e.a.y);
        if (x_at > p.x) inside = !inside;
    });
    return inside;
}

double channel_edges::distance(const vec2& p, double cap) const noexcept {
    double d = cap;
    for_each_in_box(p.x - cap, p.x + cap, p.y - cap, p.y + cap, [&](const edge& e) {
        if (e.xmin > p.x + d || e.xmax < p.x - d || e.ymin > p.y + d || e.ymax < p.y - d) return;
        d = std::min(d, point_segment_distance(p, e.a, e.b));
    });
    return d;
}

void channel_index::update(const std::map<std::int64_t, std::vector<polygon_with_holes>>& tiles, double tile_size,
                           const std::vector<std::int64_t>* changed, vec2 origin) {
    tile_ = tile_size;
    origin_ = origin;
    auto build = [&](std::int64_t k, const std::vector<polygon_with_holes>& v) {
        // Grid cells of about a twentieth of the tile (or automatic without tiles).
        tiles_[k] = channel_edges(v, tile_ > 0.0 ? tile_ / 32.0 : 0.0);
    };
    if (!changed) {
        last_ = nullptr;
        tiles_.clear();
        for (const auto& [k, v] : tiles) build(k, v);
        return;
    }
    for (std::int64_t k : *changed) {
        auto it = tiles.find(k);
        if (it != tiles.end()) build(k, it->second);
    }
}

bool channel_index::contains(const vec2& p) const noexcept {
    // The tile holding p decides: its polygons are the channel within the tile.
    bool in = false;
    for_each_tile(p.x, p.x, p.y, p.y, [&](const channel_edges& e) { in = in || e.contains(p); });
    return in;
}

double channel_index::distance(const vec2& p, double cap) const noexcept {
    // Tile-border edges lie in the closure of the channel, so for points outside the channel the
    // nearest edge over all tiles is a real boundary edge.
    double d = cap;
    for_each_tile(p.x - cap, p.x + cap, p.y - cap, p.y + cap, [&](const channel_edges& t) { d = std::min(d, t.distance(p, d)); });
    return d;
}

}  // namespace ihi::geometry
