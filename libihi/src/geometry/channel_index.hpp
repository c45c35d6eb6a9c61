#pragma once
// The channel's boundary edges indexed for fast queries (contains, distance, box), per tile of the
// channel tracker (no CGAL here).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "ihi/geometry.hpp"

namespace ihi::geometry {

/// Boundary edges of the channel with bounding boxes, for fast clipping queries.
class channel_edges {
public:
    channel_edges() = default;
    /// `cell` [m]: size of the uniform grid that indexes the edges (0 = automatic).
    explicit channel_edges(const std::vector<polygon_with_holes>& channel, double cell = 0.0);

    /// True if p lies inside the channel (crossing number over all boundaries; a point exactly
    /// on the boundary may go either way).
    bool contains(const vec2& p) const noexcept;
    /// Distance from p to the nearest boundary edge, capped at `cap` [m].
    double distance(const vec2& p, double cap) const noexcept;

    struct edge {
        vec2 a, b;
        double xmin, xmax, ymin, ymax;
    };
    const std::vector<edge>& edges() const noexcept { return edges_; }

    /// Calls f(edge) once for every edge whose cell range overlaps the box (may include edges
    /// outside the box; never misses one inside it).
    template <class F>
    void for_each_in_box(double xmin, double xmax, double ymin, double ymax, F&& f) const;

private:
    int cell_x(double x) const noexcept;
    int cell_y(double y) const noexcept;
    std::vector<edge> edges_;
    // Uniform grid (CSR): edges overlapping each cell.
    double x0_ = 0.0, y0_ = 0.0, h_ = 1.0;
    int nx_ = 0, ny_ = 0;
    std::vector<int> start_;
    std::vector<int> items_;
    mutable std::vector<unsigned> stamp_;  // per-edge visit marks (one simulation = one thread)
    mutable unsigned now_ = 0;
};

template <class F>
void channel_edges::for_each_in_box(double xmin, double xmax, double ymin, double ymax, F&& f) const {
    if (nx_ == 0) return;
    const int i0 = cell_x(xmin), i1 = cell_x(xmax), j0 = cell_y(ymin), j1 = cell_y(ymax);
    if (i1 < 0 || j1 < 0 || i0 >= nx_ || j0 >= ny_) return;
    if (++now_ == 0) {
        std::fill(stamp_.begin(), stamp_.end(), 0u);
        now_ = 1;
    }
    for (int j = std::max(j0, 0); j <= std::min(j1, ny_ - 1); ++j)
        for (int i = std::max(i0, 0); i <= std::min(i1, nx_ - 1); ++i) {
            const int c = j * nx_ + i;
            for (int k = start_[c]; k < start_[c + 1]; ++k) {
                const int e = items_[k];
                if (stamp_[e] == now_) continue;
                stamp_[e] = now_;
                f(edges_[e]);
            }
        }
}

/// The channel's edges indexed per tile (see channel_tracker): contains / distance / box queries
/// routed to the tiles they touch; only changed tiles are re-indexed after an update.
class channel_index {
public:
    channel_index() = default;
    // Copies never share the lookup cache (it points into the owner's map).
    channel_index(const channel_index& o) : tile_(o.tile_), origin_(o.origin_), tiles_(o.tiles_) {}
    channel_index& operator=(const channel_index& o) {
        tile_ = o.tile_;
        origin_ = o.origin_;
        tiles_ = o.tiles_;
        last_ = nullptr;
        return *this;
    }
    channel_index(channel_index&&) = default;  // map nodes move with the map: the cache stays valid
    channel_index& operator=(channel_index&&) = default;
    /// Re-indexes the tiles in `changed` (all tiles if `changed` is null).
    void update(const std::map<std::int64_t, std::vector<polygon_with_holes>>& tiles, double tile_size,
                const std::vector<std::int64_t>* changed, vec2 origin = {});
    bool contains(const vec2& p) const noexcept;
    double distance(const vec2& p, double cap) const noexcept;
    template <class F>
    void for_each_in_box(double xmin, double xmax, double ymin, double ymax, F&& f) const {
        for_each_tile(xmin, xmax, ymin, ymax, [&](const channel_edges& t) { t.for_each_in_box(xmin, xmax, ymin, ymax, f); });
    }

private:
    // Calls f(tile) for every stored tile overlapping the box (no allocation: the hot path).
    template <class F>
    void for_each_tile(double xmin, double xmax, double ymin, double ymax, F&& f) const {
        if (tile_ <= 0.0) {
            for (const auto& kv : tiles_) f(kv.second);
            return;
        }
        const int i0 = static_cast<int>(std::floor((xmin - origin_.x) / tile_)), i1 = static_cast<int>(std::floor((xmax - origin_.x) / tile_));
        const int j0 = static_cast<int>(std::floor((ymin - origin_.y) / tile_)), j1 = static_cast<int>(std::floor((ymax - origin_.y) / tile_));
        for (int i = i0; i <= i1; ++i)
            for (int j = j0; j <= j1; ++j) {
                const std::int64_t key = make_key(i, j);
                if (key == last_key_ && last_) {
                    f(*last_);
                    continue;
                }
                auto it = tiles_.find(key);
                if (it == tiles_.end()) continue;
                last_key_ = key;
                last_ = &it->second;
                f(it->second);
            }
    }
    static std::int64_t make_key(int i, int j) {
        return static_cast<std::int64_t>((static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) | static_cast<std::uint32_t>(j));
    }
    mutable std::int64_t last_key_ = 0;  // one-entry lookup cache (queries come in runs on one tile)
    mutable const channel_edges* last_ = nullptr;
    double tile_ = 0.0;
    vec2 origin_;
    std::map<std::int64_t, channel_edges> tiles_;
};

}  // namespace ihi::geometry
