// Hull import (hulls/README.md, "Importing a hull"; CONVENTIONS.md, "Hull geometry import"):
// the source surface is checked and oriented (geometry/mesh_import.cpp, CGAL), placed at the
// draught, trim and heel, and sliced by the water plane (plain C++ on the triangle soup here).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>

#include "geometry/channel.hpp"
#include "geometry/mesh_import.hpp"
#include "ihi/error.hpp"
#include "ihi/hull_import.hpp"
#include "ihi/units.hpp"
#include "ihi/version.hpp"

namespace ihi {
namespace {

using vec3 = std::array<double, 3>;

vec3 sub(const vec3& a, const vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
vec3 cross(const vec3& a, const vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

[[noreturn]] void bad(const std::string& where, const std::string& problem) {
    throw error(errc::invalid_input, where + ": " + problem);
}

// Sutherland-Hodgman: the part of polygon `in` with sign * (z - z0) <= 0.
std::vector<vec3> clip_z(const std::vector<vec3>& in, double z0, double sign) {
    std::vector<vec3> out;
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n; ++i) {
        const vec3& a = in[i];
        const vec3& b = in[(i + 1) % n];
        const double da = sign * (a[2] - z0), db = sign * (b[2] - z0);
        if (da <= 0) out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
            const double t = da / (da - db);
            out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), z0});
        }
    }
    return out;
}

struct wl_point {
    double x, y;
    std::size_t tri;  // triangle holding the segment from this point to the next
};

double ring_area(const std::vector<wl_point>& loop) {
    ring r;
    for (const auto& p : loop) r.push_back({p.x, p.y});
    return geometry::signed_area(r);
}

// The closed curves where the plane z = z0 cuts the surface (points on edges with one end below
// and one at or above z0). Each curve is counter-clockwise in (x, y) numbers.
std::vector<std::vector<wl_point>> slice(const tri_surface& s, double z0) {
    auto below = [&](std::size_t v) { return s.points[v][2] < z0; };
    std::unordered_map<std::uint64_t, std::size_t> edge_point;
    std::vector<vec3> pts;
    std::vector<std::array<std::size_t, 2>> links;  // per crossing point: two (segment) partners
    std::vector<std::array<std::size_t, 2>> link_tri;
    std::vector<int> nlink;
    auto crossing = [&](std::size_t a, std::size_t b) {
        // A vertex exactly on the plane (it counts as above) is its own crossing point for every
        // edge that reaches it, so that the curve has no zero-length steps.
        const std::size_t up = below(a) ? b : a;
        const std::uint64_t key = s.points[up][2] == z0
                                      ? (std::uint64_t{1} << 63) | up
                                      : (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
        auto it = edge_point.find(key);
        if (it != edge_point.end()) return it->second;
        const vec3& p = s.points[a];
        const vec3& q = s.points[b];
        const double t = (z0 - p[2]) / (q[2] - p[2]);
        pts.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), z0});
        links.push_back({0, 0});
        link_tri.push_back({0, 0});
        nlink.push_back(0);
        edge_point.emplace(key, pts.size() - 1);
        return pts.size() - 1;
    };
    for (std::size_t f = 0; f < s.triangles.size(); ++f) {
        const auto& t = s.triangles[f];
        std::size_t cut[2];
        int nc = 0;
        for (int k = 0; k < 3; ++k) {
            const std::size_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
            if (below(a) != below(b) && nc < 2) cut[nc++] = crossing(a, b);
        }
        if (nc != 2 || cut[0] == cut[1]) continue;
        for (int k = 0; k < 2; ++k) {
            const std::size_t p = cut[k], q = cut[1 - k];
            if (nlink[p] < 2) {
                links[p][static_cast<std::size_t>(nlink[p])] = q;
                link_tri[p][static_cast<std::size_t>(nlink[p])] = f;
                ++nlink[p];
            }
        }
    }
    std::vector<std::vector<wl_point>> loops;
    std::vector<bool> used(pts.size(), false);
    for (std::size_t start = 0; start < pts.size(); ++start) {
        if (used[start] || nlink[start] != 2) continue;
        std::vector<wl_point> loop;
        std::size_t prev = std::numeric_limits<std::size_t>::max(), cur = start;
        while (!used[cur]) {
            used[cur] = true;
            const int k = links[cur][0] != prev ? 0 : 1;
            const std::size_t next = links[cur][static_cast<std::size_t>(k)];
            loop.push_back({pts[cur][0], pts[cur][1], link_tri[cur][static_cast<std::size_t>(k)]});
            prev = cur;
            cur = next;
            if (nlink[cur] != 2) break;
        }
        if (loop.size() < 3) continue;
        if (ring_area(loop) < 0) {  // reverse; each point keeps the triangle of the segment that now follows it
            std::vector<wl_point> r(loop.size());
            for (std::size_t i = 0; i < loop.size(); ++i) {
                const std::size_t j = loop.size() - 1 - i;
                r[i] = {loop[j].x, loop[j].y, loop[(j + loop.size() - 1) % loop.size()].tri};
            }
            loop = std::move(r);
        }
        loops.push_back(std::move(loop));
    }
    return loops;
}

