// Hull import from surface meshes and offsets tables (hulls/README.md, "Importing a hull").
// The meshes are generated here; every expected number is derived by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "hull_shape.hpp"
#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;
namespace fs = std::filesystem;

namespace {

using pt = std::array<double, 3>;

// Writes polygons as OFF (any polygon size; CGAL triangulates them).
std::string write_off(const fs::path& path, const std::vector<pt>& v, const std::vector<std::vector<std::size_t>>& f) {
    std::ofstream o(path);
    o.precision(17);
    o << "OFF\n" << v.size() << " " << f.size() << " 0\n";
    for (const auto& p : v) o << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const auto& q : f) {
        o << q.size();
        for (auto i : q) o << " " << i;
        o << "\n";
    }
    return path.string();
}

// Box [x0, x0 + L] x [y0 - B/2, y0 + B/2] x [z0, z0 + D] as 6 quads; `skip` drops faces by index
// (0 bottom, 1 deck, 2..5 sides).
void add_box(std::vector<pt>& v, std::vector<std::vector<std::size_t>>& f, double L, double B, double D, double x0 = 0,
             double y0 = 0, double z0 = 0, std::vector<int> skip = {}) {
    const std::size_t b = v.size();
    for (int k = 0; k < 8; ++k)
        v.push_back({x0 + ((k & 1) ? L : 0.0), y0 + ((k & 2) ? B / 2 : -B / 2), z0 + ((k & 4) ? D : 0.0)});
    const std::vector<std::vector<std::size_t>> q = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int i = 0; i < 6; ++i) {
        if (std::find(skip.begin(), skip.end(), i) != skip.end()) continue;
        std::vector<std::size_t> g;
        for (auto j : q[static_cast<std::size_t>(i)]) g.push_back(b + j);
        f.push_back(g);
    }
}

std::string box_file(const fs::path& dir, double L = 10, double B = 2, double D = 2, std::vector<int> skip = {}) {
    std::vector<pt> v;
    std::vector<std::vector<std::size_t>> f;
    add_box(v, f, L, B, D, 0, 0, 0, std::move(skip));
    return write_off(dir / "box.off", v, f);
}

hull_import_options at(double T) {
    hull_import_options o;
    o.draught = T;
    o.density = 1000.0;
    return o;
}

double deg(double r) { return units::rad_to_deg(r); }

std::string import_error(const std::string& path, const hull_import_options& o) {
    try {
        import_hull_mesh(path, o);
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_input) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error for " << path;
    return "";
}

