// Google Benchmark micro-benchmarks of the step's parts: contact clipping, each force module,
// the channel update. Build with -DIHI_BUILD_BENCH=ON; run build/bench/ihi_micro_bench.
#include <benchmark/benchmark.h>

#include <cmath>

#include "forces/modules.hpp"
#include "geometry/channel.hpp"
#include "geometry/contact.hpp"
#include "ihi/ihi.hpp"

using namespace ihi;

namespace {
std::shared_ptr<const model> terry_fox() {
    model_def d;
    d.hull = load_hull(std::string(IHI_SOURCE_DIR) + "/hulls/terry_fox_model.toml");
    return make_model(d);
}

// A simulation 25 s into a straight run: a realistic channel around the hull.
simulation warmed(const std::shared_ptr<const model>& m, std::shared_ptr<const motion> mo) {
    simulation s(m, std::move(mo));
    for (int k = 0; k < 2500; ++k) s.step();
    return s;
}
}  // namespace

static void BM_Step_Straight(benchmark::State& st) {
    auto m = terry_fox();
    simulation s = warmed(m, make_straight(0.3));
    for (auto _ : st) s.step();
}
BENCHMARK(BM_Step_Straight);

static void BM_Step_Turn_R10(benchmark::State& st) {
    auto m = terry_fox();
    simulation s = warmed(m, make_constant_radius(0.3, 10.0, 0.0, turn_direction::starboard));
    for (auto _ : st) s.step();
}
BENCHMARK(BM_Step_Turn_R10);

static void BM_ContactClipping(benchmark::State& st) {
    // All 120 waterline segments against the channel of a warmed straight run.
    auto m = terry_fox();
    simulation s = warmed(m, make_straight(0.3));
    geometry::channel_index idx;
    geometry::channel_tracker tr(std::vector<ring>{}, 0.0, 0.0, 0.0);
    std::map<std::int64_t, std::vector<polygon_with_holes>> one{{0, s.channel()}};
    idx.update(one, 0.0, nullptr);
    const pose q = s.state().pose;
    ring wl;
    for (const auto& v : m->waterline()) wl.push_back({q.x + 0.01 + v.x, q.y + v.y});
    std::vector<geometry::contact_piece> out;
    for (auto _ : st) {
        out.clear();
        for (std::size_t i = 0; i < wl.size(); ++i)
            geometry::clip_segment(idx, wl[i], wl[(i + 1) % wl.size()], 1e-6, 0.25, out);
        benchmark::DoNotOptimize(out.data());
    }
}
BENCHMARK(BM_ContactClipping);

static void BM_BreakingLineLoad(benchmark::State& st) {
    const auto ice = forces::make_ice_constants(ice_def{});
    model_options o;
    double psi = 0.5;
    for (auto _ : st) {
        benchmark::DoNotOptimize(forces::breaking_line_load(ice, o, {psi, 0.3, 0.1}));
        psi = psi < 1.5 ? psi + 1e-3 : 0.5;
    }
}
BENCHMARK(BM_BreakingLineLoad);

static void BM_ClearingLineLoad(benchmark::State& st) {
    const auto ice = forces::make_ice_constants(ice_def{});
    model_options o;
    double psi = 0.5;
    for (auto _ : st) {
        benchmark::DoNotOptimize(forces::clearing_line_load(ice, o, {psi, 0.3, 0.1}, failure_mode::bending, 0.3));
        psi = psi < 1.5 ? psi + 1e-3 : 0.5;
    }
}
BENCHMARK(BM_ClearingLineLoad);

static void BM_BuoyancyPanel(benchmark::State& st) {
    const auto ice = forces::make_ice_constants(ice_def{});
    double psi = 0.5;
    for (auto _ : st) {
        benchmark::DoNotOptimize(forces::panel_buoyancy_force(ice, 0.01, psi, {0.6, 0.8}, {0.3, 0.01}));
        psi = psi < 1.5 ? psi + 1e-3 : 0.5;
    }
}
BENCHMARK(BM_BuoyancyPanel);

static void BM_ChannelUpdate(benchmark::State& st) {
    // One absorption of the waterline into a straight channel (tiles of one ship length);
    // argument 0: exact CGAL union, 1: the double-precision union (the default path).
    auto m = terry_fox();
    simulation s = warmed(m, make_straight(0.3));
    const auto base = s.channel();
    std::vector<ring> rings;
    for (const auto& p : base) rings.push_back(p.outer);
    const double L = m->def().hull.length;
    geometry::channel_tracker tr(rings, L, 1e-7, 1e-6, {-0.5 * L, -0.5 * L}, st.range(0) == 1);
    const pose q = s.state().pose;
    double dx = 0.0;
    for (auto _ : st) {
        ring wl;
        for (const auto& v : m->waterline()) wl.push_back({q.x + dx + v.x, q.y + v.y});
        tr.absorb(wl, true);
        dx += 0.032;
    }
}
BENCHMARK(BM_ChannelUpdate)->Arg(0)->Arg(1);