struct submerged {
    double volume = 0, mx = 0, my = 0, mz = 0;
};

// Volume and first moments of the part below z = 0 by the divergence theorem: with F = (0, 0, z)
// (div F = 1), (0, 0, x z), (0, 0, y z), (0, 0, z^2 / 2) the water-plane cap (z = 0) adds nothing,
// so only the submerged faces are integrated; the quadratic integrands are exact with the
// edge-midpoint rule.
submerged integrate_submerged(const tri_surface& s) {
    submerged r;
    for (const auto& t : s.triangles) {
        const std::vector<vec3> poly = clip_z({s.points[t[0]], s.points[t[1]], s.points[t[2]]}, 0.0, +1.0);
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
            const vec3 &a = poly[0], &b = poly[k], &c = poly[k + 1];
            const double nz_area = 0.5 * cross(sub(b, a), sub(c, a))[2];  // n_z dA of the sub-triangle
            const vec3 m[3] = {{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])},
                               {0.5 * (b[0] + c[0]), 0.5 * (b[1] + c[1]), 0.5 * (b[2] + c[2])},
                               {0.5 * (c[0] + a[0]), 0.5 * (c[1] + a[1]), 0.5 * (c[2] + a[2])}};
            for (const vec3& q : m) {
                const double w = nz_area / 3.0;
                r.volume += w * q[2];
                r.mx += w * q[0] * q[2];
                r.my += w * q[1] * q[2];
                r.mz += w * 0.5 * q[2] * q[2];
            }
        }
    }
    return r;
}

struct band_piece {
    double x, y;                                 // centroid of the piece of a face inside the band
    vec3 n_area;                                 // unit outward normal x area of the piece
    std::vector<std::array<double, 2>> corners;  // its vertices (x, y)
};

struct node_out {
    double x, y, psi;
};

