// Froude scaling: the model is dimensionally consistent, so model and full scale must agree.
#include <gtest/gtest.h>

#include <cmath>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

TEST(FroudeScaling, ModelAndFullScaleLoadsScaleAsLambdaCubed) {
    // lambda = 21.8: lengths x lambda, speed and time x sqrt(lambda), ice strengths and modulus
    // x lambda (Cauchy), densities and friction unchanged, C_v (s/m) / sqrt(lambda).
    // Then forces scale x lambda^3 and moments x lambda^4.
    const double lam = 21.8, sl = std::sqrt(lam);
    scenario m = test::straight_scenario(0.3, 30.0, 15.0);
    m.model.ice.flexural_strength = 31.5e3;
    scenario f = m;
    f.model.hull = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    f.model.ice.thickness *= lam;
    f.model.ice.flexural_strength *= lam;
    f.model.options.breaking_length_speed_coeff /= sl;
    f.model.dt *= sl;
    f.manoeuvre = make_straight(0.3 * sl);
    f.duration *= sl;
    f.output.steady_from *= sl;
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    const double l3 = lam * lam * lam;
    for (auto mod : {&run_result::breaking, &run_result::clearing, &run_result::buoyancy, &run_result::total}) {
        EXPECT_NEAR((rf.*mod).X.mean / ((rm.*mod).X.mean * l3), 1.0, 0.01);
    }
    EXPECT_NEAR(rf.channel_width_mean / (rm.channel_width_mean * lam), 1.0, 1e-6);
}

TEST(FroudeScaling, BackingScalesToo) {
    const double lam = 21.8, sl = std::sqrt(lam);
    scenario m = test::straight_scenario(0.2, 40.0, 25.0);
    m.manoeuvre = make_backing(0.2);
    scenario f = m;
    f.model.hull = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    f.model.ice.thickness *= lam;
    f.model.ice.flexural_strength *= lam;
    f.model.options.breaking_length_speed_coeff /= sl;
    f.model.dt *= sl;
    f.manoeuvre = make_backing(0.2 * sl);
    f.duration *= sl;
    f.output.steady_from *= sl;
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    EXPECT_NEAR(rf.total.X.mean / (rm.total.X.mean * lam * lam * lam), 1.0, 0.01);
}