// Distance from (x, y) to a polyline, and psi linearly interpolated at the nearest point.
std::pair<double, double> nearest(const std::vector<hull_node>& line, double x, double y) {
    double best = 1e300, psi = 0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const auto& a = line[i];
        const auto& b = line[i + 1];
        const double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
        const double t = l2 > 0 ? std::clamp(((x - a.x) * ex + (y - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
        const double d = std::hypot(a.x + t * ex - x, a.y + t * ey - y);
        if (d < best) {
            best = d;
            psi = a.psi + t * (b.psi - a.psi);
        }
    }
    return {best, psi};
}

// Compares an imported waterline with a reference (both node frames shifted to the stem).
// Nodes within `skip_aft` of the stern end (a transom's sharp edge) are left out of the psi check.
void expect_same_waterline(const hull_def& got, const hull_def& ref, double pos_tol_rel, double psi_tol_deg,
                           double skip_aft = 0.0, double skip_fore = 0.0) {
    const double dx = ref.starboard.front().x - got.starboard.front().x;
    const double x_stern = ref.starboard.back().x, x_stem = ref.starboard.front().x;
    double worst_d = 0, worst_psi = 0;
    for (const auto& n : got.starboard) {
        const auto [d, psi] = nearest(ref.starboard, n.x + dx, n.y);
        worst_d = std::max(worst_d, d);
        if (n.x + dx > x_stern + skip_aft && n.x + dx < x_stem - skip_fore)
            worst_psi = std::max(worst_psi, std::abs(deg(n.psi - psi)));
    }
    for (const auto& n : ref.starboard) worst_d = std::max(worst_d, nearest(got.starboard, n.x - dx, n.y).first);
    EXPECT_LE(worst_d, pos_tol_rel * ref.length) << "node positions";
    EXPECT_LE(worst_psi, psi_tol_deg) << "psi";
    EXPECT_NEAR(got.length, ref.length, pos_tol_rel * ref.length);
    EXPECT_NEAR(got.beam, ref.beam, pos_tol_rel * ref.length);
}

}  // namespace

TEST(HullImport, BoxBargeIsExact) {
    // Box L 10 x B 2 x D 2 m at T = 1 m: V = L B T = 20 m^3, centre of buoyancy at mid-length
    // (x = 5 m in the source) and T/2 below the water plane, waterplane L B = 20 m^2, psi = 90 deg.
    const fs::path dir = test::test_dir("box");
    const hull_import_result r = import_hull_mesh(box_file(dir), at(1.0));
    EXPECT_NEAR(r.volume, 20.0, 1e-9);
    EXPECT_NEAR(r.hull.mass, 20000.0, 1e-6);
    EXPECT_NEAR(r.lcg, 5.0, 1e-9);
    EXPECT_NEAR(r.centre_of_buoyancy_y, 0.0, 1e-9);
    EXPECT_NEAR(r.centre_of_buoyancy_z, -0.5, 1e-9);
    EXPECT_NEAR(r.waterplane_area, 20.0, 1e-9);
    EXPECT_NEAR(r.hull.length, 10.0, 1e-12);
    EXPECT_NEAR(r.hull.beam, 2.0, 1e-12);
    EXPECT_NEAR(r.hull.draught, 1.0, 1e-12);
    EXPECT_NEAR(r.hull.yaw_inertia, 20000.0 * std::pow(0.25 * 10.0, 2), 1e-6);  // m (0.25 L)^2
    EXPECT_TRUE(r.hull.port.empty()) << "a symmetric hull is written as the starboard side only";
    for (const auto& n : r.hull.starboard) EXPECT_NEAR(deg(n.psi), 90.0, 1e-9);
    EXPECT_NEAR(r.hull.starboard.front().x, 5.0, 1e-12);  // stem, from the centre of buoyancy
    EXPECT_NEAR(r.hull.starboard.back().x, -5.0, 1e-12);
    EXPECT_NEAR(deg(r.stem_angle), 90.0, 1e-9);
    EXPECT_NE(r.hull.provenance.find(file_sha256(dir / "box.off")), std::string::npos);
    EXPECT_NE(r.hull.provenance.find("draught 1 m"), std::string::npos);
}

TEST(HullImport, TrimByTheSternMovesTheWaterlineAsByHand) {
    // Box L 10, B 2, T 1 at trim theta = 2 deg by the stern about P_ref = (5, 0, T): in the box the
    // water is at d(x) = T - (x - 5) tan(theta), so the volume stays L B T, the waterline runs
    // between the end faces at d(0) = T + 5 tan(theta) and d(10) = T - 5 tan(theta): in the level
    // frame its length is L / cos(theta). Centre of buoyancy in the box: x_B = 5 - tan(theta) L^2 /
    // (12 T), z_B = T/2 + tan^2(theta) L^2 / (24 T); rotated bow up about P_ref, the level x is
    // 5 + (x_B - 5) cos(theta) - (z_B - T) sin(theta).
    const fs::path dir = test::test_dir("trim");
    const double th = units::deg_to_rad(2.0), L = 10, T = 1;
    hull_import_options o = at(T);
    o.trim = th;
    const hull_import_result r = import_hull_mesh(box_file(dir), o);
    EXPECT_NEAR(r.volume, 20.0, 1e-9);
    EXPECT_NEAR(r.hull.length, L / std::cos(th), 1e-9);
    const double xb = 5 - std::tan(th) * L * L / (12 * T), zb = T / 2 + std::pow(std::tan(th) * L, 2) / (24 * T);
    EXPECT_NEAR(r.lcg, 5 + (xb - 5) * std::cos(th) - (zb - T) * std::sin(th), 1e-9);
    EXPECT_LT(r.lcg, 5.0 - 0.25) << "trim by the stern moves the centre of buoyancy aft";
    // The box sides are vertical in the ship and stay vertical across (psi 90); the end faces lean
    // by the trim angle (psi 88 deg at both ends).
    for (const auto& n : r.hull.starboard) {
        const bool on_end = n.y < 1.0 - 1e-9 || n.x + r.lcg > 5 + 5 / std::cos(th) - 1e-9;
        EXPECT_NEAR(deg(n.psi), on_end ? 88.0 : 90.0, 1e-9) << n.x << " " << n.y;
    }
    // The ends lean by the trim angle: the level waterline's stem is 5/cos(theta) ahead of P_ref.
    EXPECT_NEAR(r.hull.starboard.front().x + r.lcg, 5 + 5 / std::cos(th), 1e-9);
}

TEST(HullImport, WedgeBowBargeHasTheStemAndEntranceAngles) {
    // Parallel box B = 2 m, x in [0, x_k], and a wedge bow whose two plane faces have the waterline
    // half-angle alpha = 30 deg and stem angle phi = 25 deg; the stem is at x_s = 8 m on the
    // waterline T = 0.5 m (deck D = 1 m). On the bow plane tan(psi) = tan(phi) / sin(alpha)
    // (docs/model.md §1.4) = 0.46631 / 0.5: psi = 43.00 deg. Stem line x_st(z) = x_s + (z - T)/tan(phi),
    // knuckle x_k(z) = x_st(z) - (B/2)/tan(alpha). Section area at height z:
    // A(z) = B x_k(z) + (B/2)^2 / tan(alpha); V = int_0^T A dz = T (B x_s - (B/2)^2/tan(alpha)) -
    // B T^2 / (2 tan(phi)) = 6.5978 m^3; the first moment M(z) = B x_k^2 / 2 + (B/2) c (x_k + c/3),
    // c = (B/2)/tan(alpha), is quadratic in z: Simpson's rule integrates it exactly.
    const double B = 2, T = 0.5, D = 1, xs = 8, al = units::deg_to_rad(30), ph = units::deg_to_rad(25);
    auto xst = [&](double z) { return xs + (z - T) / std::tan(ph); };
    auto xk = [&](double z) { return xst(z) - (B / 2) / std::tan(al); };
    std::vector<pt> v;
    for (double z : {0.0, D}) {
        v.push_back({0, -B / 2, z});
        v.push_back({xk(z), -B / 2, z});
        v.push_back({xst(z), 0, z});
        v.push_back({xk(z), B / 2, z});
        v.push_back({0, B / 2, z});
    }
    const std::vector<std::vector<std::size_t>> f = {{0, 4, 3, 2, 1}, {5, 6, 7, 8, 9}, {0, 1, 6, 5}, {1, 2, 7, 6},
                                                     {2, 3, 8, 7},    {3, 4, 9, 8},    {4, 0, 5, 9}};
    const fs::path dir = test::test_dir("wedge");
    const hull_import_result r = import_hull_mesh(write_off(dir / "wedge.off", v, f), at(T));
    const double c = (B / 2) / std::tan(al);
    const double V = T * (B * xs - (B / 2) * (B / 2) / std::tan(al)) - B * T * T / (2 * std::tan(ph));
    auto M = [&](double z) { return B * xk(z) * xk(z) / 2 + (B / 2) * c * (xk(z) + c / 3); };
    const double Mx = T / 6 * (M(0) + 4 * M(T / 2) + M(T));
    EXPECT_NEAR(V, 6.5978, 1e-4);
    EXPECT_NEAR(r.volume, V, 1e-9);
    EXPECT_NEAR(r.lcg, Mx / V, 1e-9);
    EXPECT_NEAR(r.hull.length, xs, 1e-9);
    EXPECT_NEAR(r.hull.beam, B, 1e-9);
    const double psi_bow = deg(std::atan(std::tan(ph) / std::sin(al)));
    EXPECT_NEAR(psi_bow, 43.00, 0.01);
    EXPECT_NEAR(deg(r.stem_angle), 25.0, 1e-6);
    EXPECT_NEAR(deg(r.entrance_angle), 30.0, 1e-6);
    int n_bow = 0, n_side = 0;
    for (const auto& n : r.hull.starboard) {
        const double x = n.x + r.lcg;  // source x
        if (x > xk(T) - 1e-9) {        // bow, including the knuckle (a corner keeps the stretch before it)
            EXPECT_NEAR(deg(n.psi), psi_bow, 1e-6) << "x = " << x;
            ++n_bow;
        } else {
            EXPECT_NEAR(deg(n.psi), 90.0, 1e-6) << "x = " << x;
            ++n_side;
        }
    }
    EXPECT_GE(n_bow, 5);
    EXPECT_GE(n_side, 5);
}

TEST(HullImport, CylinderSidedHullFromObj) {
    // Horizontal circular cylinder R = 1 m, axis at z = 1 m, length 10 m, 720 facets, at T = 1.5 m:
    // the water plane is d = 0.5 m above the axis. Waterline half-breadth sqrt(R^2 - d^2) = 0.8660;
    // the segment above the water has A_a = R^2 acos(d/R) - d sqrt(R^2 - d^2) (centroid 4 R
    // sin^3(t/2) / (3 (t - sin t)) above the axis, t = 2 acos(d/R)); V = L (pi R^2 - A_a).
    // The side's normal at the waterline is at asin(d/R) = 30 deg from the horizontal, so psi = 60 deg.
    const double R = 1, zc = 1, L = 10, T = 1.5, d = T - zc;
    const int n = 720;
    const fs::path dir = test::test_dir("cyl");
    const fs::path file = dir / "cylinder.obj";
    {
        std::ofstream o(file);
        o.precision(17);
        for (double x : {0.0, L})
            for (int i = 0; i < n; ++i) {
                const double a = 2 * units::pi * (i + 0.5) / n;
                o << "v " << x << " " << R * std::cos(a) << " " << zc + R * std::sin(a) << "\n";
            }
        for (int i = 0; i < n; ++i) {
            const int j = (i + 1) % n;
            o << "f " << i + 1 << " " << j + 1 << " " << n + j + 1 << " " << n + i + 1 << "\n";
        }
        o << "f";
        for (int i = n; i-- > 0;) o << " " << i + 1;
        o << "\nf";
        for (int i = 0; i < n; ++i) o << " " << n + i + 1;
        o << "\n";
    }
    hull_import_options o = at(T);
    o.band_height = 0.02;
    const hull_import_result r = import_hull_mesh(file.string(), o);
    const double Aa = R * R * std::acos(d / R) - d * std::sqrt(R * R - d * d);
    const double t = 2 * std::acos(d / R), za = 4 * R * std::pow(std::sin(t / 2), 3) / (3 * (t - std::sin(t)));
    const double As = units::pi * R * R - Aa;
    const double zB = (units::pi * R * R * (zc - T) - Aa * (zc - T + za)) / As;
    EXPECT_NEAR(r.volume, L * As, 1e-4 * L * As);  // the 720-gon's area is 1e-5 short of the circle's
    EXPECT_NEAR(r.centre_of_buoyancy_z, zB, 1e-4);
    EXPECT_NEAR(r.lcg, L / 2, 1e-9);
    EXPECT_NEAR(r.hull.beam, 2 * std::sqrt(R * R - d * d), 1e-4);
    EXPECT_NEAR(r.hull.length, L, 1e-9);
    for (const auto& nd : r.hull.starboard) {
        const double x = nd.x + r.lcg;
        if (x > 0.01 && x < L - 0.01) {
            EXPECT_NEAR(deg(nd.psi), 60.0, 0.2) << "x = " << x;
        }
        if (std::abs(nd.y) < 1e-12) {
            EXPECT_NEAR(deg(nd.psi), 90.0, 1e-6) << "the flat ends";
        }
    }
}

TEST(HullImport, OpenAboveTheWaterlineIsAccepted) {
    const fs::path dir = test::test_dir("open_deck");
    const hull_import_result r = import_hull_mesh(box_file(dir, 10, 2, 2, {1}), at(1.0));
    EXPECT_NEAR(r.volume, 20.0, 1e-9);
}

// Bad geometry: one test per case, each asserting the file and the problem in the message.
namespace {
void expect_has(const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
}
}  // namespace

TEST(HullImportBadGeometry, OpenBelowTheWaterline) {
    const fs::path dir = test::test_dir("bad_open");
    const std::string m = import_error(box_file(dir, 10, 2, 2, {0}), at(1.0));  // the bottom face missing
    expect_has(m, "box.off: the mesh is not watertight below the waterline");
    expect_has(m, "4 open (boundary) edge(s)");  // the bottom's four edges
}

TEST(HullImportBadGeometry, NonManifold) {
    // A fin on the bottom edge makes three faces share it.
    const fs::path dir = test::test_dir("bad_fin");
    std::vector<pt> v;
    std::vector<std::vector<std::size_t>> f;
    add_box(v, f, 10, 2, 2);
    v.push_back({5, -1, -1});
    f.push_back({0, 1, 8});
    expect_has(import_error(write_off(dir / "fin.off", v, f), at(1.0)), "fin.off: the mesh is not manifold");
}

TEST(HullImportBadGeometry, SelfIntersecting) {
    // A second box through the first.
    const fs::path dir = test::test_dir("bad_cross");
    std::vector<pt> v;
    std::vector<std::vector<std::size_t>> f;
    add_box(v, f, 10, 2, 2);
    add_box(v, f, 2, 1, 4, 4, 0, -1);
    expect_has(import_error(write_off(dir / "cross.off", v, f), at(1.0)), "cross.off: the mesh intersects itself");
}

TEST(HullImportBadGeometry, DegenerateFace) {
    // A zero-area triangle on the bottom edge (its third corner on that edge).
    const fs::path dir = test::test_dir("bad_degenerate");
    std::vector<pt> v;
    std::vector<std::vector<std::size_t>> f;
    add_box(v, f, 10, 2, 2);
    v.push_back({5, -1, 0});
    f.push_back({0, 8, 1});
    const std::string m = import_error(write_off(dir / "degenerate.off", v, f), at(1.0));
    expect_has(m, "degenerate.off: 1 degenerate face(s)");
    expect_has(m, "the first with corners (0, -1, 0), (5, -1, 0), (10, -1, 0)");
}

TEST(HullImportBadGeometry, WaterPlaneMissesTheHull) {
    const fs::path dir = test::test_dir("bad_dry");
    const std::string m = import_error(box_file(dir), at(3.0));  // D = 2 m, T = 3 m
    expect_has(m, "box.off: the water plane at draught 3 m does not cut the mesh");
    expect_has(m, "spans 2 m");
}

TEST(HullImportBadGeometry, CatamaranHasTwoWaterlineLoops) {
    const fs::path dir = test::test_dir("bad_cat");
    std::vector<pt> v;
    std::vector<std::vector<std::size_t>> f;
    add_box(v, f, 10, 1, 2, 0, -3);
    add_box(v, f, 10, 1, 2, 0, 3);
    const std::string m = import_error(write_off(dir / "cat.off", v, f), at(1.0));
    expect_has(m, "cat.off: 2 separate waterline loops");
    expect_has(m, "not supported");
}

TEST(HullImportBadGeometry, MillimetresReadAsMetres) {
    // A 4 km "model" (a 4 m barge in millimetres): an error with the length read.
    const fs::path dir = test::test_dir("bad_units");
    const std::string m = import_error(box_file(dir, 4000, 800, 800), at(300));
    expect_has(m, "box.off: the waterline is 4000 m long as read");
    expect_has(m, "millimetres");
}

TEST(HullImport, UnitsConvertAMillimetreMeshToMetres) {
    // The 10 x 2 x 2 m box written in millimetres (10000 x 2000 x 2000) with units = "mm" is the
    // box in metres: the same volume (20 m^3 at T = 1 m), length, beam and nodes. Inches: a box of
    // 100 x 20 x 20 in is 2.54 x 0.508 x 0.508 m, V = 2.54 x 0.508 x 0.254 = 0.32774 m^3 at T = 0.254 m.
    const fs::path dir = test::test_dir("units");
    const hull_import_result m = import_hull_mesh(box_file(dir), at(1.0));
    hull_import_options o = at(1.0);
    o.units = "mm";
    const hull_import_result mm = import_hull_mesh(box_file(test::test_dir("units_mm"), 10000, 2000, 2000), o);
    EXPECT_NEAR(mm.volume, 20.0, 1e-9);
    EXPECT_NEAR(mm.hull.length, m.hull.length, 1e-12);
    EXPECT_NEAR(mm.hull.beam, m.hull.beam, 1e-12);
    EXPECT_DOUBLE_EQ(mm.hull.scale, 1.0);
    ASSERT_EQ(mm.hull.starboard.size(), m.hull.starboard.size());
    for (std::size_t i = 0; i < m.hull.starboard.size(); ++i)
        EXPECT_NEAR(mm.hull.starboard[i].x, m.hull.starboard[i].x, 1e-9);
    EXPECT_EQ(mm.hull.source.units, "mm");
    EXPECT_NE(mm.hull.provenance.find("source in mm"), std::string::npos);
    o = at(0.254);
    o.units = "in";
    const hull_import_result in = import_hull_mesh(box_file(test::test_dir("units_in"), 100, 20, 20), o);
    EXPECT_NEAR(in.volume, 2.54 * 0.508 * 0.254, 1e-12);
    EXPECT_NEAR(in.hull.length, 2.54, 1e-12);
    o.units = "furlong";
    expect_has(import_error(box_file(dir), o), "--units: 'furlong' (allowed: m, mm, cm, in, ft)");
}

TEST(HullImportBadGeometry, ScaleRatioIsNoUnitConversion) {
    // A 4 m barge in millimetres (4000 "m" read) with --scale-ratio 1000 would be a 4 m *model*
    // with model ice and tank water: refused, saying why and pointing at --units.
    const fs::path dir = test::test_dir("scale_not_units");
    hull_import_options o = at(300);
    o.scale_ratio = 1000;
    std::string m = import_error(box_file(dir, 4000, 800, 800), o);
    expect_has(m, "--scale-ratio: 1000: the waterline is 4000 m long as read in m (longer than any ship, 400 m)");
    expect_has(m, "--units");
    // A model shorter than 0.3 m: a 100 m ship at 1:500 is 0.2 m long.
    o = at(5.0);
    o.scale_ratio = 500;
    m = import_error(box_file(dir, 100, 20, 10), o);
    expect_has(m, "--scale-ratio: 500: the model would be 0.2 m long, shorter than any tank model (0.3 m)");
    // A 100 m ship at 1:50 (2 m) is fine.
    o.scale_ratio = 50;
    EXPECT_NEAR(import_hull_mesh(box_file(dir, 100, 20, 10), o).hull.length, 2.0, 1e-12);
}

TEST(HullImport, AFlippedFaceIsReorientedWithAWarning) {
    // The 10 m box with its deck quad written the other way round: the import turns it to match
    // its neighbours (the hull is the same as the clean box's) and says so. Quads are fanned into
    // two triangles each, so one flipped quad is 2 of 12 triangles.
    const fs::path dir = test::test_dir("flipped");
    std::vector<pt> v;
    std::vector<std::vector<std::size_t>> f;
    add_box(v, f, 10, 2, 2);
    std::reverse(f[1].begin(), f[1].end());
    const hull_import_result r = import_hull_mesh(write_off(dir / "flipped.off", v, f), at(1.0));
    ASSERT_EQ(r.warnings.size(), 1u);
    expect_has(r.warnings[0], "2 of 12 face(s) faced the other way from their neighbours and were re-oriented");
    EXPECT_NEAR(r.volume, 20.0, 1e-9);
    EXPECT_TRUE(import_hull_mesh(box_file(dir), at(1.0)).warnings.empty()) << "the clean box: no warning";
}

TEST(HullImportBadGeometry, SuspiciousLengthIsAWarning) {
    // A 0.2 m box (a model in decimetres?) imports, with a warning that names the length read.
    const fs::path dir = test::test_dir("warn_units");
    const hull_import_result r = import_hull_mesh(box_file(dir, 0.2, 0.05, 0.05), at(0.02));
    ASSERT_EQ(r.warnings.size(), 1u);
    expect_has(r.warnings[0], "the waterline is 0.2 m long as read");
    EXPECT_TRUE(import_hull_mesh(box_file(dir), at(1.0)).warnings.empty()) << "10 m: no warning";
}

TEST(HullImportBadGeometry, UnknownFormat) {
    const fs::path dir = test::test_dir("bad_format");
    std::ofstream(dir / "hull.igs") << "x";
    expect_has(import_error((dir / "hull.igs").string(), at(1.0)),
               "hull.igs: unknown mesh format '.igs' (allowed: .stl, .obj, .off, .ply)");
}

TEST(HullImport, StlAsciiAndBinaryReadTheSame) {
    const fs::path dir = test::test_dir("stl");
    hull_params p = load_hull_params(test::source_path("hulls/terry_fox.params.toml"));
    p.scale = 1 / 21.8;
    const tri_surface s = parametric_hull_surface(p, 60, 6);
    write_stl(s, (dir / "b.stl").string());
    {
        std::ofstream o(dir / "a.stl");
        o.precision(9);
        o << "solid hull\n";
        for (const auto& t : s.triangles) {
            o << " facet normal 0 0 0\n  outer loop\n";
            for (auto i : t)
                o << "   vertex " << static_cast<float>(s.points[i][0]) << " " << static_cast<float>(s.points[i][1])
                  << " " << static_cast<float>(s.points[i][2]) << "\n";
            o << "  endloop\n endfacet\n";
        }
        o << "endsolid hull\n";
    }
    const hull_import_result a = import_hull_mesh((dir / "a.stl").string(), at(p.draught * p.scale));
    const hull_import_result b = import_hull_mesh((dir / "b.stl").string(), at(p.draught * p.scale));
    EXPECT_EQ(a.triangles, s.triangles.size());
    EXPECT_NEAR(a.volume, b.volume, 1e-9 * b.volume);
    ASSERT_EQ(a.hull.starboard.size(), b.hull.starboard.size());
    for (std::size_t i = 0; i < a.hull.starboard.size(); ++i)
        EXPECT_NEAR(a.hull.starboard[i].psi, b.hull.starboard[i].psi, 1e-6);
}

TEST(HullImport, ExportMeshRoundTripReproducesTheGeneratedHull) {
    // export-mesh of the parametric hull, imported at its draught, gives back the generated
    // waterline: node positions within 0.5 % of L and psi within 1 deg (full and model scale).
    const fs::path dir = test::test_dir("roundtrip");
    hull_params p = load_hull_params(test::source_path("hulls/terry_fox.params.toml"));
    for (const double lambda : {1.0, 21.8}) {
        p.scale = 1.0 / lambda;
        const std::string stl = (dir / "tf.stl").string();
        write_stl(parametric_hull_surface(p), stl);
        const hull_import_result r = import_hull_mesh(stl, at(p.draught * p.scale));
        const hull_def ref =
            load_hull(test::source_path(lambda == 1.0 ? "hulls/terry_fox_full.toml" : "hulls/terry_fox_model.toml"));
        expect_same_waterline(r.hull, ref, 0.005, 1.0);
        EXPECT_NEAR(deg(r.stem_angle), 22.0, 0.5);
        EXPECT_NEAR(deg(r.entrance_angle), 30.0, 0.5);
        EXPECT_NEAR(deg(r.stern_angle), 35.0, 0.5);  // the transom rake
    }
}

TEST(HullImport, OffsetsTableRoundTrip) {
    // The parametric hull sampled as a wide offsets table (stations 1 m apart, waterlines 0.5 m
    // apart, zero outside the hull), imported at its draught: node positions within 0.5 % of L
    // and psi within 1.5 deg except within 3 m of the raked transom (its slope lies between two
    // stations, which the table cannot resolve) and 1 m of the stem.
    const hull_params p = load_hull_params(test::source_path("hulls/terry_fox.params.toml"));
    const detail::parametric_shape shape(p);
    const double T = p.draught;
    const fs::path dir = test::test_dir("offsets");
    const fs::path csv = dir / "tf_offsets.csv";
    {
        std::ofstream o(csv);
        o.precision(8);
        o << "# Terry Fox-like hull, sampled\nstation_x_m";
        for (int k = 0; k <= 24; ++k) o << "," << 0.5 * k;
        o << "\n";
        for (int i = 0; i <= 82; ++i) {
            const double x = i;
            o << x;
            for (int k = 0; k <= 24; ++k) {
                const double z = 0.5 * k;
                const detail::shape_point q = shape.at(x);
                double y = q.y + (z - T) * std::tan(q.beta);
                if (x < (T - z) / std::tan(p.transom_rake) - 1e-9) y = 0;  // aft of the transom
                o << "," << std::max(0.0, y);
            }
            o << "\n";
        }
    }
    const hull_import_result r = import_hull_offsets(csv.string(), at(T));
    const hull_def ref = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    expect_same_waterline(r.hull, ref, 0.005, 1.5, 3.0, 1.0);
    // The same table in the long format gives the same hull.
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    std::vector<double> zs;
    {
        std::stringstream h(line.substr(line.find(',') + 1));
        std::string c;
        while (std::getline(h, c, ',')) zs.push_back(std::stod(c));
    }
    const fs::path longf = dir / "tf_long.csv";
    std::ofstream o(longf);
    o << "station_x_m,z_m,half_breadth_m\n";
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::string c;
        std::getline(row, c, ',');
        const std::string x = c;
        for (double z : zs) {
            std::getline(row, c, ',');
            o << x << "," << z << "," << c << "\n";
        }
    }
    o.close();
    const hull_import_result r2 = import_hull_offsets(longf.string(), at(T));
    EXPECT_NEAR(r2.volume, r.volume, 1e-9 * r.volume);
    EXPECT_EQ(r2.hull.starboard.size(), r.hull.starboard.size());
}

