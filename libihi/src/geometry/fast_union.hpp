#pragma once
// Double-precision union for the channel's hot path (Boost.Geometry). CGAL stays the exact
// reference and the fallback: fast_union() returns false whenever it cannot certify its result.
#include <vector>

#include "ihi/geometry.hpp"

namespace ihi::geometry {

/// out <- tile U piece, where `tile` is the channel inside one tile (outer rings CCW, holes CW)
/// and `piece` a convex CCW polygon inside the same tile box [x0, x1] x [y0, y1]. Vertices within
/// `snap` of a box side are put exactly on it (neighbouring tiles share those points). Returns
/// false (out unspecified) if the union fails. The result is NOT yet checked: the caller must
/// accept it only after is_valid_set().
bool fast_union(const std::vector<polygon_with_holes>& tile, const ring& piece, double x0, double x1, double y0, double y1,
                double snap, std::vector<polygon_with_holes>& out);

/// True if the rings form a valid polygon set (simple rings, CCW outers, CW holes inside their
/// outer, no overlaps), by Boost.Geometry in double precision.
bool is_valid_set(const std::vector<polygon_with_holes>& set);

}  // namespace ihi::geometry
