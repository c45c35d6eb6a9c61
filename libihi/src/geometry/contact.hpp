#pragma once
// Contact clipping in double precision against the channel's edge index (no CGAL here).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "geometry/channel_index.hpp"
#include "ihi/geometry.hpp"

namespace ihi::geometry {

/// A part of a segment [a, b] that lies in intact ice: parameters t0 < t1 in [0, 1] and the
/// penetration (distance to the channel boundary) at its ends and middle [m].
struct contact_piece {
    double t0, t1;
    double d0, dm, d1;
};

/// Splits segment [a, b] at its crossings with the channel boundary and returns the pieces that
/// lie outside the channel by more than `tol` [m] (at their midpoint). Penetrations are capped at
/// `cap` [m]. Appends to `out`.
/// `da`, `db` (optional): caches of the end points' penetrations, NaN when not yet known
/// (neighbouring segments share an end point). At most 64 crossings are used: returns the
/// number dropped beyond them (0 normally; the simulation counts warning::crossings_truncated).
template <class Index>
std::size_t clip_segment(const Index& channel, const vec2& a, const vec2& b, double tol, double cap,
                         std::vector<contact_piece>& out, double* da = nullptr, double* db = nullptr);

}  // namespace ihi::geometry

namespace ihi::geometry {
/// Width of the channel along the line through p with unit direction n: the distance between
/// the nearest boundary crossings on either side of p. 0 if p is not inside the channel.
double channel_width_at(const channel_edges& channel, const vec2& p, const vec2& n) noexcept;
}  // namespace ihi::geometry
