// The force modules on contact sets built by hand (no channel, no CGAL): loads derived by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "forces/modules.hpp"
#include "ihi/units.hpp"

using namespace ihi;
using namespace ihi::forces;

namespace {

// A waterline segment from (1, 0.5) to (1, 1.5) facing +x (normal (1, 0), tangent (0, 1)), length
// 1 m, with normal frame angles psi1 at p1 and psi2 at p2.
hull_segment segment(double psi1_deg, double psi2_deg) {
    hull_segment sg{};
    sg.p1 = {1.0, 0.5};
    sg.p2 = {1.0, 1.5};
    sg.psi1 = units::deg_to_rad(psi1_deg);
    sg.psi2 = units::deg_to_rad(psi2_deg);
    sg.tangent = {0.0, 1.0};
    sg.normal = {1.0, 0.0};
    sg.length = 1.0;
    sg.side = 1;
    return sg;
}

// A contact set of one segment with one piece [t0, t1], 10 mm deep, the ship moving ahead at
// u = 1 m/s: every point of the segment moves into the ice at v_n = 1 m/s with v_tau = 0.
contact_set one_piece(const hull_segment& sg, double t0, double t1) {
    contact_set cs;
    cs.reset(twist{1.0, 0.0, 0.0});
    cs.outside.push_back({t0, t1, 0.01, 0.01, 0.01});
    add_clipped_segment(cs, 0, sg, 0, 1e-5, 0.04);
    return cs;
}

// Weak crushing (sigma_c = 100 Pa) so that crushing governs everywhere: n = sigma_c h / sin psi
// = 4.6 N/m at psi = 60 deg, against bending k_ip V_b / (cos psi - mu sin psi) > 80 N/m and shear
// tau_s h / (sin psi + mu cos psi) = 1.8 kN/m.
ice_def weak_crushing() {
    ice_def ice;
    ice.crushing_strength = 100.0;
    return ice;
}

struct context_fixture {
    model_options o;
    module_context ctx;
    explicit context_fixture(const ice_def& ice) {
        // C_v as make_model() derives it for a 1:21.8 model (-0.1 s/m x sqrt(21.8) = -0.4669 s/m);
        // model_options{} leaves it NaN (= derived from the hull's scale).
        o.breaking_length_speed_coeff = full_scale_breaking_length_speed_coeff * std::sqrt(21.8);
        ctx.ice = make_ice_constants(ice);
        ctx.options = &o;
        ctx.draught = 0.3;
        ctx.hull_length = 4.0;
        ctx.max_beam = 1.0;
        ctx.bottom_ahead = {-1.0, 2.0};
        ctx.bottom_astern = {1.0, 2.0};
    }
};

bool same_bits(const generalized_force& a, const generalized_force& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(ContactSet, KeepsPiecesDeeperThanTheToleranceMovingIntoTheIce) {
    contact_set cs;
    cs.reset(twist{1.0, 0.0, 0.0});
    // Segment 3 (facing +x, into the ice at v_n = 1): a piece within the tolerance, one in contact.
    cs.outside.push_back({0.0, 0.2, 1e-6, 1e-6, 1e-6});
    cs.outside.push_back({0.3, 0.6, 0.01, 0.02, 0.03});
    add_clipped_segment(cs, 3, segment(60.0, 60.0), 0, 1e-5, 0.04);
    // Segment 4 faces -x: moving away from the ice (v_n = -1), no contact, but clipped.
    hull_segment back = segment(60.0, 60.0);
    back.normal = {-1.0, 0.0};
    const std::size_t first = cs.outside.size();
    cs.outside.push_back({0.0, 1.0, 0.01, 0.01, 0.01});
    add_clipped_segment(cs, 4, back, first, 1e-5, 0.04);

    ASSERT_EQ(cs.clipped.size(), 2u);
    EXPECT_EQ(cs.clipped[0].segment, 3u);
    EXPECT_EQ(cs.clipped[0].count, 2u);
    EXPECT_EQ(cs.clipped[1].segment, 4u);
    EXPECT_EQ(cs.clipped[1].count, 1u);
    ASSERT_EQ(cs.segments.size(), 1u);
    ASSERT_EQ(cs.pieces.size(), 1u);
    const segment_contact& sc = cs.segments[0];
    EXPECT_EQ(sc.segment, 3u);
    EXPECT_EQ(sc.count, 1u);
    // l = (0.6 - 0.3) x 1 m; Simpson mean penetration (0.01 + 4 x 0.02 + 0.03) / 6 = 0.02 m.
    EXPECT_NEAR(sc.length, 0.3, 1e-15);
    EXPECT_NEAR(sc.penetration, 0.02, 1e-15);
    // Slant height at psi = 60 deg: d sin psi = 0.0173 <= h cos psi = 0.02, so d / cos psi = 0.04 m.
    EXPECT_NEAR(sc.area, 0.3 * 0.04, 1e-15);
    EXPECT_NEAR(sc.normal_speed, 1.0, 1e-15);
    const contact_piece& pc = cs.pieces[0];
    EXPECT_NEAR(pc.at.x, 1.0, 1e-15);
    EXPECT_NEAR(pc.at.y, 0.5 + 0.45, 1e-15);
    EXPECT_NEAR(pc.km.vn, 1.0, 1e-15);
    EXPECT_NEAR(pc.km.vtau, 0.0, 1e-15);
}

TEST(Modules, BreakingIsTheTrapezoidOfTheEndLoadsResolvedAtTheMiddle) {
    context_fixture f(weak_crushing());
    // psi from 50 to 70 deg along the segment; the piece t in [0.25, 0.75] has psi = 55 and 65 deg
    // at its ends and 60 deg at its middle (1, 1), length 0.5 m.
    const contact_set cs = one_piece(segment(50.0, 70.0), 0.25, 0.75);
    const force_module_result r = breaking(cs, f.ctx);
    const double sc = 100.0, h = 0.04, mu = 0.01;
    const double p55 = units::deg_to_rad(55.0), p60 = units::deg_to_rad(60.0), p65 = units::deg_to_rad(65.0);
    // F_n = 1/2 (n(t0) + n(t1)) l, n = sigma_c h / sin psi (crushing, kappa_b = 1).
    const double fn = 0.5 * (sc * h / std::sin(p55) + sc * h / std::sin(p65)) * 0.5;
    // v_tau = 0: mu' = mu and the force is -F_n (sin psi + mu cos psi) n_h at psi = 60 deg; its
    // moment about the origin from (1, 1): N = x F_y - y F_x = F_n (sin psi + mu cos psi).
    const double Fx = -fn * (std::sin(p60) + mu * std::cos(p60));
    ASSERT_EQ(r.segments.size(), 1u);
    EXPECT_NEAR(r.segments[0].normal_force, fn, 1e-12 * fn);
    EXPECT_EQ(r.segments[0].mode, failure_mode::crushing);
    ASSERT_EQ(r.end_modes.size(), 2u);
    EXPECT_EQ(r.end_modes[0], failure_mode::crushing);
    EXPECT_EQ(r.end_modes[1], failure_mode::crushing);
    EXPECT_NEAR(r.total.X, Fx, 1e-12 * std::abs(Fx));
    EXPECT_NEAR(r.total.Y, 0.0, 1e-15);
    EXPECT_NEAR(r.total.N, -Fx, 1e-12 * std::abs(Fx));
    EXPECT_TRUE(same_bits(r.total, r.segments[0].load));

    // Switched off: exactly zero load, the failure mode still found.
    f.o.breaking = false;
    const force_module_result off = breaking(cs, f.ctx);
    EXPECT_TRUE(same_bits(off.total, generalized_force{}));
    EXPECT_EQ(off.segments[0].normal_force, 0.0);
    EXPECT_EQ(off.segments[0].mode, failure_mode::crushing);
}

TEST(Modules, ClearingOfCrushedIceIsTheSlidingEnergyPerArea) {
    context_fixture f(weak_crushing());
    f.o.clearing_velocity = clearing_velocity_kind::local_normal;  // V = v_n = 1 m/s
    const contact_set cs = one_piece(segment(60.0, 60.0), 0.0, 1.0);
    const ice_constants& ice = f.ctx.ice;
    const double psi = units::deg_to_rad(60.0), s = std::sin(psi), c = std::cos(psi);
    // Crushed ice is not turned: the line load is the sliding and submergence energy per unit
    // area, f = 1/2 rho_i h V^2 ((1 + C_mz) sin^2 psi + (1 + C_mx) (1 - cos psi)^2) with
    // C_m = k_am pi rho_w D / (4 rho_i h) (cos^2, sin^2 psi), D = C_l l_c (1 + C_v v_n), divided by
    // the horizontal resistance per unit normal force, sin psi + mu cos psi. Resolved back with
    // the same factor, the force along -n_h is f l (l = 1 m).
    const double D = 0.25 * ice.lc * (1.0 + f.o.breaking_length_speed_coeff * 1.0);
    const double cm = units::pi * ice.rho_w * D / (4.0 * ice.rho_i * ice.h);
    const double f_slide = 0.5 * ice.rho_i * ice.h * ((1.0 + cm * c * c) * s * s + (1.0 + cm * s * s) * (1.0 - c) * (1.0 - c));
    const force_module_result br = breaking(cs, f.ctx);
    module_context with_modes = f.ctx;
    with_modes.breaking = &br;
    const force_module_result r = clearing(cs, with_modes);
    EXPECT_NEAR(r.total.X, -f_slide, 1e-12 * f_slide);
    EXPECT_NEAR(r.total.Y, 0.0, 1e-15);
    EXPECT_NEAR(r.segments[0].normal_force, f_slide / (s + ice.mu * c), 1e-12 * f_slide);
    // Without the breaking result clearing finds the same modes itself: the same bits.
    const force_module_result alone = clearing(cs, f.ctx);
    EXPECT_TRUE(same_bits(alone.total, r.total));
    f.o.clearing = false;
    EXPECT_TRUE(same_bits(clearing(cs, f.ctx).total, generalized_force{}));
}

TEST(Modules, BuoyancyIsTheStripPlusTheCoveredBottom) {
    context_fixture f(ice_def{});
    // A vertical face (psi = 90 deg) moving along its normal: the strip panel l T has no slip
    // (v_t = 0), so F = -p_b l T n_h. The piece t in [0, 0.25] (l = 0.25 m) has its middle at
    // (1, 0.625).
    const contact_set cs = one_piece(segment(90.0, 90.0), 0.0, 0.25);
    const double pb = f.ctx.ice.pb, mu = f.ctx.ice.mu, l = 0.25, T = 0.3;
    const double strip = pb * l * T;
    // Bottom, ahead: patch centre x = -1, length 2, half beam 0.5, so each half has area 1 m^2
    // and centre y = +-0.25. Only the starboard side breaks ice: flux l v_n = 0.25 m^2/s against
    // (B/2)|u| = 0.5 m^2/s passing, coverage 0.5; friction mu p_b 0.5 x 1 m^2 against v = (1, 0).
    const double bottom = mu * pb * 0.5 * 1.0;
    const force_module_result r = buoyancy(cs, f.ctx);
    const double X = -strip - bottom, N = 0.625 * strip + 0.25 * bottom;
    EXPECT_NEAR(r.total.X, X, 1e-12 * std::abs(X));
    EXPECT_NEAR(r.total.Y, 0.0, 1e-15);
    EXPECT_NEAR(r.total.N, N, 1e-12 * std::abs(N));
    // The segment's share is the strip alone.
    EXPECT_NEAR(r.segments[0].load.X, -strip, 1e-12 * strip);
    EXPECT_NEAR(r.segments[0].normal_force, strip, 1e-12 * strip);

    // Lindqvist's speed factor 1 + 9.4 U / sqrt(g L) on the whole load (U = 1 m/s, L = 4 m).
    f.o.buoyancy_speed_factor = speed_factor::lindqvist;
    const double k = 1.0 + 9.4 / std::sqrt(units::g * 4.0);
    const force_module_result fast = buoyancy(cs, f.ctx);
    EXPECT_NEAR(fast.total.X, k * X, 1e-12 * std::abs(k * X));
    EXPECT_NEAR(fast.total.N, k * N, 1e-12 * std::abs(k * N));

    // Coverage "full": the starboard half is covered whenever that side breaks ice.
    f.o.buoyancy_speed_factor = speed_factor::none;
    f.o.coverage = coverage_rule::full;
    EXPECT_NEAR(buoyancy(cs, f.ctx).total.X, -strip - 2.0 * bottom, 1e-12 * strip);

    f.o.buoyancy = false;
    EXPECT_TRUE(same_bits(buoyancy(cs, f.ctx).total, generalized_force{}));
}