// Resamples a chain (stem -> stern) to about `segments` segments, keeping corners (turns of more
// than 15 degrees at least 0.2 % of `length` from another kept point), equally spaced in arc
// length between them, and takes psi at each node from the band pieces (hulls/README.md).
std::vector<node_out> resample_side(const std::vector<wl_point>& chain, const tri_surface& s,
                                    const std::vector<band_piece>& pieces, int segments, double length, double band,
                                    double outward_sign) {
    const std::size_t n = chain.size();
    std::vector<double> arc(n, 0.0);
    for (std::size_t i = 1; i < n; ++i)
        arc[i] = arc[i - 1] + std::hypot(chain[i].x - chain[i - 1].x, chain[i].y - chain[i - 1].y);
    const double total = arc.back();
    std::vector<std::size_t> keep{0};
    const double min_gap = 0.002 * length;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const double ax = chain[i].x - chain[i - 1].x, ay = chain[i].y - chain[i - 1].y;
        const double bx = chain[i + 1].x - chain[i].x, by = chain[i + 1].y - chain[i].y;
        const double turn = std::abs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
        if (turn > units::deg_to_rad(15.0) && arc[i] - arc[keep.back()] >= min_gap && total - arc[i] >= min_gap)
            keep.push_back(i);
    }
    keep.push_back(n - 1);
    // Node arc positions and corner flags.
    std::vector<double> s_node;
    std::vector<bool> corner;
    for (std::size_t k = 0; k + 1 < keep.size(); ++k) {
        const double a = arc[keep[k]], b = arc[keep[k + 1]];
        const int m = std::max(1, static_cast<int>(std::lround(segments * (b - a) / total)));
        for (int j = 0; j < m; ++j) {
            s_node.push_back(a + (b - a) * j / m);
            corner.push_back(j == 0 && k > 0);
        }
    }
    s_node.push_back(total);
    corner.push_back(false);
    auto point_at = [&](double sa, std::size_t& seg) {
        seg = static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), sa) - arc.begin());
        seg = std::min(std::max<std::size_t>(seg, 1), n - 1) - 1;
        const double len = arc[seg + 1] - arc[seg];
        const double t = len > 0 ? (sa - arc[seg]) / len : 0.0;
        return std::array<double, 2>{chain[seg].x + t * (chain[seg + 1].x - chain[seg].x),
                                     chain[seg].y + t * (chain[seg + 1].y - chain[seg].y)};
    };
    // Each piece is spread over the stretch of waterline it spans (around the nearest point of its
    // centroid on the chain) and shared by the nodes there with linear (hat) weights; a corner
    // node takes only the stretch before it.
    const std::size_t nn = s_node.size();
    std::vector<vec3> sum(nn, {0.0, 0.0, 0.0});
    const double min_spacing = total / static_cast<double>(std::max<std::size_t>(nn - 1, 1));
    std::vector<double> keep_arc;
    for (std::size_t kk : keep) keep_arc.push_back(arc[kk]);
    for (const band_piece& p : pieces) {
        double best = std::numeric_limits<double>::infinity(), best_s = 0.0;
        std::size_t best_seg = 0;
        // Nearest segment, with a penalty of up to 2 band heights for a horizontal normal that
        // disagrees with the segment's, so that near a sharp corner (a transom) a piece goes to
        // the face it belongs to rather than to the other face's stretch.
        const double nh = std::hypot(p.n_area[0], p.n_area[1]);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const double ex = chain[i + 1].x - chain[i].x, ey = chain[i + 1].y - chain[i].y;
            const double l2 = ex * ex + ey * ey;
            double t = l2 > 0 ? ((p.x - chain[i].x) * ex + (p.y - chain[i].y) * ey) / l2 : 0.0;
            t = std::clamp(t, 0.0, 1.0);
            const double dx = chain[i].x + t * ex - p.x, dy = chain[i].y + t * ey - p.y;
            double d2 = std::sqrt(dx * dx + dy * dy);
            if (nh > 0 && l2 > 0) {
                const double c = outward_sign * (ey * p.n_area[0] - ex * p.n_area[1]) / (std::sqrt(l2) * nh);
                d2 += band * (1.0 - c);
            }
            if (d2 < best) {
                best = d2;
                best_s = arc[i] + t * (arc[i + 1] - arc[i]);
                best_seg = i;
            }
        }
        // The stretch of waterline the piece spans: its corners along the local tangent.
        const double ex = chain[best_seg + 1].x - chain[best_seg].x, ey = chain[best_seg + 1].y - chain[best_seg].y;
        const double el = std::hypot(ex, ey);
        double lo = 0.0, hi = 0.0;
        if (el > 0)
            for (const auto& c : p.corners) {
                const double u = ((c[0] - p.x) * ex + (c[1] - p.y) * ey) / el;
                lo = std::min(lo, u);
                hi = std::max(hi, u);
            }
        // A piece stays on its smooth stretch: between the corners around its centroid.
        const std::size_t kb =
            static_cast<std::size_t>(std::upper_bound(keep.begin(), keep.end(), best_seg) - keep.begin());
        const double st_lo = keep_arc[std::clamp<std::size_t>(kb, 1, keep_arc.size() - 1) - 1];
        const double st_hi = keep_arc[std::clamp<std::size_t>(kb, 1, keep_arc.size() - 1)];
        const int m = std::clamp(static_cast<int>(std::ceil(2.0 * (hi - lo) / min_spacing)), 1, 400);
        for (int q = 0; q < m; ++q) {
            const double sq = std::clamp(best_s + lo + (hi - lo) * (q + 0.5) / m, st_lo, st_hi);
            // Hat weights between the two nodes around sq; across a corner node the piece belongs
            // to the stretch after it only.
            std::size_t j =
                static_cast<std::size_t>(std::upper_bound(s_node.begin(), s_node.end(), sq) - s_node.begin());
            j = std::clamp<std::size_t>(j, 1, nn - 1);  // sq in [s_node[j-1], s_node[j]]
            const double span = s_node[j] - s_node[j - 1];
            double t = span > 0 ? std::clamp((sq - s_node[j - 1]) / span, 0.0, 1.0) : 0.0;
            if (corner[j - 1] && st_lo >= s_node[j - 1] - 1e-12 * total) t = 1.0;
            for (int k = 0; k < 3; ++k) {
                sum[j - 1][static_cast<std::size_t>(k)] += (1.0 - t) * p.n_area[static_cast<std::size_t>(k)] / m;
                sum[j][static_cast<std::size_t>(k)] += t * p.n_area[static_cast<std::size_t>(k)] / m;
            }
        }
    }
    std::vector<node_out> out;
    for (std::size_t i = 0; i < nn; ++i) {
        std::size_t seg = 0;
        // The node's own face for nodes without band pieces (a coarse mesh): the segment before
        // a corner or the stern, after the stem.
        const double probe =
            i == 0 ? std::min(s_node[0] + 1e-9 * total, total) : std::max(s_node[i] - 1e-9 * total, 0.0);
        const auto xy = point_at(s_node[i], seg);
        vec3 nrm = sum[i];
        if (norm(nrm) == 0.0) {
            std::size_t fseg = 0;
            (void)point_at(probe, fseg);
            const auto& t = s.triangles[chain[fseg].tri];
            nrm = cross(sub(s.points[t[1]], s.points[t[0]]), sub(s.points[t[2]], s.points[t[0]]));
        }
        double psi = std::atan2(std::hypot(nrm[0], nrm[1]), std::abs(nrm[2]));
        psi = std::clamp(psi, units::deg_to_rad(1.0), units::pi / 2.0);
        out.push_back({xy[0], xy[1], psi});
    }
    out.front().y = 0.0;
    out.back().y = 0.0;
    return out;
}

