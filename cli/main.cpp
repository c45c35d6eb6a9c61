// The `ihi` command-line tool. Uses the public C++ API only.
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "bench.hpp"
#include "calibrate.hpp"
#include "data_path.hpp"
#include "fmu.hpp"
#include "hull_import.hpp"
#include "hv.hpp"
#include "ihi/ihi.hpp"
#include "ihi/options.hpp"
#include "naval.hpp"
#include "options_file.hpp"
#include "sweep.hpp"
#include "validate.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

int exit_code(const ihi::error& e) { return e.code() == ihi::errc::invalid_input ? 2 : 1; }

// A progress line on stderr when it is a terminal, shown once the run has taken a second.
ihi::progress_fn make_progress(bool quiet) {
    if (quiet || !::isatty(STDERR_FILENO)) return {};
    auto start = std::chrono::steady_clock::now();
    return [start](double frac) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (el < 1.0 && frac < 1.0) return;
        const double eta = frac > 0 ? el * (1.0 - frac) / frac : 0.0;
        std::fprintf(stderr, "\r  %5.1f%%  elapsed %6.1f s  remaining %6.1f s", 100.0 * frac, el, eta);
        if (frac >= 1.0) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };
}

class realtime_pacer {
public:
    explicit realtime_pacer(double dt) : dt_(dt) {}
    ihi::step_fn hook() {
        return [this](std::int64_t k, double t) {
            if (k == 1) start_ = std::chrono::steady_clock::now() - std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(dt_));
            const auto due = start_ + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(t));
            const auto now = clock::now();
            const double late = std::chrono::duration<double>(now - due).count();
            if (late > dt_) {
                ++overruns_;
                worst_ = std::max(worst_, late);
                if (overruns_ <= 10) fmt::print(stderr, "ihi: --realtime: step {} (t = {:g} s) overran its slot by {:.1f} ms\n", k, t, 1e3 * (late - dt_));
            } else if (now < due) {
                std::this_thread::sleep_until(due);
            }
            ++steps_;
        };
    }
    void report() const {
        fmt::print("realtime   {} steps paced at dt = {:g} s: {} overran their slot{}\n", steps_, dt_, overruns_,
                   overruns_ > 0 ? fmt::format(" (worst {:.1f} ms late)", 1e3 * (worst_ - dt_)) : "");
    }

private:
    using clock = std::chrono::steady_clock;
    double dt_;
    clock::time_point start_{};
    std::int64_t steps_ = 0, overruns_ = 0;
    double worst_ = 0.0;
};

// A mean that is zero to within rounding against the largest load of the table `scale`.
double zero_noise(double v, double scale) { return std::abs(v) <= 1e-9 * scale ? 0.0 : v; }

// The IMO MSC.137(76) criteria of a standard free manoeuvre, each with its state.
void print_imo(const ihi::run_result& r) {
    for (const auto& c : r.imo) {
        switch (c.status) {
            case ihi::imo_status::pass:
            case ihi::imo_status::fail:
                fmt::print("imo        {:<28} {:.4g} (limit {:g}): {}\n", c.name, c.value, c.limit,
                           ihi::imo_status_name(c.status));
                break;
            case ihi::imo_status::not_reached:
                fmt::print("imo        {:<28} not reached (the run ended before this index; limit {:g})\n", c.name,
                           c.limit);
                break;
            case ihi::imo_status::not_applicable:
                fmt::print(
                    "imo        {:<28} not applicable (a run in ice; the IMO standards are for open water){}\n", c.name,
                    std::isfinite(c.value) ? fmt::format(": {:.4g}, open-water limit {:g}", c.value, c.limit) : "");
                break;
        }
    }
}

// What the ice field holds beyond the background [ice] ("" for level ice alone): the console's
// ice line and the Lindqvist cross-check use the background ice only.
std::string background_only(const ihi::scenario& s) {
    const auto& c = s.model.initial_channel;
    std::vector<std::string> parts;
    if (!s.model.ice_regions.empty()) parts.push_back(fmt::format("{} region(s) of their own ice", s.model.ice_regions.size()));
    if (!s.model.ice_grid.empty() || s.model.ice_random.enabled) parts.push_back("a gridded or random ice field");
    if (!c.existing.empty()) {
        // What the open water at t = 0 is, not how many pieces it is built from.
        std::vector<std::string> what;
        if (!s.channel_source.track.empty())
            what.push_back(fmt::format("an existing channel {:g} m wide along a track of {} point(s)",
                                       s.channel_source.width, s.channel_source.track.size()));
        if (!s.channel_source.file.empty()) what.push_back("the existing channel of " + s.channel_source.file);
        if (what.empty()) what.push_back("open water from t = 0 (leads, polynyas)");
        std::string w;
        for (std::size_t i = 0; i < what.size(); ++i) w += (i ? " and " : "") + what[i];
        parts.push_back(w);
    }
    if (!c.ice_edge.empty()) parts.push_back("an ice edge polyline");
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
    return out;
}

