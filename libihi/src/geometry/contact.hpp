#pragma once
// Contact clipping in double precision against a view of the channel (no CGAL here).
#include <vector>

#include "ihi/geometry.hpp"

namespace ihi::geometry {

/// Boundary edges of the channel with bounding boxes, for fast clipping queries.
class channel_edges {
public:
    channel_edges() = default;
    explicit channel_edges(const std::vector<polygon_with_holes>& channel);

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

private:
    std::vector<edge> edges_;
};

/// A part of a segment [a, b] that lies in intact ice: parameters t0 < t1 in [0, 1] and the
/// penetration (distance to the channel boundary) at its ends and middle [m].
struct contact_piece {
    double t0, t1;
    double d0, dm, d1;
};

/// Splits segment [a, b] at its crossings with the channel boundary and returns the pieces that
/// lie outside the channel by more than `tol` [m] (at their midpoint). Penetrations are capped at
/// `cap` [m]. Appends to `out`.
void clip_segment(const channel_edges& channel, const vec2& a, const vec2& b, double tol, double cap,
                  std::vector<contact_piece>& out);

}  // namespace ihi::geometry

namespace ihi::geometry {
/// Width of the channel along the line through p with unit direction n: the distance between
/// the nearest boundary crossings on either side of p. 0 if p is not inside the channel.
double channel_width_at(const channel_edges& channel, const vec2& p, const vec2& n) noexcept;
}  // namespace ihi::geometry
