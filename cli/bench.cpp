// `ihi bench`: step cost of the Terry Fox model on four paths and over the segment count, public
// API only.
#include "bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "ihi/ihi.hpp"

namespace {

double rss_mb() {
    std::ifstream in("/proc/self/status");
    std::string key;
    while (in >> key) {
        if (key == "VmRSS:") {
            double kb = 0;
            in >> kb;
            return kb / 1024.0;
        }
        std::getline(in, key);
    }
    return 0.0;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size()) - 1, std::ceil(p * static_cast<double>(v.size())) - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
}

struct path_result {
    std::string name;
    long steps = 0;
    double median_us = 0, p99_us = 0, mean_us = 0, first_median_us = 0, last_median_us = 0;
    double rtf = 0, rss_start_mb = 0, rss_end_mb = 0;
    double X = 0, Y = 0, N = 0;
    double update_median_us = 0, other_median_us = 0, update_fraction = 0;
    std::size_t vertices = 0;
};

using sim_factory = std::function<ihi::simulation(std::shared_ptr<const ihi::model>)>;

sim_factory prescribed(std::shared_ptr<const ihi::motion> m) {
    return [m](std::shared_ptr<const ihi::model> model) { return ihi::simulation(std::move(model), m); };
}

path_result bench_path(const std::string& name, const ihi::model_def& def, const sim_factory& make, long steps) {
    auto model = ihi::make_model(def);
    path_result r;
    r.name = name;
    r.steps = steps;
    r.rss_start_mb = rss_mb();
    ihi::simulation sim = make(model);
    std::vector<double> us(static_cast<std::size_t>(steps));
    std::vector<double> upd, other;  // steps with and without a channel update
    double sx = 0, sy = 0, sn = 0;
    std::int64_t last_updates = sim.channel_updates();
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
        const auto a = std::chrono::steady_clock::now();
        sim.step();
        const auto b = std::chrono::steady_clock::now();
        const double dt_us = std::chrono::duration<double, std::micro>(b - a).count();
        us[static_cast<std::size_t>(k)] = dt_us;
        const std::int64_t n_upd = sim.channel_updates();
        (n_upd != last_updates ? upd : other).push_back(dt_us);
        last_updates = n_upd;
        sx += sim.forces().total.X;
        sy += sim.forces().total.Y;
        sn += sim.forces().total.N;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.rss_end_mb = rss_mb();
    r.median_us = percentile(us, 0.5);
    r.p99_us = percentile(us, 0.99);
    double total = 0;
    for (double u : us) total += u;
    r.mean_us = total / static_cast<double>(steps);
    const auto tenth = static_cast<std::ptrdiff_t>(steps / 10);
    r.first_median_us = percentile(std::vector<double>(us.begin(), us.begin() + tenth), 0.5);
    r.last_median_us = percentile(std::vector<double>(us.end() - tenth, us.end()), 0.5);
    r.update_median_us = percentile(upd, 0.5);
    r.other_median_us = percentile(other, 0.5);
    r.update_fraction = static_cast<double>(upd.size()) / static_cast<double>(steps);
    r.vertices = sim.channel_vertex_count();
    r.rtf = static_cast<double>(steps) * def.dt / wall;
    r.X = sx / static_cast<double>(steps);
    r.Y = sy / static_cast<double>(steps);
    r.N = sn / static_cast<double>(steps);
    return r;
}

// The segment sweep: the R = 10 m, 0.3 m/s turn at each segments_per_side (docs/model.md §2.2,
// the channel update rule, is what keeps its cost linear in the segment count).
struct sweep_point {
    int segments_per_side = 0;
    double segment_length_m = 0, update_distance_m = 0;
    path_result r;
};

std::vector<sweep_point> bench_segment_sweep(const ihi::model_def& base, long steps) {
    std::vector<sweep_point> out;
    const auto turn = prescribed(ihi::make_constant_radius(0.3, 10.0, 0.0, ihi::turn_direction::starboard));
    for (int n : {30, 60, 120, 240, 480}) {
        ihi::model_def def = base;
        def.options.segments_per_side = n;
        sweep_point p;
        p.segments_per_side = n;
        const auto model = ihi::make_model(def);
        p.segment_length_m = model->mean_segment_length();
        p.update_distance_m = model->channel_update_distance();
        p.r = bench_path(fmt::format("{} segments per side", n), def, turn, steps);
        out.push_back(std::move(p));
    }
    return out;
}