// Body plan: segments where the planes x = const cut the surface, starboard half.
std::vector<hull_section> sections(const tri_surface& s, double x0, double x1, int stations, double k) {
    std::vector<hull_section> out;
    for (int i = 0; i < stations; ++i) {
        const double xc = x0 + (x1 - x0) * (i + 0.5) / stations;
        hull_section sec;
        sec.x = xc * k;
        for (const auto& t : s.triangles) {
            vec3 cut[2];
            int nc = 0;
            for (int e = 0; e < 3; ++e) {
                const vec3& a = s.points[t[static_cast<std::size_t>(e)]];
                const vec3& b = s.points[t[static_cast<std::size_t>((e + 1) % 3)]];
                if ((a[0] < xc) != (b[0] < xc) && nc < 2) {
                    const double u = (xc - a[0]) / (b[0] - a[0]);
                    cut[nc++] = {xc, a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])};
                }
            }
            if (nc != 2 || (cut[0][1] < 0 && cut[1][1] < 0)) continue;
            for (int e = 0; e < 2; ++e)  // keep the starboard part (y >= 0)
                if (cut[e][1] < 0) {
                    const vec3& o = cut[1 - e];
                    const double u = o[1] / (o[1] - cut[e][1]);
                    cut[e] = {xc, 0.0, o[2] + u * (cut[e][2] - o[2])};
                }
            sec.segments.push_back({cut[0][1] * k, cut[0][2] * k, cut[1][1] * k, cut[1][2] * k});
        }
        out.push_back(std::move(sec));
    }
    return out;
}

