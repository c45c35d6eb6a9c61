// `ihi validate`: the Terry Fox matrix, the comparison with measured data and the report.
// Public C++ API only; the report is one self-contained HTML file with inline SVG. run_validate
// is the list of the sections (validate_sections.hpp); the figures are in validate_figures.cpp,
// results.json and report.html in validate_report.cpp.
#include "validate.hpp"

#include <cctype>

#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "ihi/ihi.hpp"
#include "options_file.hpp"
#include "validate_sections.hpp"

namespace fs = std::filesystem;

namespace ihi::cli::validate {

double lambda_of(const ihi::scenario& s) { return s.model.hull.scale > 0 ? 1.0 / s.model.hull.scale : 1.0; }

// Writes a file completely or throws.
void write_file(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw ihi::error(ihi::errc::io_error, p.string() + ": cannot write");
}

case_index::case_index(const std::vector<job>& jobs) : jobs_(jobs) {
    for (const auto& j : jobs) by_id_[j.id] = &j;
}

bool case_index::has(const std::string& id) const { return by_id_.count(id) && by_id_.at(id)->write_dir; }

int comparisons::inside() const {
    int n = 0;
    for (const auto& c : cmp) n += c.inside ? 1 : 0;
    return n;
}

std::vector<std::string> split_nonempty(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep))
        if (!cur.empty()) out.push_back(cur);
    return out;
}

namespace {

bool selected(const std::string& id, const std::vector<std::string>& globs) {
    if (globs.empty()) return true;
    for (const auto& g : globs)
        if (::fnmatch(g.c_str(), id.c_str(), 0) == 0) return true;
    return false;
}

// 4. Runs every job on the library's case pool (ihi::run_case_pool), in order, matrix cases
// into `runs_dir`/<id>; stops at the first failure and throws it.
int pool_threads(int jobs_option, std::size_t n) {
    const int threads = jobs_option > 0 ? jobs_option : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return std::max(1, std::min<int>(threads, static_cast<int>(n)));
}

void run_jobs(std::vector<job>& jobs, std::size_t n_checks, int jobs_option, const fs::path& runs_dir,
              const std::atomic<bool>* cancel, bool samples = false) {
    const int threads = pool_threads(jobs_option, jobs.size());
    if (samples) {
        fmt::print("ihi validate: {} sample runs on {} threads\n", jobs.size(), threads);
    } else {
        const auto n_as_run = static_cast<std::size_t>(
            std::count_if(jobs.begin(), jobs.end(), [](const job& j) { return !j.as_run_of.empty(); }));
        if (n_as_run)
            fmt::print("ihi validate: {} cases + {} as-run runs + {} check runs on {} threads\n", jobs.size() - n_checks - n_as_run, n_as_run,
                       n_checks, threads);
        else
            fmt::print("ihi validate: {} cases + {} check runs on {} threads\n", jobs.size() - n_checks, n_checks, threads);
    }
    std::mutex print_mutex;
    int done = 0;
    const auto outcomes = ihi::run_case_pool(
        jobs.size(),
        [&](std::size_t i) {
            const job& j = jobs[i];
            ihi::run_result r = j.write_dir
                                    ? ihi::run_scenario_to_directory(j.sc, (runs_dir / j.id).string(), {}, cancel)
                                    : ihi::run_scenario(j.sc);
            if (cancel && cancel->load()) throw ihi::error(ihi::errc::interrupted, "interrupted");
            return r;
        },
        threads,
        [&](std::size_t i, const ihi::sweep_outcome& out) {
            std::lock_guard<std::mutex> lock(print_mutex);
            if (samples && jobs.size() > 40 && (done + 1) % 20 != 0 && done + 1 != static_cast<int>(jobs.size())) {
                ++done;  // every 20th sample only
                return;
            }
            // Progress on stderr, a line per case, flushed: piped (a log, a cluster job) it appears as
            // the case ends, not at the end of the run.
            fmt::print(stderr, "  [{:>2}/{}] {:<34} {}\n", ++done, jobs.size(), jobs[i].id,
                       out.ok() ? fmt::format("{:.1f} s wall", out.result.wall_time) : "FAILED: " + out.error);
            std::fflush(stderr);
        },
        true);
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        jobs[i].r = outcomes[i].result;
        jobs[i].error = outcomes[i].error;
    }
    for (const auto& j : jobs)
        if (!j.error.empty()) {
            if (cancel && cancel->load()) throw ihi::error(ihi::errc::interrupted, "interrupted");
            throw ihi::error(ihi::errc::simulation_error, j.id + ": " + j.error);
        }
}