// The model options of `ihi bench --set options.KEY=VALUE ...`: the keys read as an [options]
// table, one line per --set (an error names the line, i.e. the n-th --set, and the key).
ihi::model_options bench_options(const std::vector<std::pair<std::string, std::string>>& sets) {
    std::string text;
    for (const auto& [key, value] : sets) {
        const std::string prefix = "options.";
        if (key.rfind(prefix, 0) != 0 || key.size() == prefix.size() ||
            key.find('.', prefix.size()) != std::string::npos)
            throw ihi::error(
                ihi::errc::invalid_input,
                fmt::format("ihi bench --set {}={}: only model options can be set (options.KEY; the bench fixes "
                            "the hull, the ice, dt and the paths)",
                            key, value));
        text += key.substr(prefix.size()) + " = " + value + "\n";
    }
    return ihi::read_options_text(text, "ihi bench --set");
}

}  // namespace

int run_bench(const std::string& hull_path, bool quick, const std::string& json_path, bench_part part,
              const std::vector<std::pair<std::string, std::string>>& sets) {
    ihi::model_def def;
    def.hull = ihi::load_hull(hull_path);
    def.dt = 0.01;
    def.options = bench_options(sets);
    std::string sets_text, sets_json;
    for (const auto& [key, value] : sets) {
        sets_text += fmt::format(" --set {}={}", key, value);
        std::string v;
        for (char ch : value) {
            if (ch == '"' || ch == '\\') v += '\\';
            v += ch;
        }
        sets_json += fmt::format("{}\"{}\": \"{}\"", sets_json.empty() ? "" : ", ", key, v);
    }
    const bool do_paths = part != bench_part::sweep, do_sweep = part != bench_part::paths;
    const long steps = quick ? 10000 : 100000;
    // The sweep runs the first part of the turn (the hull breaking ice all round it): 50 s of
    // the 209 s lap, 10 s with --quick.
    const long sweep_steps = quick ? 1000 : 5000;
    std::vector<path_result> results;
    if (do_paths) {
        fmt::print(
            "ihi bench: Terry Fox model ({}), {} segments per side, dt = {} s, {} steps per path, one thread{}\n",
            hull_path, def.options.segments_per_side, def.dt, steps, sets_text);
        results.push_back(bench_path("straight 0.3 m/s", def, prescribed(ihi::make_straight(0.3)), steps));
        results.push_back(
            bench_path("R = 10 m, 0.3 m/s", def,
                       prescribed(ihi::make_constant_radius(0.3, 10.0, 0.0, ihi::turn_direction::starboard)), steps));
        results.push_back(bench_path("pure sway 0.6 m/s, 2.5 m, 200 s", def,
                                     prescribed(ihi::make_pure_sway(0.6, 2.5, 200.0)), steps));
        // Free manoeuvre: 35 deg turning circle in the ice with the dynamics file beside
        // the hull, 900 rpm, from 0.3 m/s (the RK4 open-water forces are four MMG evaluations per step).
        const std::filesystem::path dyn =
            std::filesystem::path(hull_path).parent_path() / "terry_fox_model.dynamics.toml";
        if (std::filesystem::exists(dyn)) {
            ihi::model_def free_def = def;
            free_def.dynamics = ihi::load_dynamics(dyn.string());
            auto law = ihi::make_turning_circle(ihi::units::deg_to_rad(35.0), 0.0, 15.0);
            results.push_back(bench_path(
                "free 35 deg turn, 900 rpm (mode 3)", free_def,
                [law](std::shared_ptr<const ihi::model> model) {
                    ihi::motion_sample s0;
                    s0.velocity.u = 0.3;
                    return ihi::simulation(std::move(model), s0, ihi::actuator_state{{0.0, 15.0}, 0.0, 15.0}, law);
                },
                steps));
        }
        fmt::print("{:<34} {:>10} {:>10} {:>10} {:>16} {:>8} {:>12}\n", "path", "median us", "p99 us", "mean us",
                   "last/first 10%", "RTF", "RSS MB");
        for (const auto& r : results)
            fmt::print("{:<34} {:>10.1f} {:>10.1f} {:>10.1f} {:>16.3f} {:>8.0f} {:>5.1f}->{:<5.1f}\n", r.name,
                       r.median_us, r.p99_us, r.mean_us, r.last_median_us / r.first_median_us, r.rtf, r.rss_start_mb,
                       r.rss_end_mb);
        fmt::print("where the time goes:\n{:<34} {:>16} {:>20} {:>20} {:>16}\n", "path", "update steps",
                   "median update us", "median other us", "channel vertices");
        for (const auto& r : results)
            fmt::print("{:<34} {:>15.1f}% {:>20.1f} {:>20.1f} {:>16}\n", r.name, 100.0 * r.update_fraction,
                       r.update_median_us, r.other_median_us, r.vertices);
    }
    std::vector<sweep_point> sweep;
    if (do_sweep) {
        fmt::print("segment sweep: R = 10 m, 0.3 m/s, dt = {} s, the first {} steps of the turn, one thread{}\n",
                   def.dt, sweep_steps, sets_text);
        sweep = bench_segment_sweep(def, sweep_steps);
        fmt::print("{:>9} {:>11} {:>11} {:>10} {:>10} {:>10} {:>14} {:>12} {:>9}\n", "segments", "segment mm",
                   "update mm", "median us", "p99 us", "mean us", "x median", "update steps", "vertices");
        for (std::size_t i = 0; i < sweep.size(); ++i) {
            const sweep_point& p = sweep[i];
            const std::string ratio =
                i == 0 ? std::string("-") : fmt::format("{:.2f}", p.r.median_us / sweep[i - 1].r.median_us);
            fmt::print("{:>9} {:>11.2f} {:>11.2f} {:>10.1f} {:>10.1f} {:>10.1f} {:>14} {:>11.1f}% {:>9}\n",
                       p.segments_per_side, 1e3 * p.segment_length_m, 1e3 * p.update_distance_m, p.r.median_us,
                       p.r.p99_us, p.r.mean_us, ratio, 100.0 * p.r.update_fraction, p.r.vertices);
        }
        fmt::print("(x median: median cost over that of half the segments; at most linear is <= ~2.2)\n");
    }
    std::string j = "{\n  \"hull\": \"" + hull_path +
                    "\",\n  \"steps_per_path\": " + std::to_string(do_paths ? steps : 0) +
                    ",\n  \"dt_s\": 0.01,\n  \"sets\": {" + sets_json + "},\n  \"paths\": [\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
        const auto& r = results[i];
        j += fmt::format(
            "    {{\"name\": \"{}\", \"median_us\": {:.3f}, \"p99_us\": {:.3f}, \"mean_us\": {:.3f}, \"first10_median_us\": {:.3f}, "
            "\"last10_median_us\": {:.3f}, \"real_time_factor\": {:.2f}, \"rss_start_MB\": {:.2f}, \"rss_end_MB\": {:.2f}, "
            "\"mean_X_N\": {:.6g}, \"mean_Y_N\": {:.6g}, \"mean_N_Nm\": {:.6g}, \"update_step_fraction\": {:.4f}, "
            "\"update_median_us\": {:.3f}, \"other_median_us\": {:.3f}, \"channel_vertices\": {}}}{}\n",
            r.name, r.median_us, r.p99_us, r.mean_us, r.first_median_us, r.last_median_us, r.rtf, r.rss_start_mb, r.rss_end_mb, r.X, r.Y,
            r.N, r.update_fraction, r.update_median_us, r.other_median_us, r.vertices, i + 1 < results.size() ? "," : "");
    }
    j += "  ],\n  \"segment_sweep\": {\"path\": \"R = 10 m, 0.3 m/s\", \"steps\": " +
         std::to_string(do_sweep ? sweep_steps : 0) + ", \"points\": [\n";
    for (std::size_t i = 0; i < sweep.size(); ++i) {
        const sweep_point& p = sweep[i];
        const std::string ratio =
            i == 0 ? std::string("null") : fmt::format("{:.4f}", p.r.median_us / sweep[i - 1].r.median_us);
        const std::string ratio_p99 =
            i == 0 ? std::string("null") : fmt::format("{:.4f}", p.r.p99_us / sweep[i - 1].r.p99_us);
        j += fmt::format(
            "    {{\"segments_per_side\": {}, \"segment_length_m\": {:.9g}, \"update_distance_m\": {:.9g}, "
            "\"median_us\": {:.3f}, "
            "\"p99_us\": {:.3f}, \"mean_us\": {:.3f}, \"median_ratio_per_doubling\": {}, \"p99_ratio_per_doubling\": "
            "{}, "
            "\"update_step_fraction\": {:.4f}, \"update_median_us\": {:.3f}, \"other_median_us\": {:.3f}, "
            "\"channel_vertices\": {}, "
            "\"mean_X_N\": {:.6g}, \"mean_Y_N\": {:.6g}, \"mean_N_Nm\": {:.6g}}}{}\n",
            p.segments_per_side, p.segment_length_m, p.update_distance_m, p.r.median_us, p.r.p99_us, p.r.mean_us, ratio,
            ratio_p99, p.r.update_fraction, p.r.update_median_us, p.r.other_median_us, p.r.vertices, p.r.X, p.r.Y,
            p.r.N, i + 1 < sweep.size() ? "," : "");
    }
    j += "  ]}\n}\n";
    if (!json_path.empty()) {
        std::ofstream out(json_path);
        out << j;
        if (!out) throw ihi::error(ihi::errc::io_error, json_path + ": cannot write");
        fmt::print("wrote {}\n", json_path);
    }
    return 0;
}