// Lindqvist's straight-ahead resistance: the v -> 0 terms, the total with its speed factors, the
// ratio ihi / Lindqvist and which hull angles were used (measured where).
void print_lindqvist(const ihi::scenario& s, const ihi::run_result& r) {
    const auto m = ihi::make_model(s.model);
    const auto l = ihi::lindqvist_resistance(*m, ihi::nominal_speed(s));
    const ihi::hull_particulars hp = ihi::hull_check(s.model.hull);
    auto deg = [](double a) { return ihi::units::rad_to_deg(a); };
    fmt::print(
        "lindqvist  R = {:.4g} N at {:.3g} m/s; v -> 0 terms: crushing {:.3g}, bending {:.3g}, submersion {:.3g} N "
        "(R = (R_c + R_b)(1 + 1.4 v/sqrt(g h)) + R_s (1 + 9.4 v/sqrt(g L)))\n",
        l.total, ihi::nominal_speed(s), l.crushing, l.bending, l.submersion);
    if (l.total > 0.0) fmt::print("ratio      ihi / Lindqvist = -X_total / R = {:.3g}\n", -r.total.X.mean / l.total);
    if (!background_only(s).empty())
        fmt::print("note       Lindqvist uses the background [ice] only, not the ice field's {}\n", background_only(s));
    fmt::print(
        "angles     Lindqvist uses phi {:.1f} deg (psi at the stem with the waterline angle of the first resampled "
        "segment) "
        "and alpha {:.1f} deg at y = B/4; the hull file's first two nodes give phi {:.1f} deg (`ihi hull check`)\n",
        deg(l.stem_angle), deg(l.entrance_angle), deg(hp.stem_angle));
}