// The run time of the samples, printed before they start: every case's measured cost (the wall
// time of its nominal run) x samples, over the threads.
void print_sample_estimate(const validate_options& o, const std::vector<job>& nominal, std::size_t n_samples) {
    double total = 0.0;
    std::size_t cases = 0;
    for (const auto& j : nominal)
        if (j.write_dir && j.error.empty()) {
            total += j.r.wall_time;
            ++cases;
        }
    const int threads = pool_threads(o.jobs, n_samples);
    if (cases == 0) {
        fmt::print("ihi validate: uncertainty: {} sample runs ({} per case, seed {})\n", n_samples, o.samples, o.seed);
        return;
    }
    const double per_case = total / static_cast<double>(cases);
    fmt::print("ihi validate: uncertainty: {} sample runs ({} per case, seed {}); measured cost of one case {:.2f} s (mean of the "
               "nominal runs): about {:.0f} s on {} threads\n",
               n_samples, o.samples, o.seed, per_case, per_case * static_cast<double>(n_samples) / threads, threads);
}

}  // namespace

// 1.-2. The matrix: every *.toml in the folder is a case, named by its file stem; the selected
// cases; the measured data (checked before anything runs).
matrix load_matrix(const validate_options& o) {
    if (o.out.empty()) throw ihi::error(ihi::errc::invalid_input, "validate: -o DIR is required");
    if (!fs::is_directory(o.matrix))
        throw ihi::error(ihi::errc::invalid_input, "--matrix: '" + o.matrix + "' is not a folder of scenario files");
    matrix mx;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(o.matrix))
        if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) mx.all_ids.push_back(f.stem().string());
    if (mx.all_ids.empty())
        throw ihi::error(ihi::errc::invalid_input, "--matrix: no scenario files (*.toml) in '" + o.matrix + "'");
    const std::vector<std::string> globs = split_nonempty(o.cases, ',');
    for (std::size_t i = 0; i < files.size(); ++i) {
        ihi::scenario s;
        try {
            s = ihi::load_scenario(files[i].string(), ihi::cli::scenario_overrides(o.options_file, o.sets));
        } catch (const ihi::error&) {
            // Pre-sawn ice runs with the mean line load only (docs/model.md §3.11): a pre-sawn case
            // that loads without the --set / --options overrides is left out, said so (e.g. under
            // --set options.breaking_process=cusp_cycle); anything else is the error it is.
            bool presawn = false;
            try {
                presawn = ihi::load_scenario(files[i].string()).model.ice.condition == ihi::ice_condition::pre_sawn;
            } catch (const ihi::error&) {
            }
            if (!presawn) throw;
            if (selected(mx.all_ids[i], globs))
                fmt::print(
                    "ihi validate: {} skipped: pre-sawn ice runs with breaking_process = \"mean_line_load\" only\n",
                    mx.all_ids[i]);
            continue;
        }
        if (!s.manoeuvre)
            throw ihi::error(ihi::errc::invalid_input, fmt::format("{}: manoeuvre.type '{}' is a free manoeuvre; the validation matrix takes "
                                                              "prescribed manoeuvres only (run it with ihi run)", files[i].string(), ihi::manoeuvre_type(s)));
        shorten_for_quick(o, s);
        mx.base[mx.all_ids[i]] = s;
        if (selected(mx.all_ids[i], globs)) mx.jobs.push_back({mx.all_ids[i], s, true, {}, {}, {}, -1, {}});
    }
    if (mx.jobs.empty())
        throw ihi::error(ihi::errc::invalid_input, "--cases: '" + o.cases + "' selects no case of " + o.matrix);
    if (!o.measured.empty()) mx.measured = ihi::load_measured(o.measured, mx.all_ids);
    if (!o.conditions.empty()) {
        mx.conditions = load_conditions(o.conditions, mx.base);
        add_as_run_jobs(o, mx);
    }
    return mx;
}