void check_options(const hull_import_options& o) {
    (void)length_unit_m(o.units);
    auto range = [](const char* flag, double v, double lo, double hi, const char* unit) {
        if (!(v >= lo && v <= hi))
            bad(flag, fmt::format("{:g} is out of range (allowed: [{:g}, {:g}] {})", v, lo, hi, unit));
    };
    if (!(o.draught > 0.0 && std::isfinite(o.draught)))
        bad("--draught-m", fmt::format("{:g} is out of range (allowed: > 0 m)", o.draught));
    range("--trim-deg", units::rad_to_deg(o.trim), -20.0, 20.0, "deg");
    range("--heel-deg", units::rad_to_deg(o.heel), -30.0, 30.0, "deg");
    range("--scale-ratio", o.scale_ratio, 1.0, 1000.0, "");
    range("--source-scale-ratio", o.source_scale_ratio, 1.0, 1000.0, "");
    if (o.scale_ratio * o.source_scale_ratio > 1000.0)
        bad("--source-scale-ratio",
            fmt::format("{:g} x --scale-ratio {:g} = {:g} is out of range (allowed: a written scale ratio <= 1000)",
                        o.source_scale_ratio, o.scale_ratio, o.scale_ratio * o.source_scale_ratio));
    range("--density-kgpm3", o.density, 500.0, 2000.0, "kg/m^3");
    range("--segments", o.segments, 8, 2000, "");
    range("--band-m", o.band_height, 0.0, 1e4, "m");
    range("--gyration-radius-rel", o.gyration_radius_rel, 0.05, 0.5, "");
    range("--yaw-inertia-kgm2", o.yaw_inertia, 0.0, 1e16, "kg m^2");
}

}  // namespace

double length_unit_m(const std::string& units) {
    if (units == "m") return 1.0;
    if (units == "mm") return 0.001;
    if (units == "cm") return 0.01;
    if (units == "in") return 0.0254;
    if (units == "ft") return 0.3048;
    bad("--units", fmt::format("'{}' (allowed: m, mm, cm, in, ft)", units));
}

