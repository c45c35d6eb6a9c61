// Froude scaling: the model is dimensionally consistent, so model and full scale must agree.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

namespace {
// The full-scale twin of a model-scale scenario (lambda = 21.8): the full-scale hull, lengths x
// lambda, speed and time x sqrt(lambda), ice strengths and modulus x lambda (Cauchy), densities
// and friction unchanged, C_v (s/m) / sqrt(lambda). The manoeuvre is left to the caller.
// Values left derived (ice thickness and strength 0, C_v NaN) stay derived: make_model() takes them
// from the hull's scale, so only the preset is set by hand (the full-scale hull would otherwise
// get sea ice).
scenario full_scale(scenario f, double lam) {
    const double sl = std::sqrt(lam);
    f.model.hull = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    f.model.ice.preset = ice_preset::model_ice;
    // Froude scaling keeps the densities: the full-scale hull's default water (sea water 1025) is
    // replaced by the model's tank water.
    f.model.ice.water_density = 1000.0;
    f.model.ice.thickness *= lam;
    f.model.ice.flexural_strength *= lam;
    f.model.options.breaking_length_speed_coeff /= sl;
    f.model.dt *= sl;
    f.duration *= sl;
    f.output.steady_from *= sl;
    return f;
}
}  // namespace

TEST(FroudeScaling, ModelAndFullScaleLoadsScaleAsLambdaCubed) {
    // lambda = 21.8: lengths x lambda, speed and time x sqrt(lambda), ice strengths and modulus
    // x lambda (Cauchy), densities and friction unchanged, C_v (s/m) / sqrt(lambda).
    // Then forces scale x lambda^3 and moments x lambda^4.
    const double lam = 21.8, sl = std::sqrt(lam);
    // Defaults only: the model run sets nothing, the full-scale run only preset = model_ice; the
    // full-scale ice (0.872 m, 687 kPa, E = 2000 sigma_f) and C_v (-0.1 s/m) come from the hull's scale.
    scenario m = test::straight_scenario(0.3, 30.0, 15.0);
    scenario f = full_scale(m, lam);
    {
        const auto fm = make_model(f.model);
        EXPECT_NEAR(fm->ice().thickness, 0.040 * lam, 1e-12);
        EXPECT_NEAR(fm->ice().flexural_strength, 31.5e3 * lam, 1e-6);
        EXPECT_NEAR(fm->options().breaking_length_speed_coeff, -0.1, 1e-12);
        EXPECT_NEAR(make_model(m.model)->options().breaking_length_speed_coeff, -0.1 * sl, 1e-12);
    }
    f.manoeuvre = make_straight(0.3 * sl);
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    const double l3 = lam * lam * lam;
    for (auto mod : {&run_result::breaking, &run_result::clearing, &run_result::buoyancy, &run_result::total}) {
        EXPECT_NEAR((rf.*mod).X.mean / ((rm.*mod).X.mean * l3), 1.0, 0.01);
    }
    EXPECT_NEAR(rf.channel_width_mean / (rm.channel_width_mean * lam), 1.0, 1e-6);
}

// Pre-sawn ice (docs/model.md §3.11) with a fixed piece length scales as level ice does when the
// piece length and the saw cut scale with lambda (they are lengths): breaking stays exactly zero,
// clearing and buoyancy x lambda^3.
TEST(FroudeScaling, PreSawnIceScalesToo) {
    const double lam = 21.8, sl = std::sqrt(lam);
    scenario m = test::straight_scenario(0.3, 20.0, 10.0);
    m.model.ice.condition = ice_condition::pre_sawn;
    m.model.ice.presawn_piece_length = 0.12;
    m.model.ice.presawn_kerf = 0.004;
    scenario f = full_scale(m, lam);
    f.model.ice.presawn_piece_length *= lam;
    f.model.ice.presawn_kerf *= lam;
    f.manoeuvre = make_straight(0.3 * sl);
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    const double l3 = lam * lam * lam;
    EXPECT_EQ(rm.breaking.X.mean, 0.0);
    EXPECT_EQ(rf.breaking.X.mean, 0.0);
    for (auto mod : {&run_result::clearing, &run_result::buoyancy, &run_result::total})
        EXPECT_NEAR((rf.*mod).X.mean / ((rm.*mod).X.mean * l3), 1.0, 0.01);
}

TEST(FroudeScaling, BackingScalesToo) {
    const double lam = 21.8, sl = std::sqrt(lam);
    scenario m = test::straight_scenario(0.2, 40.0, 25.0);
    m.manoeuvre = make_backing(0.2);
    scenario f = full_scale(m, lam);
    f.manoeuvre = make_backing(0.2 * sl);
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    EXPECT_NEAR(rf.total.X.mean / (rm.total.X.mean * lam * lam * lam), 1.0, 0.01);
}