// 3. Numerical checks: dt halved, segments doubled (straight 0.3 m/s and R = 10 m), and
// Froude scaling model -> full scale (straight 0.3 m/s). Adds their jobs (and the base cases they
// compare with) to mx.jobs.
std::vector<check_def> add_checks(const validate_options& o, matrix& mx) {
    std::vector<check_def> checks;
    if (!o.checks) return checks;
    auto& jobs = mx.jobs;
    const auto& base = mx.base;
    // The checks of the selected cases only: --cases selects exactly what it matches.
    auto selected_case = [&](const std::string& id) {
        return std::any_of(jobs.begin(), jobs.end(), [&](const job& j) { return j.id == id; });
    };
    for (const std::string b : {"straight_v030", "turn_r10_v030"}) {
        if (!base.count(b) || !selected_case(b)) continue;
        job h{"check_dt_" + b, base.at(b), false, {}, {}, {}, -1, {}};
        h.sc.model.dt *= 0.5;
        jobs.push_back(h);
        checks.push_back({h.id, b, "dt halved"});
        job g{"check_segments_" + b, base.at(b), false, {}, {}, {}, -1, {}};
        g.sc.model.options.segments_per_side *= 2;
        jobs.push_back(g);
        checks.push_back({g.id, b, "segments per side doubled"});
    }
    if (base.count("straight_v030") && selected_case("straight_v030")) {
        const ihi::scenario& m = base.at("straight_v030");
        fs::path full = fs::path(o.matrix) / "../../hulls/terry_fox_full.toml";
        if (fs::exists(full)) {
            const double lam = lambda_of(m), sl = std::sqrt(lam);
            job f{"check_froude_straight_v030", m, false, {}, {}, {}, -1, {}};
            f.sc.model.hull = ihi::load_hull(full.string());
            // The same (model) ice, Froude-scaled: values left derived (0, NaN) stay derived,
            // at the full-scale hull's scale.
            f.sc.model.ice.preset = ihi::complete_ice(m.model.ice, m.model.hull.scale).preset;
            // and the same water (Froude scaling keeps densities; the full-scale default is sea water)
            f.sc.model.ice.water_density = ihi::complete_ice(m.model.ice, m.model.hull.scale).water_density;
            f.sc.model.ice.thickness *= lam;
            f.sc.model.ice.flexural_strength *= lam;
            f.sc.model.ice.crushing_strength *= lam;
            f.sc.model.ice.shear_strength *= lam;
            f.sc.model.ice.elastic_modulus *= lam;
            f.sc.model.options.breaking_length_speed_coeff /= sl;
            f.sc.model.dt *= sl;
            f.sc.manoeuvre = ihi::make_straight(m.manoeuvre->nominal_speed() * sl);
            f.sc.duration *= sl;
            f.sc.output.steady_from *= sl;
            jobs.push_back(f);
            checks.push_back({f.id, "straight_v030", "full scale (Froude, lambda^3)"});
        }
    }
    return checks;
}

void shorten_for_quick(const validate_options& o, ihi::scenario& s) {
    if (!o.quick) return;
    // Statistics over a quarter of the window (at least 2 s): same physics, shorter runs.
    const double win = s.duration - s.output.steady_from;
    s.duration = s.output.steady_from + std::max(std::min(win, 2.0), 0.25 * win);
}

void order_jobs(std::vector<job>& jobs) {
    std::sort(jobs.begin(), jobs.end(), [](const job& a, const job& b) {
        return a.sc.duration / a.sc.model.dt > b.sc.duration / b.sc.model.dt;  // longest first
    });
}

// 5. Comparisons with the measured data.
comparisons compare_measured(const std::vector<ihi::measured_value>& measured, const case_index& ix) {
    comparisons out;
    for (const auto& m : measured) {
        if (ix.has(m.case_id))
            out.cmp.push_back(ihi::compare(m, ihi::predicted_value(ix.res(m.case_id), m.quantity)));
        else
            out.not_run.push_back(m);
    }
    return out;
}