hull_import_result import_hull_surface(const tri_surface& source, const std::string& where,
                                       const hull_import_options& o, int body_plan_stations) {
    check_options(o);
    tri_surface s = source;
    if (const double unit = length_unit_m(o.units); unit != 1.0)  // to metres, once, before anything else
        for (auto& p : s.points)
            for (double& c : p) c *= unit;
    const std::size_t flipped = geometry::check_and_orient(s, where);
    hull_import_result res;
    if (flipped > 0)
        res.warnings.push_back(
            fmt::format("{} of {} face(s) faced the other way from their neighbours and were "
                        "re-oriented (check the mesh's normals in the design tool)",
                        flipped, source.triangles.size()));
    res.triangles = s.triangles.size();
    // Placement (CONVENTIONS.md): the source frame is x forward, y to port, z up. The water plane
    // passes through P_ref = (x_ref, 0, z_keel + T), x_ref the middle of the source's x extent,
    // z_keel its lowest point; heel (about x, starboard down), then trim (about y, bow up), then
    // the yaw that puts the centre plane's trace on the water plane along x. Result: x forward,
    // y to starboard, z up from the water plane.
    double xmin = 1e300, xmax = -1e300, zmin = 1e300;
    for (const auto& p : s.points) {
        xmin = std::min(xmin, p[0]);
        xmax = std::max(xmax, p[0]);
        zmin = std::min(zmin, p[2]);
    }
    res.source_length = xmax - xmin;
    const double x_ref = 0.5 * (xmin + xmax), z_ref = zmin + o.draught;
    const double cf = std::cos(o.heel), sf = std::sin(o.heel), ct = std::cos(o.trim), st = std::sin(o.trim);
    const double gamma = -std::atan2(sf * st, cf), cg = std::cos(gamma), sg = std::sin(gamma);
    std::vector<vec3> original = s.points;
    for (auto& p : s.points) {
        double x = p[0] - x_ref, y = p[1], z = p[2] - z_ref;
        const double y1 = y * cf - z * sf, z1 = y * sf + z * cf;      // heel
        const double x2 = x * ct - z1 * st, z2 = x * st + z1 * ct;    // trim
        const double x3 = x2 * cg - y1 * sg, y3 = x2 * sg + y1 * cg;  // yaw
        p = {x3 + x_ref, -y3, z2};
    }
    // Watertight below the waterline: every edge with an end below the water plane has two faces.
    {
        std::unordered_map<std::uint64_t, int> count;
        count.reserve(3 * s.triangles.size());
        for (const auto& t : s.triangles)
            for (int k = 0; k < 3; ++k) {
                const std::size_t a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
                ++count[(static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b)];
            }
        const double tol = 1e-9 * res.source_length;
        std::size_t holes = 0;
        vec3 at{};
        for (const auto& [key, c] : count) {
            if (c != 1) continue;
            const std::size_t a = static_cast<std::size_t>(key >> 32), b = static_cast<std::size_t>(key & 0xffffffffu);
            if (std::min(s.points[a][2], s.points[b][2]) < -tol) {
                if (holes++ == 0) at = original[s.points[a][2] < s.points[b][2] ? a : b];
            }
        }
        if (holes > 0)
            bad(where, fmt::format(
                           "the mesh is not watertight below the waterline: {} open (boundary) edge(s) below the water "
                           "plane at draught {:g} m, e.g. at ({:.6g}, {:.6g}, {:.6g}) (allowed: a surface closed below "
                           "the waterline; it may be open above it)",
                           holes, o.draught, at[0], at[1], at[2]));
    }
    // Outward orientation from the sign of the submerged volume.
    submerged sub_int = integrate_submerged(s);
    if (sub_int.volume < 0) {
        for (auto& t : s.triangles) std::swap(t[1], t[2]);
        sub_int = integrate_submerged(s);
    }
    std::vector<std::vector<wl_point>> loops = slice(s, 0.0);
    if (loops.empty())
        bad(where,
            fmt::format(
                "the water plane at draught {:g} m does not cut the mesh (it spans {:g} m above its lowest point) "
                "(allowed: a draught that cuts the hull)",
                o.draught, [&] {
                    double zmax = -1e300;
                    for (const auto& p : original) zmax = std::max(zmax, p[2]);
                    return zmax - zmin;
                }()));
    if (loops.size() > 1)
        bad(where,
            fmt::format(
                "{} separate waterline loops at draught {:g} m (e.g. a catamaran, or a bulb or appendage piercing "
                "the water plane): not supported (allowed: one waterline loop)",
                loops.size(), o.draught));
    std::vector<wl_point> loop = std::move(loops.front());
    double lx0 = 1e300, lx1 = -1e300, ly0 = 1e300, ly1 = -1e300;
    for (const auto& p : loop) {
        lx0 = std::min(lx0, p.x);
        lx1 = std::max(lx1, p.x);
        ly0 = std::min(ly0, p.y);
        ly1 = std::max(ly1, p.y);
    }
    const double L_src = lx1 - lx0, k = 1.0 / o.scale_ratio;
    // --scale-ratio makes a model (model ice, tank water) of a full-scale source; it is no unit
    // conversion. A source longer than any ship, or a model shorter than any tank model, is
    // almost always a mesh in other units scaled by mistake.
    if (o.scale_ratio != 1.0 && L_src > 400.0)
        bad("--scale-ratio",
            fmt::format(
                "{:g}: the waterline is {:.6g} m long as read in {} (longer than any ship, 400 m), so the mesh "
                "is probably not in {}; --scale-ratio makes a 1:{:g} model with model ice and tank water, it "
                "does not convert units (allowed: --units m|mm|cm|in|ft for the mesh's units, and --scale-ratio "
                "only to make a model of a full-scale ship)",
                o.scale_ratio, L_src, o.units, o.units, o.scale_ratio));
    if (o.scale_ratio != 1.0 && L_src * k < 0.3)
        bad("--scale-ratio",
            fmt::format("{:g}: the model would be {:.4g} m long, shorter than any tank model (0.3 m) (allowed: a "
                        "ratio that leaves 0.3 m or more; for a mesh that is not in metres give --units mm|cm|in|ft "
                        "instead)",
                        o.scale_ratio, L_src * k));
    if (L_src * k > 500.0)
        bad(where,
            fmt::format(
                "the waterline is {:.6g} m long as read (the mesh is taken to be in {}): are its units millimetres "
                "or inches? (allowed: up to 500 m; give --units mm, cm, in or ft)",
                L_src * k, o.units == "m" ? "metres" : o.units));
    if (L_src * k > 400.0 || L_src * k < 0.3)
        res.warnings.push_back(fmt::format(
            "the waterline is {:.6g} m long as read (the mesh is taken to be in {}): check the mesh's units "
            "(--units)",
            L_src * k, o.units == "m" ? "metres" : o.units));
    // Split at the centre plane: stem = foremost crossing, stern = aftmost.
    const double tol = 1e-9 * L_src;
    std::vector<wl_point> aug;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const wl_point& a = loop[i];
        const wl_point& b = loop[(i + 1) % loop.size()];
        aug.push_back(a);
        if ((a.y > tol && b.y < -tol) || (a.y < -tol && b.y > tol)) {
            const double t = a.y / (a.y - b.y);
            aug.push_back({a.x + t * (b.x - a.x), 0.0, a.tri});
        }
    }
    std::vector<std::size_t> cross_at;
    for (std::size_t i = 0; i < aug.size(); ++i)
        if (std::abs(aug[i].y) <= tol && (cross_at.empty() || cross_at.back() + 1 != i)) cross_at.push_back(i);
    if (cross_at.size() >= 2 && cross_at.front() == 0 && std::abs(aug.back().y) <= tol)
        cross_at.erase(cross_at.begin());
    if (cross_at.size() < 2)
        bad(where,
            "the waterline does not cross the centre plane y = 0 (is the mesh centred on its plane of symmetry?) "
            "(allowed: a waterline crossing y = 0 at the stem and the stern)");
    if (cross_at.size() > 2)
        bad(where,
            fmt::format("the waterline crosses the centre plane y = 0 {} times (allowed: 2, at the stem and the stern)",
                        cross_at.size()));
    std::size_t i_stem = cross_at[0], i_stern = cross_at[1];
    if (aug[i_stem].x < aug[i_stern].x) std::swap(i_stem, i_stern);
    const std::size_t na = aug.size();
    std::vector<wl_point> sb, pt;
    for (std::size_t i = i_stem;; i = (i + 1) % na) {
        sb.push_back(aug[i]);
        if (i == i_stern) break;
    }
    for (std::size_t i = i_stem;; i = (i + na - 1) % na) {
        wl_point q = aug[i];
        q.tri = aug[(i + na - 1) % na].tri;  // the segment from q towards the stern on this side
        pt.push_back(q);
        if (i == i_stern) break;
    }
    // Band pieces: the faces within band_height of the water plane.
    const double h = o.band_height > 0 ? o.band_height : 0.01 * L_src;
    res.band_height = h;
    std::vector<band_piece> pieces_sb, pieces_pt;
    for (const auto& t : s.triangles) {
        const vec3 n = cross(sub(s.points[t[1]], s.points[t[0]]), sub(s.points[t[2]], s.points[t[0]]));
        const double nl = norm(n);
        if (nl == 0.0) continue;
        double zlo = 1e300, zhi = -1e300;
        for (std::size_t v : t) {
            zlo = std::min(zlo, s.points[v][2]);
            zhi = std::max(zhi, s.points[v][2]);
        }
        if (zlo > h || zhi < -h) continue;
        const std::vector<vec3> poly =
            clip_z(clip_z({s.points[t[0]], s.points[t[1]], s.points[t[2]]}, h, +1.0), -h, -1.0);
        if (poly.size() < 3) continue;
        double area = 0, cx = 0, cy = 0;
        for (std::size_t q = 1; q + 1 < poly.size(); ++q) {
            const double a = 0.5 * norm(cross(sub(poly[q], poly[0]), sub(poly[q + 1], poly[0])));
            area += a;
            cx += a * (poly[0][0] + poly[q][0] + poly[q + 1][0]) / 3.0;
            cy += a * (poly[0][1] + poly[q][1] + poly[q + 1][1]) / 3.0;
        }
        if (area <= 0) continue;
        band_piece piece{cx / area, cy / area, {n[0] / nl * area, n[1] / nl * area, n[2] / nl * area}, {}};
        for (const vec3& q : poly) piece.corners.push_back({q[0], q[1]});
        if (piece.y >= -tol) pieces_sb.push_back(piece);
        if (piece.y <= tol) pieces_pt.push_back(piece);
    }
    // Outward normal of a segment with unit tangent t: (t_y, -t_x) on the counter-clockwise
    // starboard chain, (-t_y, t_x) on the port chain (traversed clockwise, stem to stern).
    std::vector<node_out> nsb = resample_side(sb, s, pieces_sb, o.segments, L_src, h, +1.0);
    std::vector<node_out> npt = resample_side(pt, s, pieces_pt, o.segments, L_src, h, -1.0);
    // Mass properties.
    res.volume = sub_int.volume * k * k * k;
    const double xb = sub_int.mx / sub_int.volume, yb = sub_int.my / sub_int.volume, zb = sub_int.mz / sub_int.volume;
    res.centre_of_buoyancy_y = yb * k;
    res.centre_of_buoyancy_z = zb * k;
    res.lcg = xb * k;
    res.waterplane_area = ring_area(loop) * k * k;
    hull_def& hd = res.hull;
    hd.name = o.name;
    hd.scale = k / o.source_scale_ratio;
    hd.length = L_src * k;
    hd.beam = (ly1 - ly0) * k;
    hd.draught = o.draught * k;
    hd.mass = o.density * res.volume;
    hd.yaw_inertia = o.yaw_inertia > 0 ? o.yaw_inertia : hd.mass * std::pow(o.gyration_radius_rel * hd.length, 2);
    for (const auto& q : nsb) hd.starboard.push_back({(q.x - xb) * k, q.y * k, q.psi});
    // The port side is written only where it is not the mirror of the starboard side (within
    // 1e-4 L and 0.5 deg: a mirrored mesh triangulated differently on the two sides).
    bool mirror = nsb.size() == npt.size() && o.heel == 0.0;
    for (std::size_t i = 0; mirror && i < nsb.size(); ++i)
        mirror = std::hypot(nsb[i].x - npt[i].x, nsb[i].y + npt[i].y) <= 1e-4 * L_src &&
                 std::abs(nsb[i].psi - npt[i].psi) <= units::deg_to_rad(0.5);
    if (!mirror)
        for (const auto& q : npt) hd.port.push_back({(q.x - xb) * k, q.y * k, q.psi});
    // Stem: phi from psi and alpha of the first segment (tan psi = tan phi / sin alpha); stern: psi
    // of the last node (the transom's slope for a transom stern).
    {
        const hull_node &a = hd.starboard[0], &b = hd.starboard[1];
        res.entrance_angle = std::atan2(std::abs(b.y - a.y), std::abs(b.x - a.x));
        res.stem_angle = std::atan(std::tan(a.psi) * std::sin(res.entrance_angle));
        res.stern_angle = hd.starboard.back().psi;
    }
    validate_hull(hd, where);
    if (body_plan_stations > 0) res.sections = sections(s, lx0, lx1, body_plan_stations, k);
    for (auto& sec : res.sections) sec.x -= xb * k;
    return res;
}