void print_result(const ihi::scenario& s, const ihi::run_result& r) {
    fmt::print("scenario   {}  ({} at {:.3g} m/s, {:g} s, dt {:g} s)\n", s.name, ihi::manoeuvre_type(s), ihi::nominal_speed(s),
               s.duration, s.model.dt);
    if (!s.model.open_water) {
        const ihi::ice_def ice = ihi::complete_ice(s.model.ice, s.model.hull.scale);
        fmt::print("ice        preset {} ({}): h {:.4g} m, sigma_f {:.4g} kPa, E {:.4g} MPa, sigma_c {:.4g} kPa, mu {:g}\n",
                   ihi::to_string(ice.preset), s.model.ice.preset == ihi::ice_preset::automatic ? "from the hull's scale" : "set in the scenario",
                   ice.thickness, 1e-3 * ice.flexural_strength, 1e-6 * ice.elastic_modulus, 1e-3 * ice.crushing_strength, ice.friction);
        fmt::print("water      {:g} kg/m^3 ({})\n", ice.water_density,
                   s.model.ice.water_density > 0.0 ? "set in the scenario"
                   : s.model.hull.scale < 1.0      ? "fresh tank water: the default for a model-scale hull"
                                                   : "sea water: the default for a full-scale hull");
        if (!background_only(s).empty()) fmt::print("ice field  {}: the line above is the background [ice] only\n", background_only(s));
    }
    fmt::print("window     {:g} s .. {:g} s (mean over the steady window)\n", r.steady_from, r.steady_to);
    if (!r.window_note.empty()) fmt::print(stderr, "ihi: warning: {}\n", r.window_note);
    for (const auto& w : s.warnings) fmt::print(stderr, "ihi: warning: {}\n", w.second);
    for (const auto& w : r.run_warnings) fmt::print(stderr, "ihi: warning: {}\n", w.second);
    fmt::print("{:<10} {:>12} {:>12} {:>12}\n", "module", "X [N]", "Y [N]", "N [N m]");
    // Means that are zero to within rounding (e.g. Y of a straight run, -4.4e-10 N) print as 0.
    const double L = s.model.hull.length;
    double scale = 0.0;
    for (const ihi::force_stats* f : {&r.breaking, &r.clearing, &r.buoyancy, &r.total})
        scale = std::max({scale, std::abs(f->X.mean), std::abs(f->Y.mean), std::abs(f->N.mean) / L});
    auto row = [&](const char* name, const ihi::force_stats& f) {
        fmt::print("{:<10} {:>12.4g} {:>12.4g} {:>12.4g}\n", name, zero_noise(f.X.mean, scale),
                   zero_noise(f.Y.mean, scale), zero_noise(f.N.mean, scale * L));
    };
    row("breaking", r.breaking);
    row("clearing", r.clearing);
    row("buoyancy", r.buoyancy);
    row("total", r.total);
    if (r.channel_width_mean > 0)
        fmt::print("channel    width {:.4g} m (min {:.4g}, max {:.4g})\n", r.channel_width_mean, r.channel_width_min, r.channel_width_max);
    fmt::print("speed      {} steps in {:.3g} s wall: {:.3g} us/step, real-time factor {:.3g}\n", r.steps, r.wall_time,
               1e6 * r.wall_time_per_step, r.real_time_factor);
    for (const auto& [k, v] : r.indices) fmt::print("index      {:<28} {:.5g}\n", k, v);
    print_imo(r);
    if (s.model.options.segments_per_side < ihi::converged_segments_per_side)
        fmt::print(
            "warning    options.segments_per_side = {} is below the converged range (>= {}; `ihi hull check "
            "--segments-per-side`)\n",
            s.model.options.segments_per_side, ihi::converged_segments_per_side);
    const std::string type = ihi::manoeuvre_type(s);
    if (type == "straight") print_lindqvist(s, r);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ihi: ship manoeuvring in level ice (the IHI model)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(ihi::library_version()));

    auto* run = app.add_subcommand("run", "run a scenario and write its output directory");
    std::string scenario_path, out_dir;
    bool quiet = false;
    run->add_option("scenario", scenario_path, "scenario file (TOML)")->required();
    run->add_option("-o,--output", out_dir, "output directory (written complete or not at all)")->required();
    run->add_flag("-q,--quiet", quiet, "no progress line and no table");
    std::vector<std::string> run_sets;
    run->add_option("--set", run_sets, "KEY=VALUE: replace a scenario key first (dotted key, TOML value; a bare word is a string), e.g. --set options.breaking_process=cusp_cycle; repeatable");
    std::string run_options;
    run->add_option(
        "--options", run_options,
        "TOML file with an [options] table (e.g. calibrated_options.toml of ihi calibrate) applied before any --set");
    bool realtime = false;
    run->add_flag("--realtime", realtime, "pace the run against the wall clock (one simulated second per second); report steps that overrun");

    auto* hull = app.add_subcommand("hull", "hull files: generate, check, import, import-offsets, export-mesh, show");
    hull->require_subcommand(1);
    auto* gen = hull->add_subcommand("generate", "generate a hull file from a parametric description");
    std::string params_path, hull_out;
    double scale_ratio = 0.0;
    gen->add_option("params", params_path, "hull parameter file (TOML, full scale)")->required();
    gen->add_option("-o,--output", hull_out, "hull file to write")->required();
    gen->add_option("--scale-ratio", scale_ratio, "geometric scale ratio lambda (full/model), overrides the file");
    auto* check = hull->add_subcommand("check", "load and validate a hull file, print its particulars");
    hull_check_options hco;
    check->add_option("hull", hco.hull, "hull file")->required();
    check
        ->add_option("--water-density-kgpm3", hco.water_density,
                     "water density for C_B (default 1000 for a model, 1025 at full scale)")
        ->check(CLI::Range(900.0, 1100.0));
    check->add_option("--segments-per-side", hco.segments_per_side, "options.segments_per_side to check (default 60)")
        ->check(CLI::Range(3, 100000));
    estimate_cli_options eco;
    auto* estimate = add_dynamics_command(app, eco);
    register_hull_import_commands(*hull);  // import, import-offsets, export-mesh, show, bench-import

    auto* bench = app.add_subcommand("bench",
                                     "step cost on four paths (median / p99 per step, real-time factor, memory) and "
                                     "over segments_per_side (R = 10 m turn)");
    bool bench_quick = false;
    std::string bench_json = "bench.json", bench_hull = "hulls/terry_fox_model.toml";
    std::string bench_only;
    bench->add_flag("--quick", bench_quick,
                    "10 000 steps per path instead of 100 000, 1000 instead of 5000 per sweep point");
    bench->add_option("-o,--output,--json", bench_json, "JSON file to write (default bench.json)");
    bench->add_option("--only", bench_only, "paths: the four paths only; sweep: the segment sweep only (default: both)")
        ->check(CLI::IsMember({"paths", "sweep"}));
    bench->add_option("--hull", bench_hull, "hull file (default hulls/terry_fox_model.toml)");
    std::vector<std::string> bench_sets;
    bench->add_option("--set", bench_sets,
                      "KEY=VALUE: set a model option on every path and sweep point first (options.KEY only, TOML "
                      "value; a bare word is a string), e.g. --set options.breaking_process=cusp_cycle; repeatable");

    auto* val = app.add_subcommand("validate", "run the Terry Fox matrix and write the comparison report (report.html, results.json)");
    validate_options vo;
    val->add_option("-o,--output", vo.out, "output directory (written complete or not at all; required)");
    val->add_option("--measured", vo.measured, "measured-data CSV (validation/README.md)");
    val->add_option("--cases", vo.cases, "comma-separated globs over case ids, e.g. 'straight_*,turn_r10_v030'");
    val->add_option("-j,--jobs", vo.jobs, "parallel simulations (default: one per core)")->check(CLI::Range(0, 1024));
    val->add_option("--matrix", vo.matrix, "folder of case scenario files (default validation/terry_fox)");
    val->add_option("--set", vo.sets, "KEY=VALUE: replace a key in every case first (dotted key, TOML value; a bare word is a string), e.g. --set options.breaking_process=cusp_cycle; repeatable");
    val->add_flag("--quick", vo.quick, "statistics windows cut to a quarter (for tests)");
    bool no_checks = false, with_checks = false;
    val->add_flag("--no-checks", no_checks, "skip the numerical checks (dt, segments, Froude scaling)");
    val->add_flag(
           "--checks", with_checks,
           "run the numerical checks of the selected cases also with --cases (default: with the whole matrix only)")
        ->excludes("--no-checks");
    val->add_option("--conditions", vo.conditions, "as-run conditions CSV: each listed case also runs at its measured ice, speed and drift (validation/README.md)");
    val->add_option("--samples", vo.samples, "Monte-Carlo samples per case over the input uncertainties (P5/P50/P95 bands; validation/README.md)")
        ->check(CLI::Range(1, 100000));
    val->add_option("--seed", vo.seed, "seed of the samples (default 1): the same seed gives the same bytes");
    val->add_option("--uncertainty", vo.uncertainty, "TOML file of input uncertainties replacing the defaults (with --samples)");
    val->add_option("--shard", vo.shard, "I/N: run only every N-th job (the I-th of each N, longest first) into -o, as a shard for ihi validate merge");
    val->add_option("--options", vo.options_file,
                    "TOML file with an [options] table (e.g. calibrated_options.toml of ihi calibrate) applied to "
                    "every case before any --set");
    auto* val_merge = val->add_subcommand("merge", "join the shard directories of one validation (--shard 1/N .. N/N) into the directory a single run writes");
    validate_merge_options vmo;
    val_merge->add_option("dirs", vmo.dirs, "the shard directories, every shard exactly once")->required();
    val_merge->add_option("-o,--output", vmo.out, "output directory (written complete or not at all)")->required();

    auto* cal = app.add_subcommand("calibrate",
                                   "fit calibration factors to measured straight-ahead resistance, predict the other "
                                   "measured cases, write calibrated_options.toml");
    calibrate_options co;
    cal->add_option("--measured", co.measured,
                    "measured-data CSV (validation/README.md); its straight-ahead X values are fitted")
        ->required();
    cal->add_option("--fit", co.fit,
                    "comma-separated factors to fit (default breaking_factor; allowed: breaking_factor, "
                    "clearing_factor, buoyancy_factor)");
    cal->add_option("--matrix", co.matrix, "folder of case scenario files (default validation/terry_fox)");
    cal->add_option("--cases", co.cases, "comma-separated globs over case ids (fit and predicted cases)");
    cal->add_option("-j,--jobs", co.jobs, "parallel simulations (default: one per core)")->check(CLI::Range(0, 1024));
    cal->add_option("--options", co.options_file,
                    "TOML file with an [options] table applied to every case before any --set");
    cal->add_option("--set", co.sets,
                    "KEY=VALUE: replace a key in every case first (as ihi validate --set); repeatable");
    cal->add_option("--max-iterations", co.max_iterations, "iterations of the least squares (default 20)");
    cal->add_flag("--quick", co.quick, "statistics windows cut to a quarter (for tests)");
    cal->add_option("-o,--output", co.out, "output directory (written complete or not at all)")->required();

    auto* hv = app.add_subcommand("hv", "h-v icebreaking capability: the speed a self-propelled scenario reaches in each ice thickness");
    hv_options hvo;
    hv->add_option("scenario", hvo.scenario, "scenario file with manoeuvre.type = \"self_propelled\"")->required();
    hv->add_option("--thickness-m", hvo.thickness, "ice thicknesses [m], comma-separated")->required()->delimiter(',');
    hv->add_option("-o,--output", hvo.out, "CSV file to write (thickness_m,speed_mps,...)");
    hv->add_option("-j,--jobs", hvo.jobs, "parallel simulations (default: one per core)")->check(CLI::Range(0, 1024));

    auto* fmu = app.add_subcommand("fmu", "package a scenario as an FMI 2.0 co-simulation FMU (and its OSP model description)");
    fmu_options fo;
    fmu->add_option("scenario", fo.scenario, "scenario file (TOML): hull, ice, options, dt; dynamics for the free variant");
    fmu->add_option("-o,--output", fo.out, "FMU file to write (NAME.fmu; NAME_OspModelDescription.xml is written beside it)");
    fmu->add_flag("--variables-table", fo.variables_table,
                  "print the variables of both variants as the Markdown tables of docs/fmu.md and exit");
    fmu->add_option("--variant", fo.variant, "host (the simulator owns the dynamics), free (ihi integrates the ship) or auto (default: free for a free manoeuvre)");
    fmu->add_option("--binary", fo.binary, "the ihi_fmu.so to package (default: the one built or installed with this ihi)");
    sweep_command swc;
    register_sweep(app, swc);
    auto* opts = app.add_subcommand("options", "list the model options of a scenario's [options] table: key, default, allowed range, meaning");
    bool opts_markdown = false, opts_toml = false;
    opts->add_flag("--markdown", opts_markdown,
                   "as the Markdown tables of docs/options.md (generated from the library's table of options)");
    opts->add_flag("--toml", opts_toml, "the defaults as an [options] table that a scenario takes as it is");

    CLI11_PARSE(app, argc, argv);
    // Relative input paths not found from the current directory are looked up in the data
    // folders (cli/data_path.hpp: $IHI_DATA_DIR, then the installed <prefix>/share/ihi). A file
    // found nowhere is reported here with every folder tried.
    const bool bench_hull_given = bench->count("--hull") > 0, matrix_given = val->count("--matrix") > 0;
    for (const auto& [given, path] : {std::pair{static_cast<bool>(*run), &scenario_path},
                                      {static_cast<bool>(*gen), &params_path},
                                      {static_cast<bool>(*check), &hco.hull},
                                      {static_cast<bool>(*estimate), &eco.hull},
                                      {static_cast<bool>(*hv), &hvo.scenario},
                                      {*bench && bench_hull_given, &bench_hull},
                                      {*val && matrix_given, &vo.matrix},
                                      {*val && !vo.measured.empty(), &vo.measured},
                                      {*val && !vo.uncertainty.empty(), &vo.uncertainty},
                                      {*val && !vo.conditions.empty(), &vo.conditions},
                                      {*val && !vo.options_file.empty(), &vo.options_file},
                                      {*run && !run_options.empty(), &run_options},
                                      {static_cast<bool>(*cal), &co.measured},
                                      {*cal && cal->count("--matrix") > 0, &co.matrix},
                                      {*cal && !co.options_file.empty(), &co.options_file},
                                      {*fmu && !fo.scenario.empty(), &fo.scenario},
                                      {*swc.cmd && !swc.file.empty(), &swc.file}}) {
        if (path->empty()) continue;
        *path = ihi::cli::resolve_data_path(*path);
        if (given && !std::filesystem::exists(*path)) {
            fmt::print(stderr, "ihi: {}: file not found{}\n", *path, ihi::cli::not_found_hint(*path));
            return 2;
        }
    }
    try {
        if (*run) {
            const ihi::scenario s =
                ihi::load_scenario(scenario_path, ihi::cli::scenario_overrides(run_options, run_sets));
            std::signal(SIGINT, on_signal);
            std::signal(SIGTERM, on_signal);
            // --realtime: step k is due at start + k dt; a step that finishes after the next one
            // was due has overrun its slot.
            realtime_pacer pacer(s.model.dt);
            const ihi::run_result r = ihi::run_scenario_to_directory(s, out_dir, realtime ? ihi::progress_fn{} : make_progress(quiet), &g_stop,
                                                                     realtime ? pacer.hook() : ihi::step_fn{});
            if (realtime) pacer.report();
            if (!quiet) {
                print_result(s, r);
                fmt::print("output     {}\n", out_dir);
            }
        } else if (*gen) {
            ihi::hull_params p = ihi::load_hull_params(params_path);
            if (scale_ratio != 0.0) {
                if (!(scale_ratio >= 1.0 && scale_ratio <= 1000.0)) {
                    fmt::print(stderr, "ihi: --scale-ratio: {:g} is out of range (allowed: [1, 1000])\n", scale_ratio);
                    return 2;
                }
                p.scale = 1.0 / scale_ratio;
            }
            const ihi::hull_def h = ihi::generate_hull(p);
            const std::string header = fmt::format(
                "Generated by `ihi hull generate {}{}` (ihi {}). Do not edit by hand: edit the parameters\n"
                "and regenerate. Frame: body axes, origin at the centre of mass, x forward, y starboard, metres.",
                params_path, scale_ratio != 0.0 ? fmt::format(" --scale-ratio {:g}", scale_ratio) : "", ihi::library_version());
            ihi::save_hull(h, hull_out, header);
            fmt::print("wrote {} ({} nodes per side, L {:.4g} m, B {:.4g} m, T {:.4g} m, mass {:.4g} kg)\n", hull_out,
                       h.starboard.size(), h.length, h.beam, h.draught, h.mass);
        } else if (*val && *val_merge) {
            return run_validate_merge(vmo);
        } else if (*val) {
            // The checks run with the whole matrix; with --cases only when asked (--checks).
            vo.checks = !no_checks && (with_checks || vo.cases.empty());
            out_dir = vo.out;
            std::signal(SIGINT, on_signal);
            std::signal(SIGTERM, on_signal);
            return run_validate(vo, &g_stop);
        } else if (*cal) {
            out_dir = co.out;
            std::signal(SIGINT, on_signal);
            std::signal(SIGTERM, on_signal);
            return run_calibrate(co, &g_stop);
        } else if (*fmu) {
            return run_fmu(fo);
        } else if (*hv) {
            return run_hv(hvo);
        } else if (*opts) {
            if (opts_markdown)
                fmt::print("{}", ihi::options_markdown());
            else if (opts_toml)
                fmt::print("{}", ihi::options_toml(ihi::model_options{}));
            else
                for (const ihi::option_info& d : ihi::model_option_table())
                    fmt::print("{:<28} {:<15} default {:<24} allowed {}\n  {}\n", d.file_key(), d.module,
                               ihi::option_default_text(d), d.allowed(), d.doc);
            return 0;
        } else if (*swc.cmd) {
            return run_sweep_command(swc);
        } else if (*bench) {
            return run_bench(bench_hull, bench_quick, bench_json,
                             bench_only == "paths"   ? bench_part::paths
                             : bench_only == "sweep" ? bench_part::sweep
                                                     : bench_part::all,
                             ihi::cli::parse_sets(bench_sets));
        } else if (*check) {
            return run_hull_check(hco);
        } else if (*estimate) {
            return run_dynamics_estimate(eco);
        }
    } catch (const ihi::error& e) {
        if (e.code() == ihi::errc::interrupted) {
            fmt::print(stderr, "\nihi: {}: no output written to {}\n", e.what(), out_dir);
            return 130;
        }
        fmt::print(stderr, "ihi: {}\n", e.what());
        return exit_code(e);
    } catch (const std::exception& e) {
        fmt::print(stderr, "ihi: internal error: {}\n", e.what());
        return 1;
    }
    return 0;
}