namespace {
std::string offsets_error(const std::string& name, const std::string& text) {
    const fs::path dir = test::test_dir("bad_offsets");
    std::ofstream(dir / name) << text;
    try {
        offsets_surface((dir / name).string());
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_input) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error for " << name;
    return "";
}
}  // namespace

TEST(HullImportBadOffsets, NonMonotoneStationsLongFormat) {
    // Stations 0, 2, then 1 on line 6.
    expect_has(
        offsets_error("nonmono.csv", "station_x_m,z_m,half_breadth_m\n0,0,1\n0,1,1\n2,0,1\n2,1,1\n1,0,1\n1,1,1\n"),
        "nonmono.csv:6: station_x_m = 1 after 2: the stations are not monotone");
}

TEST(HullImportBadOffsets, NonMonotoneStationsWideFormat) {
    expect_has(offsets_error("wide_nonmono.csv", "station_x_m,0,1\n0,1,1\n2,1,1\n1,1,1\n"),
               "wide_nonmono.csv:4: station_x_m = 1 after 2: the stations are not monotone");
}

TEST(HullImportBadOffsets, NegativeHalfBreadth) {
    expect_has(offsets_error("neg.csv", "station_x_m,0,1\n0,1,1\n1,1,-0.5\n2,1,1\n"),
               "neg.csv:3: half_breadth_m = -0.5 is negative (allowed: >= 0)");
}