// 6. Numerical checks.
std::vector<check_row> numerical_checks(const std::vector<check_def>& checks, const case_index& ix,
                                        const std::map<std::string, ihi::scenario>& base) {
    std::vector<check_row> check_rows;
    for (const auto& c : checks) {
        const auto& a = ix.res(c.base_id);
        const auto& b = ix.res(c.id);
        const bool froude = c.id.rfind("check_froude", 0) == 0;
        const double lam = froude ? lambda_of(base.at(c.base_id)) : 1.0;
        struct q {
            const char* name;
            double ra, rb, scale;
        };
        std::vector<q> qs{{"X", a.total.X.mean, b.total.X.mean, lam * lam * lam}};
        if (c.base_id.rfind("turn", 0) == 0) {
            qs.push_back({"Y", a.total.Y.mean, b.total.Y.mean, 1.0});
            qs.push_back({"N", a.total.N.mean, b.total.N.mean, 1.0});
        }
        // (a width of 0 is no sample in the window: nothing to compare)
        if (froude && a.channel_width_mean > 0.0 && b.channel_width_mean > 0.0)
            qs.push_back({"channel width", a.channel_width_mean, b.channel_width_mean, lam});
        for (const auto& x : qs) {
            check_row r{c.what + " (" + c.base_id + ")", x.name, x.ra, x.rb / x.scale, 0, froude ? 0.01 : 0.02, false};
            r.deviation = r.reference != 0 ? (r.value - r.reference) / std::abs(r.reference) : 0.0;
            r.ok = std::abs(r.deviation) <= r.tolerance;
            check_rows.push_back(r);
        }
    }
    return check_rows;
}

report_counts write_report(const validate_options& o, const matrix& mx, const std::vector<check_def>& checks,
                           const fs::path& dir) {
    const case_index ix(mx.jobs);
    const comparisons cmp = compare_measured(mx.measured, ix);
    const bands bd = compute_bands(mx.samples);
    const std::vector<check_row> check_rows = numerical_checks(checks, ix, mx.base);
    const double lam = lambda_of(mx.jobs.front().sc);
    const std::vector<figure> figs = make_figures(ix, mx.base, cmp, bd, dir / "runs", lam);
    const json results = results_json(o, ix, cmp, bd, mx.conditions, check_rows, mx.measured.size());
    write_file(dir / "results.json", results.dump(2) + "\n");
    const std::size_t n_cases = results["cases"].size();
    write_file(dir / "report.html", report_html(o, ix, cmp, bd, mx.conditions, check_rows, figs, n_cases, lam));
    report_counts c;
    c.cases = n_cases;
    c.check_rows = check_rows.size();
    c.checks_ok = static_cast<std::size_t>(std::count_if(check_rows.begin(), check_rows.end(), [](const check_row& r) { return r.ok; }));
    c.compared = cmp.cmp.size();
    c.inside = cmp.inside();
    return c;
}

}  // namespace ihi::cli::validate

