// The CGAL part of the hull import (hulls/README.md, "Importing a hull"): reading STL/OBJ/OFF/PLY
// as a polygon soup, the degenerate-face, manifoldness and self-intersection tests, consistent
// orientation and triangulation. Compiled as its own object library: CGAL stays in this file.
#include "geometry/mesh_import.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include "ihi/error.hpp"

namespace ihi::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using point = K::Point_3;
using mesh = CGAL::Surface_mesh<point>;
namespace PMP = CGAL::Polygon_mesh_processing;

[[noreturn]] void bad(const std::string& where, const std::string& problem) {
    throw error(errc::invalid_input, where + ": " + problem);
}

std::string fmt_point(const point& p) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
    return buf;
}

}  // namespace

tri_surface read_mesh_file(const std::string& path) {
    if (!std::filesystem::exists(path)) throw error(errc::io_error, path + ": cannot open file");
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".stl" && ext != ".obj" && ext != ".off" && ext != ".ply")
        bad(path, "unknown mesh format '" + ext + "' (allowed: .stl, .obj, .off, .ply)");
    std::vector<point> pts;
    std::vector<std::vector<std::size_t>> polys;
    bool ok = false;
    try {
        ok = CGAL::IO::read_polygon_soup(path, pts, polys, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
        bad(path, std::string("cannot read the mesh: ") + e.what());
    }
    if (!ok) bad(path, "cannot read the mesh (not a valid " + ext.substr(1) + " file)");
    if (polys.empty()) bad(path, "the mesh has no faces");
    // STL stores every triangle with its own corners: merge coincident points so that faces share them.
    PMP::merge_duplicate_points_in_polygon_soup(pts, polys);
    tri_surface s;
    s.points.reserve(pts.size());
    for (const point& p : pts) s.points.push_back({p.x(), p.y(), p.z()});
    // Polygons are fanned here only to carry them; check_and_orient triangulates with CGAL.
    for (const auto& f : polys) {
        if (f.size() < 3) bad(path, "a face has fewer than 3 vertices (degenerate face)");
        for (std::size_t k = 1; k + 1 < f.size(); ++k) s.triangles.push_back({f[0], f[k], f[k + 1]});
    }
    return s;
}

std::size_t check_and_orient(tri_surface& s, const std::string& where) {
    if (s.triangles.empty()) bad(where, "the mesh has no faces");
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const auto& p : s.points) {
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(p[static_cast<std::size_t>(k)])) bad(where, "a vertex has a non-finite coordinate");
            lo[k] = std::min(lo[k], p[static_cast<std::size_t>(k)]);
            hi[k] = std::max(hi[k], p[static_cast<std::size_t>(k)]);
        }
    }
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    std::vector<point> pts;
    pts.reserve(s.points.size());
    for (const auto& p : s.points) pts.emplace_back(p[0], p[1], p[2]);
    // Degenerate faces: a repeated vertex or (near) zero area relative to the mesh size.
    std::vector<std::vector<std::size_t>> polys;
    polys.reserve(s.triangles.size());
    std::size_t n_degenerate = 0, first_degenerate = 0;
    for (std::size_t i = 0; i < s.triangles.size(); ++i) {
        const auto& t = s.triangles[i];
        bool degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
        if (!degenerate) {
            const K::Vector_3 c = CGAL::cross_product(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
            degenerate = std::sqrt(c.squared_length()) <= 1e-12 * diag * diag;
        }
        if (degenerate && n_degenerate++ == 0) first_degenerate = i;
        polys.push_back({t[0], t[1], t[2]});
    }
    if (n_degenerate > 0) {
        const auto& t = s.triangles[first_degenerate];
        bad(where, std::to_string(n_degenerate) +
                       " degenerate face(s) (zero area or a repeated vertex), the first with corners " +
                       fmt_point(pts[t[0]]) + ", " + fmt_point(pts[t[1]]) + ", " + fmt_point(pts[t[2]]) +
                       " (allowed: none; repair the mesh in the design tool)");
    }
    // Consistent orientation; CGAL duplicates the points where the soup is not a manifold.
    const std::size_t n_points = pts.size();
    const std::vector<std::vector<std::size_t>> given = polys;
    const bool manifold = PMP::orient_polygon_soup(pts, polys);
    if (!manifold || pts.size() != n_points)
        bad(where,
            "the mesh is not manifold (an edge shared by more than two faces, a vertex pinching two sheets, "
            "or faces that cannot be oriented consistently) (allowed: a manifold surface)");
    // Faces the orientation reversed (same corners, the other cyclic order); the surface as a
    // whole may be turned inside out later (outward normals), so the smaller share is the count.
    std::size_t reversed = 0;
    for (std::size_t i = 0; i < polys.size(); ++i) {
        const auto& a = given[i];
        const auto& b = polys[i];
        const bool same =
            (b[0] == a[0] && b[1] == a[1]) || (b[0] == a[1] && b[1] == a[2]) || (b[0] == a[2] && b[1] == a[0]);
        if (!same) ++reversed;
    }
    mesh m;
    PMP::polygon_soup_to_polygon_mesh(pts, polys, m);
    if (!CGAL::is_triangle_mesh(m)) PMP::triangulate_faces(m);
    std::vector<std::pair<mesh::Face_index, mesh::Face_index>> pairs;
    if (PMP::does_self_intersect(m)) {
        PMP::self_intersections(m, std::back_inserter(pairs));
        std::string at;
        if (!pairs.empty()) at = " near " + fmt_point(m.point(m.target(m.halfedge(pairs.front().first))));
        bad(where, "the mesh intersects itself (" + std::to_string(pairs.size()) + " pair(s) of faces cross" + at +
                       ") (allowed: no self-intersections)");
    }
    tri_surface out;
    out.points.reserve(m.number_of_vertices());
    std::vector<std::size_t> id(m.num_vertices(), 0);
    for (mesh::Vertex_index v : m.vertices()) {
        id[v.idx()] = out.points.size();
        const point& p = m.point(v);
        out.points.push_back({p.x(), p.y(), p.z()});
    }
    out.triangles.reserve(m.number_of_faces());
    for (mesh::Face_index f : m.faces()) {
        std::array<std::size_t, 3> t{};
        int k = 0;
        for (mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m))
            t[static_cast<std::size_t>(k++)] = id[v.idx()];
        out.triangles.push_back(t);
    }
    s = std::move(out);
    return std::min(reversed, polys.size() - reversed);
}

}  // namespace ihi::geometry