TEST(HullImportBadOffsets, UnknownHeader) {
    expect_has(offsets_error("header.csv", "x,y\n1,2\n"), "header.csv:1: unknown header");
}

TEST(HullImport, ImportedHullFileKeepsItsSource) {
    const fs::path dir = test::test_dir("save");
    hull_import_result r = import_hull_mesh(box_file(dir), at(1.0));
    r.hull.source.file = "box.off";
    save_hull(r.hull, (dir / "box.toml").string(), "test", r.lcg);
    const hull_def h = load_hull((dir / "box.toml").string());
    EXPECT_EQ(h.source.kind, "mesh");
    EXPECT_EQ(h.source.file, "box.off");
    EXPECT_EQ(h.source.sha256, file_sha256(dir / "box.off"));
    EXPECT_NEAR(h.source.draught, 1.0, 1e-12);
    EXPECT_NEAR(h.starboard.front().x, 5.0, 1e-9);  // lcg_m = 5 m subtracted again
}

TEST(HullImport, Sha256OfKnownText) {
    // FIPS 180-4 example: SHA-256("abc").
    const fs::path dir = test::test_dir("sha");
    std::ofstream(dir / "abc.txt", std::ios::binary) << "abc";
    EXPECT_EQ(file_sha256((dir / "abc.txt").string()),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(HullImport, HeelToStarboardAsByHand) {
    // Box L 10, B 2, T 1 heeled phi = 5 deg starboard down about P_ref (mid-length, centreline, at
    // the waterline). In the box (y to port, z up from P_ref) the water is at z = -y tan(phi): depth
    // d(y) = T - y tan(phi), so V = L B T; y_B = -tan(phi) B^2 / (12 T), and the mean of
    // z = -(T + y tan(phi))/2 weighted by d(y) gives z_B = -T/2 + tan^2(phi) B^2 / (24 T). Level
    // frame: y' = y cos(phi) - z sin(phi) (port), starboard y_s = -y': the keel swings to port by
    // more than the wedge moves B to starboard. The vertical sides lean by phi (psi 85 deg), the
    // waterline beam is B / cos(phi), the ends stay vertical. The corner node at the fore end of a
    // side takes the stretch before it (the stem's end face, 90 deg); the aft corner the side's.
    const fs::path dir = test::test_dir("heel");
    const double ph = units::deg_to_rad(5.0), B = 2, T = 1;
    hull_import_options o = at(T);
    o.heel = ph;
    const hull_import_result r = import_hull_mesh(box_file(dir), o);
    const double yb = -std::tan(ph) * B * B / (12 * T), zb = -T / 2 + std::pow(std::tan(ph) * B, 2) / (24 * T);
    EXPECT_NEAR(r.volume, 20.0, 1e-9);
    EXPECT_NEAR(r.centre_of_buoyancy_y, -(yb * std::cos(ph) - zb * std::sin(ph)), 1e-9);
    EXPECT_NEAR(r.centre_of_buoyancy_z, yb * std::sin(ph) + zb * std::cos(ph), 1e-9);
    EXPECT_NEAR(r.hull.beam, B / std::cos(ph), 1e-9);
    EXPECT_FALSE(r.hull.port.empty()) << "a heeled hull has its port side written";
    for (const auto* side : {&r.hull.starboard, &r.hull.port})
        for (const auto& n : *side) {
            const bool on_side =
                std::abs(std::abs(n.y) - B / (2 * std::cos(ph))) < 1e-9 && n.x < side->front().x - 1e-9;
            EXPECT_NEAR(deg(n.psi), on_side ? 85.0 : 90.0, 1e-9) << n.x << " " << n.y;
        }
}