TEST(FroudeScaling, FreeSelfPropelledSpeedScalesAsSqrtLambda) {
    // A free run scales too when the dynamics are Froude-scaled: propeller and rudder positions and
    // sizes x lambda (areas x lambda^2), rates / sqrt(lambda) (rpm, rudder deg/s), rpm slew
    // / lambda; the hull resistance made Reynolds-free (constant R0' instead of ITTC-57, whose
    // friction line depends on Re and breaks Froude similarity). Then the self-propelled speed in
    // ice scales x sqrt(lambda) and the ice load x lambda^3. (The low-speed floor 0.01 sqrt(gL)
    // scales by itself.)
    const double lam = 21.8, sl = std::sqrt(lam);
    scenario m = load_scenario(test::source_path("validation/free/terry_fox_self_propelled_40mm.toml"));
    m.model.ice.thickness = 0.030;
    auto& dm = *m.model.dynamics;
    dm.hull.resistance = resistance_model::constant_r0;
    dm.hull.R0 = 0.01;
    scenario f = full_scale(m, lam);
    auto& d = *f.model.dynamics;
    d.length *= lam;
    d.draught *= lam;
    d.x_G *= lam;
    for (auto& p : d.propellers) {
        p.diameter *= lam;
        p.x *= lam;
        p.y *= lam;
        p.max_rate /= sl;
        p.rate_limit /= lam;
    }
    for (auto& r : d.rudders) {
        r.area *= lam * lam;
        r.height *= lam;
        r.x *= lam;
        r.y *= lam;
        r.rate_limit /= sl;
    }
    f.free->initial.velocity.u *= sl;
    f.free->actuators.propeller_rate /= sl;
    f.free->actuators.order.propeller_rate /= sl;
    f.free->law = make_fixed_controls({0.0, m.free->actuators.propeller_rate / sl});
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    EXPECT_NEAR(index_value(rf.indices, "mean_surge_speed_mps") / (index_value(rm.indices, "mean_surge_speed_mps") * sl), 1.0, 0.01);
    EXPECT_NEAR(rf.total.X.mean / (rm.total.X.mean * lam * lam * lam), 1.0, 0.01);
}

TEST(IcePreset, ChosenFromTheHullScaleAndExplicitWhenSet) {
    // Model-scale hull: model ice (E = 2000 sigma_f, sigma_c = 2.5 sigma_f, mu 0.01) in the
    // Terry Fox tank ice (40 mm, 31.5 kPa). Full-scale hull: sea ice (E 5 GPa, sigma_c 3 MPa,
    // mu 0.1, Timco & Weeks 2010) in the tank ice Froude-scaled (0.872 m, 686.7 kPa).
    scenario m = test::straight_scenario();
    const auto mm = make_model(m.model);
    EXPECT_EQ(mm->ice().preset, ice_preset::model_ice);
    EXPECT_DOUBLE_EQ(mm->ice().thickness, 0.040);
    EXPECT_DOUBLE_EQ(mm->ice().elastic_modulus, 2000.0 * 31.5e3);
    EXPECT_DOUBLE_EQ(mm->ice().crushing_strength, 2.5 * 31.5e3);
    EXPECT_DOUBLE_EQ(mm->ice().friction, 0.01);
    EXPECT_DOUBLE_EQ(mm->ice().water_density, 1000.0);  // tank water at model scale
    scenario f = m;
    f.model.hull = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    const auto fm = make_model(f.model);
    EXPECT_EQ(fm->ice().preset, ice_preset::sea_ice);
    EXPECT_NEAR(fm->ice().thickness, 0.872, 1e-12);
    EXPECT_DOUBLE_EQ(fm->ice().elastic_modulus, 5e9);
    EXPECT_DOUBLE_EQ(fm->ice().crushing_strength, 3e6);
    EXPECT_DOUBLE_EQ(fm->ice().friction, 0.1);
    EXPECT_DOUBLE_EQ(fm->ice().water_density, 1025.0);  // sea water at full scale (unless set)
    // Set by hand, a value wins over the preset; the preset wins over the scale.
    f.model.ice.preset = ice_preset::model_ice;
    f.model.ice.friction = 0.05;
    const auto fm2 = make_model(f.model);
    EXPECT_EQ(fm2->ice().preset, ice_preset::model_ice);
    EXPECT_NEAR(fm2->ice().elastic_modulus, 2000.0 * 31.5e3 * 21.8, 1e-3);
    EXPECT_DOUBLE_EQ(fm2->ice().friction, 0.05);
}

TEST(IcePreset, SetIceMidRunChangesLoadsByThePhysicsOnly) {
    // The channel does not depend on the ice, so after set_ice() a run's loads equal, bit for bit,
    // those of a run built in the new ice from the start; setting the model's own ice changes
    // nothing.
    scenario a = test::straight_scenario();
    scenario b = a;
    b.model.ice.thickness = 0.050;
    const auto ma = make_model(a.model), mb = make_model(b.model);
    simulation sa(ma, a.manoeuvre), sb(mb, b.manoeuvre), same(ma, a.manoeuvre);
    for (int k = 0; k < 1500; ++k) sa.step(), sb.step(), same.step();
    sa.set_ice(b.model.ice);
    same.set_ice(ma->ice());
    simulation ref(ma, a.manoeuvre);
    for (int k = 0; k < 1500; ++k) ref.step();
    for (int k = 0; k < 500; ++k) {
        sa.step(), sb.step(), same.step(), ref.step();
        ASSERT_EQ(std::memcmp(&sa.forces(), &sb.forces(), sizeof(force_breakdown)), 0) << k;
        ASSERT_EQ(std::memcmp(&same.forces(), &ref.forces(), sizeof(force_breakdown)), 0) << k;
    }
    EXPECT_DOUBLE_EQ(sa.ice().thickness, 0.050);
    ice_def bad = b.model.ice;
    bad.flexural_strength = -1.0;
    EXPECT_THROW(sa.set_ice(bad), error);
    EXPECT_DOUBLE_EQ(sa.ice().thickness, 0.050);  // a refused ice is not taken
}