int run_validate(const validate_options& o, const std::atomic<bool>* cancel) {
    using namespace ihi::cli::validate;
    const auto t_start = std::chrono::steady_clock::now();
    const shard_spec shard = parse_shard(o.shard);
    if (o.samples < 0 || o.samples > 100000)
        throw ihi::error(ihi::errc::invalid_input, fmt::format("--samples: {} is out of range (allowed: 1 .. 100000)", o.samples));
    if (o.samples == 0 && !o.uncertainty.empty())
        throw ihi::error(ihi::errc::invalid_input, "--uncertainty: needs --samples N (N >= 1)");
    // Nearest-rank P5 and P95 of fewer than 20 samples are the smallest and the largest sample.
    if (o.samples > 0 && o.samples < 20)
        fmt::print(stderr,
                   "ihi validate: warning: --samples {}: with fewer than 20 samples per case the P5 and P95 bands are "
                   "the extremes of the samples (nearest rank), not estimates of the 5 % and 95 % points\n",
                   o.samples);
    matrix mx = load_matrix(o);
    // Never replace anything but an earlier `ihi validate` output (or shard); write into a hidden sibling.
    ihi::output_directory staging(o.out, shard.count ? "shard.json" : "results.json",
                                  shard.count ? "an ihi validate shard" : "an ihi validate output");
    const std::vector<check_def> checks = add_checks(o, mx);
    order_jobs(mx.jobs);
    mx.samples = sample_jobs(o, mx, load_uncertainty(o.uncertainty));
    const fs::path out(staging.target());
    const fs::path tmp(staging.path());
    fs::create_directories(tmp / "runs");
    if (shard.count) {
        // A shard: its jobs' run directories and shard.json; the report is written by merge.
        std::vector<job> mine = shard_jobs(mx.jobs, shard), mine_samples = shard_jobs(mx.samples, shard);
        std::set<std::string> check_ids;
        for (const auto& c : checks) check_ids.insert(c.id);
        const auto n_checks = static_cast<std::size_t>(
            std::count_if(mine.begin(), mine.end(), [&](const job& j) { return check_ids.count(j.id) > 0; }));
        fmt::print("ihi validate: shard {}/{}: {} of the {} jobs\n", shard.index, shard.count, mine.size() + mine_samples.size(),
                   mx.jobs.size() + mx.samples.size());
        if (!mine.empty()) run_jobs(mine, n_checks, o.jobs, tmp / "runs", cancel);
        if (!mine_samples.empty()) {
            print_sample_estimate(o, mine, mine_samples.size());
            run_jobs(mine_samples, 0, o.jobs, tmp / "runs", cancel, true);
        }
        std::vector<job> all = mx.jobs;
        all.insert(all.end(), mx.samples.begin(), mx.samples.end());
        mine.insert(mine.end(), mine_samples.begin(), mine_samples.end());
        write_file(tmp / "shard.json", shard_json(o, shard, all, mine).dump(2) + "\n");
        staging.publish();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        fmt::print("ihi validate: shard {}/{}: {} jobs, {:.0f} s; wrote {}/shard.json (join the shards with ihi validate merge)\n",
                   shard.index, shard.count, mine.size(), wall, out.string());
        return 0;
    }
    run_jobs(mx.jobs, checks.size(), o.jobs, tmp / "runs", cancel);
    if (!mx.samples.empty()) {
        print_sample_estimate(o, mx.jobs, mx.samples.size());
        run_jobs(mx.samples, 0, o.jobs, tmp / "runs", cancel, true);
    }
    const report_counts c = write_report(o, mx, checks, tmp);

    // 10. Publish: replace `out` only now.
    staging.publish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    // The same count of check runs as announced, then the quantities they were compared on.
    fmt::print(
        "ihi validate: {} cases + {} check runs ({} compared quantities, {} ok), {} measured values compared ({} "
        "inside tolerance), "
        "{:.0f} s\n",
        c.cases, checks.size(), c.check_rows, c.checks_ok, c.compared, c.inside, wall);
    fmt::print("wrote {}/report.html and {}/results.json\n", out.string(), out.string());
    return 0;
}

namespace ihi::cli {
std::vector<std::pair<std::string, std::string>> parse_sets(const std::vector<std::string>& sets) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const std::string& kv : sets) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
            throw ihi::error(ihi::errc::invalid_input, fmt::format("--set '{}': expected KEY=VALUE (a dotted scenario key and a TOML value, e.g. "
                                                              "options.segments_per_side=120)", kv));
        std::string v = kv.substr(eq + 1);
        // A bare word (a choice such as cusp_cycle) is taken as a TOML string.
        const bool word = !v.empty() && (std::isalpha(static_cast<unsigned char>(v[0])) || v[0] == '_') &&
                          std::all_of(v.begin(), v.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }) &&
                          v != "true" && v != "false" && v != "inf" && v != "nan";
        if (word) v = "\"" + v + "\"";
        out.emplace_back(kv.substr(0, eq), v);
    }
    return out;
}
}  // namespace ihi::cli
