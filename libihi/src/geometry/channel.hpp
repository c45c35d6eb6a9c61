#pragma once
// Channel tracker: the open-water + broken-ice region as a polygon set, maintained with CGAL's
// exact Boolean operations. This header is CGAL-free; CGAL lives in channel.cpp only.
#include <memory>
#include <vector>

#include "ihi/geometry.hpp"

namespace ihi::geometry {

class channel_tracker {
public:
    /// `initial`: disjoint simple polygons (CCW outer boundaries). `simplify_tol` [m]: vertices
    /// closer than this to the line through their neighbours are removed after each union;
    /// `min_hole_width` [m]: holes (islands of intact ice) thinner than this are dropped.
    channel_tracker(const std::vector<ring>& initial, double simplify_tol, double min_hole_width);
    ~channel_tracker();
    channel_tracker(const channel_tracker&);
    channel_tracker& operator=(const channel_tracker&);

    /// channel <- channel U polygon (exact union), then the result is rounded to double,
    /// simplified and checked. Throws ihi::error{errc::geometry_error} on failure.
    void absorb(const ring& polygon);

    /// The channel after the last update, in double precision.
    const std::vector<polygon_with_holes>& view() const noexcept;
    double area() const noexcept;
    /// Total number of vertices of the view.
    std::size_t vertex_count() const noexcept;

private:
    struct impl;
    std::unique_ptr<impl> impl_;
};

/// CGAL orientation predicate on a ring (exact). True if counter-clockwise in (x, y) numbers.
bool is_counterclockwise(const ring& r);
/// CGAL simplicity test (exact).
bool is_simple(const ring& r);
/// Signed area (shoelace) [m^2], positive for CCW.
double signed_area(const ring& r) noexcept;

}  // namespace ihi::geometry
