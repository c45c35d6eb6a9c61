#pragma once
// Channel tracker: the open-water + broken-ice region as a polygon set, maintained with CGAL's
// exact Boolean operations. This header is CGAL-free; CGAL lives in channel.cpp only.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "ihi/geometry.hpp"

namespace ihi::geometry {

/// Key of a square tile (i, j) of side `tile_size`: cell [i h, (i+1) h) x [j h, (j+1) h).
using tile_key = std::int64_t;
// Packed in unsigned arithmetic (shifting negative values is undefined before C++20).
inline tile_key make_tile_key(int i, int j) {
    const std::uint64_t u = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) | static_cast<std::uint32_t>(j);
    return static_cast<tile_key>(u);
}
inline int tile_i(tile_key k) { return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(k) >> 32)); }
inline int tile_j(tile_key k) { return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(k) & 0xffffffffu)); }

/// The channel is stored as the channel's intersections with square tiles, so that an update
/// touches only the few tiles under the waterline and its cost does not grow with the distance
/// sailed. With tile_size = 0 the channel is one polygon set (the reference implementation).
class channel_tracker {
public:
    /// `initial`: disjoint simple polygons (CCW outer boundaries). `tile_size` [m] (0 = no tiles).
    /// `simplify_tol` [m]: vertices closer than this to the line through their neighbours are
    /// removed after each union (never vertices on tile borders); `min_hole_width` [m]: holes
    /// (islands of intact ice) thinner than this are dropped.
    /// `fast_double_union`: tile updates with a convex polygon try a double-precision union
    /// (Boost.Geometry, result certified valid) before the exact CGAL one.
    channel_tracker(const std::vector<ring>& initial, double tile_size, double simplify_tol, double min_hole_width,
                    vec2 tile_origin = {}, bool fast_double_union = false);
    ~channel_tracker();
    channel_tracker(const channel_tracker&);
    channel_tracker& operator=(const channel_tracker&);

    /// channel <- channel U polygon (exact union), then the result is rounded to double,
    /// simplified and checked. Throws ihi::error{errc::geometry_error} on failure, also for any
    /// exception of CGAL, Boost or the allocator (the tracker may then be half-updated: its owner
    /// must stop using it). The constructor, view() and the predicates below convert likewise.
    /// `convex`: the caller guarantees a convex counter-clockwise polygon (clipped to the tiles in
    /// double precision instead of by an exact intersection).
    /// `only_tiles` (sorted): update only these tiles (the caller guarantees that the polygon
    /// lies in the channel in every other tile it overlaps).
    void absorb(const ring& polygon, bool convex = false, const std::vector<tile_key>* only_tiles = nullptr);
    /// Keys of the tiles overlapped by a box (one key when untiled).
    std::vector<tile_key> tiles_over(double xmin, double xmax, double ymin, double ymax) const;

    /// The channel after the last update, in double precision, merged across tiles (an exact
    /// union of the tiles: costly, for output).
    std::vector<polygon_with_holes> view() const;
    /// Per-tile views (channel intersected with each tile; tile-border edges are artificial).
    const std::map<tile_key, std::vector<polygon_with_holes>>& tiles() const noexcept;
    /// Tiles changed by the last absorb().
    const std::vector<tile_key>& changed() const noexcept;
    double tile_size() const noexcept;
    /// Tile updates done by the double-precision path, and those it handed to the exact path.
    std::int64_t fast_unions() const noexcept;
    std::int64_t exact_fallbacks() const noexcept;
    vec2 tile_origin() const noexcept;
    double area() const noexcept;
    /// Channel area stored in these tiles [m^2] (keys not stored count zero).
    double area_of(const std::vector<tile_key>& keys) const noexcept;
    /// Replaces the stored channel by `tiles` (as tiles() returned them, from a tracker built with
    /// the same parameters) and the union counters; no tile is marked changed.
    void restore(std::map<tile_key, std::vector<polygon_with_holes>> tiles, std::int64_t fast_unions, std::int64_t exact_fallbacks);
    /// Total number of vertices of the view.
    std::size_t vertex_count() const noexcept;

private:
    void init(const std::vector<ring>& initial, double tile_size, double simplify_tol, double min_hole_width,
              vec2 tile_origin, bool fast_double_union);
    void absorb_unguarded(const ring& polygon, bool convex, const std::vector<tile_key>* only_tiles);
    struct impl;
    std::unique_ptr<impl> impl_;
};

/// A convex counter-clockwise ring clipped to the box [x0, x1] x [y0, y1] (Sutherland-Hodgman in
/// double; points on a box side have that coordinate exactly). Fewer than 3 points: empty.
ring clip_convex_to_box(const ring& convex, double x0, double x1, double y0, double y1);

/// CGAL orientation predicate on a ring (exact). True if counter-clockwise in (x, y) numbers.
bool is_counterclockwise(const ring& r);
/// CGAL convexity test (exact).
bool is_convex(const ring& r);
/// Convex up to rounding: a simple counter-clockwise ring (exact tests) whose every turn is a
/// left turn or straight to within `max_reflex_turn` [rad] (a vertex that should lie on the line
/// through its neighbours may lie a rounding error off it, on either side). Such a ring may be
/// handed to channel_tracker::absorb() as convex.
bool is_convex_to_rounding(const ring& r, double max_reflex_turn);
/// CGAL simplicity test (exact).
bool is_simple(const ring& r);
/// Whether two simple polygons share interior points (exact, regularised: polygons that touch
/// only along their boundaries do not overlap).
bool rings_overlap(const ring& a, const ring& b);
/// Signed area (shoelace) [m^2], positive for CCW.
double signed_area(const ring& r) noexcept;
/// Whether p lies inside the simple polygon r (crossing number; a point exactly on the boundary
/// may go either way). The one point-in-polygon test of the pipeline, the model and the readers.
inline bool ring_contains(const ring& r, const vec2& p) noexcept {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
        const vec2 &a = r[i], &b = r[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

}  // namespace ihi::geometry
