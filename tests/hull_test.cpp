#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/channel.hpp"
#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;
namespace fs = std::filesystem;

namespace {
std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
}  // namespace

TEST(Hull, EveryHullFileLoads) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(test::source_path("hulls"))) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".toml" || name.find(".params.") != std::string::npos ||
            name.find(".dynamics.") != std::string::npos)
            continue;
        EXPECT_NO_THROW(load_hull(e.path().string())) << name;
        ++n;
    }
    EXPECT_GE(n, 2);
}

TEST(Hull, CommittedTerryFoxFilesMatchTheGenerator) {
    // The hull files are generated from ONE parametric description; they must be up to date.
    hull_params p = load_hull_params(test::source_path("hulls/terry_fox.params.toml"));
    const hull_def full = generate_hull(p);
    p.scale = 1.0 / 21.8;
    const hull_def model = generate_hull(p);
    const hull_def full_file = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    const hull_def model_file = load_hull(test::source_path("hulls/terry_fox_model.toml"));
    ASSERT_EQ(full.starboard.size(), full_file.starboard.size());
    ASSERT_EQ(model.starboard.size(), model_file.starboard.size());
    for (std::size_t i = 0; i < full.starboard.size(); ++i) {
        EXPECT_NEAR(full.starboard[i].x, full_file.starboard[i].x, 1e-6);
        EXPECT_NEAR(model.starboard[i].y, model_file.starboard[i].y, 1e-7);
        EXPECT_NEAR(model.starboard[i].psi, model_file.starboard[i].psi, 1e-7);
        // Geometric similarity: model = full / 21.8, angles equal.
        EXPECT_NEAR(model_file.starboard[i].x * 21.8, full_file.starboard[i].x, 1e-5);
        EXPECT_NEAR(model_file.starboard[i].psi, full_file.starboard[i].psi, 1e-7);
    }
    EXPECT_NEAR(model_file.mass * std::pow(21.8, 3), full_file.mass, 1e-3 * full_file.mass);
}

TEST(Hull, GeneratedAnglesFollowTheParameters) {
    const hull_params p = load_hull_params(test::source_path("hulls/terry_fox.params.toml"));
    const hull_def h = generate_hull(p);
    // At the stem: tan psi = tan phi / sin alpha = tan 22 / sin 30 -> psi = 38.94 deg.
    EXPECT_NEAR(units::rad_to_deg(h.starboard.front().psi), units::rad_to_deg(std::atan(std::tan(p.stem_angle) / std::sin(p.entrance_angle))), 1e-6);
    // Midbody: psi = 90 - flare = 80 deg.
    double psi_mid = 0;
    for (const auto& n : h.starboard)
        if (std::abs(n.x) < 1.0) psi_mid = n.psi;
    EXPECT_NEAR(units::rad_to_deg(psi_mid), 80.0, 1e-9);
    // Transom rake.
    EXPECT_NEAR(units::rad_to_deg(h.starboard.back().psi), 35.0, 1e-9);
}

TEST(Hull, ModelSegmentsFormACounterClockwiseSymmetricWaterline) {
    model_def d;
    d.hull = load_hull(test::source_path("hulls/terry_fox_model.toml"));
    for (int n : {20, 60, 121}) {
        d.options.segments_per_side = n;
        const auto m = make_model(d);
        ASSERT_EQ(m->segments().size(), static_cast<std::size_t>(2 * n));
        EXPECT_TRUE(geometry::is_counterclockwise(m->waterline()));
        EXPECT_TRUE(geometry::is_simple(m->waterline()));
        // Port mirrors starboard.
        for (int i = 0; i < n; ++i) {
            const auto& s = m->segments()[i];
            const auto& p = m->segments()[2 * n - 1 - i];
            EXPECT_NEAR(s.p1.x, p.p2.x, 1e-12);
            EXPECT_NEAR(s.p1.y, -p.p2.y, 1e-12);
            EXPECT_NEAR(s.normal.y, -p.normal.y, 1e-12);
        }
        // Outward normals: the starboard midbody normal points to +y.
        EXPECT_GT(m->segments()[n / 2].normal.y, 0.99);
        // Corners kept: the beam and the extremes are those of the hull file.
        EXPECT_NEAR(m->max_beam(), 2 * 0.401376147, 1e-6);
    }
}

TEST(Hull, SaveAndLoadRoundTrip) {
    const hull_def h = load_hull(test::source_path("hulls/terry_fox_model.toml"));
    const std::string p = (test::test_dir() / "ihi_hull_roundtrip.toml").string();
    save_hull(h, p, "round trip");
    const hull_def g = load_hull(p);
    EXPECT_EQ(g.starboard.size(), h.starboard.size());
    EXPECT_NEAR(g.mass, h.mass, 1e-6);
    fs::remove(p);
    EXPECT_FALSE(slurp(test::source_path("hulls/terry_fox_model.toml")).empty());
}
