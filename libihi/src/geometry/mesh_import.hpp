#pragma once
// Surface-mesh reading and checking for the hull import. This header is CGAL-free; CGAL lives in
// mesh_import.cpp only (its own object library, like channel.cpp).
#include <string>

#include "ihi/hull_import.hpp"

namespace ihi::geometry {

/// Reads a surface mesh file by its extension (.stl ASCII or binary, .obj, .off, .ply) as a
/// polygon soup with coincident points merged. Throws ihi::error{invalid_input} naming the file.
tri_surface read_mesh_file(const std::string& path);

/// Checks a surface and makes it a consistently oriented triangle mesh (polygons are
/// triangulated by CGAL): no degenerate faces, manifold, no self-intersections. The orientation
/// is consistent but may point inwards (the caller flips it by the sign of the volume).
/// Throws ihi::error{invalid_input} with `where` and the problem.
/// Returns the number of faces whose orientation disagreed with their neighbours' and was
/// reversed (the minority of the two orientations; 0 for a consistently oriented mesh).
std::size_t check_and_orient(tri_surface& s, const std::string& where);

}  // namespace ihi::geometry