namespace {

hull_import_result finish_import(hull_import_result r, const std::string& path, const std::string& kind,
                                 const hull_import_options& o) {
    const std::string file = std::filesystem::path(path).filename().string();
    if (r.hull.name.empty()) r.hull.name = std::filesystem::path(path).stem().string();
    const std::string sha = file_sha256(path);
    r.hull.provenance = fmt::format(
        "imported by ihi {} from {} '{}' (sha256 {}) at draught {:g} m, trim {:g} deg, heel {:g} deg, "
        "scale ratio {:g}{}, water {:g} kg/m^3{}",
        library_version(), kind == "mesh" ? "surface mesh" : "offsets table", file, sha, o.draught,
        units::rad_to_deg(o.trim), units::rad_to_deg(o.heel), o.scale_ratio,
        o.source_scale_ratio != 1.0 ? fmt::format(" (source itself at 1:{:g})", o.source_scale_ratio) : "", o.density,
        o.units != "m" ? fmt::format(", source in {}", o.units) : "");
    r.hull.source.kind = kind;
    r.hull.source.file = path;
    r.hull.source.sha256 = sha;
    r.hull.source.draught = o.draught;
    r.hull.source.trim = o.trim;
    r.hull.source.heel = o.heel;
    r.hull.source.scale_ratio = o.scale_ratio;
    r.hull.source.source_scale_ratio = o.source_scale_ratio;
    r.hull.source.band_height = r.band_height;
    r.hull.source.units = o.units;
    return r;
}

}  // namespace

hull_import_result import_hull_mesh(const std::string& path, const hull_import_options& o, int body_plan_stations) {
    const tri_surface s = geometry::read_mesh_file(path);
    return finish_import(import_hull_surface(s, path, o, body_plan_stations), path, "mesh", o);
}

hull_import_result import_hull_offsets(const std::string& path, const hull_import_options& o, int body_plan_stations) {
    const tri_surface s = offsets_surface(path);
    return finish_import(import_hull_surface(s, path, o, body_plan_stations), path, "offsets", o);
}

}  // namespace ihi
