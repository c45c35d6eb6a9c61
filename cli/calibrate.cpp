// `ihi calibrate` (cli/calibrate.hpp; the method: docs/calibration.md). Public C++ API only: the
// least squares are ihi::fit_bounded_least_squares (Eigen inside libihi), the runs go on the
// library's case pool, the matrix and the measured data are read as `ihi validate` reads them.
#include "calibrate.hpp"
#include "case_progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ihi/ihi.hpp"
#include "ihi/options.hpp"
#include "options_file.hpp"
#include "validate_sections.hpp"

namespace fs = std::filesystem;

namespace ihi::cli::calibrate {
namespace {

using json = nlohmann::ordered_json;

// The factors that may be fitted: multiplicative factors of the options table on one module's
// whole load, with calibration bounds inside the table's range [0, 100]: a factor beyond an order
// of magnitude from 1 says the model is wrong for these cases, not that it needs calibrating.
struct factor_rule {
    const char* key;
    double lo, hi;
};
constexpr factor_rule factor_rules[] = {
    {"breaking_factor", 0.1, 10.0},
    {"clearing_factor", 0.1, 10.0},
    {"buoyancy_factor", 0.1, 10.0},
};
constexpr std::size_t max_factors = 3;
// u_i where the measured-data file gives no uncertainty: 5 % of |measured| (docs/calibration.md).
constexpr double default_relative_uncertainty = 0.05;

[[noreturn]] void bad(const std::string& msg) { throw ihi::error(ihi::errc::invalid_input, "calibrate: " + msg); }

std::string allowed_factors() {
    std::string s;
    for (const auto& r : factor_rules) s += (s.empty() ? "" : ", ") + std::string(r.key);
    return s;
}

std::vector<ihi::lsq_parameter> parse_fit(const std::string& fit) {
    std::vector<ihi::lsq_parameter> out;
    std::set<std::string> seen;
    for (const std::string& name : ihi::cli::validate::split_nonempty(fit, ',')) {
        const factor_rule* rule = nullptr;
        for (const auto& r : factor_rules)
            if (name == r.key) rule = &r;
        if (!rule)
            bad(fmt::format("--fit: '{}' is not a factor that can be fitted (allowed: {})", name, allowed_factors()));
        if (!seen.insert(name).second) bad(fmt::format("--fit: '{}' is named twice", name));
        const ihi::option_info* d = ihi::find_option(name);
        if (!d || rule->lo < d->lo || rule->hi > d->hi)
            bad(fmt::format("--fit: '{}': bounds outside the options table", name));
        out.push_back({name, 1.0, rule->lo, rule->hi});
    }
    if (out.empty()) bad(fmt::format("--fit: no factor named (allowed: {})", allowed_factors()));
    if (out.size() > max_factors)
        bad(fmt::format("--fit: {} factors; at most {} are fitted at once (allowed: {})", out.size(), max_factors,
                        allowed_factors()));
    return out;
}

// The ice of a fit case as the report labels it ("level" or "pre_sawn"). A pre-sawn case (its
// straight-ahead resistance is clearing and buoyancy only, docs/model.md §3.11) enters the fit like
// a level one; its zero breaking column is what separates breaking from clearing and buoyancy
// (Spencer's breaking = level − pre-sawn, done by the least squares rather than by subtraction).
std::string ice_label(const ihi::scenario& s) { return ihi::to_string(s.model.ice.condition); }

bool is_fit_row(const ihi::measured_value& m, const ihi::scenario& s) {
    return m.quantity == "X" && ihi::manoeuvre_type(s) == "straight";
}

// One measured straight-ahead resistance of the fit.
struct fit_row {
    ihi::measured_value m;
    double u = 0.0;          // its uncertainty (SI)
    bool u_default = false;  // 5 % of |measured|: the file gives none
    ihi::scenario sc;
};

void apply(ihi::scenario& s, const std::vector<ihi::lsq_parameter>& ps, const std::vector<double>& x) {
    for (std::size_t j = 0; j < ps.size(); ++j) ihi::find_option(ps[j].name)->set(s.model.options, x[j]);
}

int pool_threads(int jobs_option, std::size_t n) {
    const int threads =
        jobs_option > 0 ? jobs_option : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return std::max(1, std::min<int>(threads, static_cast<int>(n)));
}

// Runs `scenarios` on the case pool; throws the first failure (or the interruption).
std::vector<ihi::run_result> run_all(const std::vector<ihi::scenario>& scenarios, int jobs,
                                     const std::atomic<bool>* cancel) {
    // Progress on stderr: one live line on a terminal, a line per run when piped.
    ihi::cli::case_progress progress("ihi calibrate", scenarios.size());
    const auto outcomes = ihi::run_case_pool(
        scenarios.size(),
        [&](std::size_t i) {
            if (cancel && cancel->load()) throw ihi::error(ihi::errc::interrupted, "interrupted");
            return ihi::run_scenario(scenarios[i]);
        },
        pool_threads(jobs, scenarios.size()),
        [&](std::size_t i, const ihi::sweep_outcome& o) { progress.done(scenarios[i].name, o.ok()); }, true);
    progress.finish();
    std::vector<ihi::run_result> out;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
        if (cancel && cancel->load()) throw ihi::error(ihi::errc::interrupted, "interrupted");
        if (!outcomes[i].ok())
            throw ihi::error(ihi::errc::simulation_error, scenarios[i].name + ": " + outcomes[i].error);
        out.push_back(outcomes[i].result);
    }
    return out;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string bound_text(int b) { return b < 0 ? "lower" : b > 0 ? "upper" : ""; }

// One measured case predicted (not fitted): its values at the start and at the fitted factors.
struct prediction {
    ihi::measured_value m;
    ihi::comparison nominal, calibrated;
};

std::string md_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '|')
            o += "\\|";
        else
            o += c;
    }
    return o;
}

std::string calibration_md(const calibrate_options& o, const std::vector<ihi::lsq_parameter>& ps,
                           const ihi::lsq_result& f, const std::vector<fit_row>& rows,
                           const std::vector<double>& fitted_pred, const std::vector<prediction>& preds) {
    std::string s;
    s += "# Calibration\n\n";
    s += fmt::format(
        "`ihi calibrate --measured {} --matrix {} --fit {}{}{}` (ihi {}). The method: docs/calibration.md.\n\n",
        o.measured, o.matrix, o.fit, o.cases.empty() ? "" : " --cases '" + o.cases + "'",
        o.options_file.empty() ? "" : " --options " + o.options_file, ihi::library_version());
    s +=
        "Calibrating on resistance and then predicting the manoeuvres is the protocol: the factors below were fitted "
        "to the "
        "**fit cases** only (straight-ahead resistance X); every other measured case is a **prediction** made with the "
        "fitted factors, never used in the fit.\n\n";
    s += "## Fitted factors\n\n| factor | start | fitted | standard error | bounds | note "
         "|\n|---|---|---|---|---|---|\n";
    for (std::size_t j = 0; j < ps.size(); ++j) {
        const std::string note = f.at_bound[j] ? fmt::format(
                                                     "**at its {} bound**: the data push it out of the allowed range; "
                                                     "no standard error",
                                                     bound_text(f.at_bound[j]))
                                               : "";
        s += fmt::format("| {} | {:g} | {:.6g} | {} | [{:g}, {:g}] | {} |\n", ps[j].name, ps[j].start, f.x[j],
                         std::isfinite(f.standard_error[j]) ? fmt::format("{:.3g}", f.standard_error[j]) : "—",
                         ps[j].lo, ps[j].hi, note);
    }
    s += fmt::format(
        "\n{} after {} accepted step{} ({} evaluations of the {} fit cases): {}. Σr² = {:.6g} with {} degrees of "
        "freedom; s² = {:.4g}.\n",
        f.converged ? "Converged" : "**Not converged**", f.iterations, f.iterations == 1 ? "" : "s", f.evaluations,
        rows.size(), f.stop_reason, f.cost, f.dof, f.s2);
    if (ps.size() > 1) {
        s += "\nCorrelation of the fitted factors:\n\n|  |";
        for (const auto& p : ps) s += " " + p.name + " |";
        s += "\n|---|";
        for (std::size_t j = 0; j < ps.size(); ++j) s += "---|";
        s += "\n";
        for (std::size_t a = 0; a < ps.size(); ++a) {
            s += "| " + ps[a].name + " |";
            for (std::size_t b = 0; b < ps.size(); ++b)
                s += std::isfinite(f.correlation[a][b]) ? fmt::format(" {:.3f} |", f.correlation[a][b]) : " — |";
            s += "\n";
        }
    }
    s += "\n## Fit cases (straight-ahead resistance)\n\n| case | ice | measured X [N] | u [N] | fitted X [N] | "
         "residual (pred − meas)/u |\n"
         "|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < rows.size(); ++i)
        s += fmt::format("| {} | {} | {:.4g} | {:.3g}{} | {:.4g} | {:+.3f} |\n", rows[i].m.case_id,
                         ice_label(rows[i].sc), rows[i].m.value, rows[i].u, rows[i].u_default ? " (default 5 %)" : "",
                         fitted_pred[i], f.residuals[i]);
    s += "\n## Predictions (not fitted)\n\n";
    if (preds.empty()) {
        s += "No other measured case was selected: nothing is predicted.\n";
    } else {
        s += "| case | quantity | measured | nominal | calibrated | rel. error nominal | rel. error calibrated | "
             "inside tolerance "
             "(nominal → calibrated) |\n|---|---|---|---|---|---|---|---|\n";
        for (const auto& p : preds)
            s += fmt::format("| {} | {} | {:.4g} | {:.4g} | {:.4g} | {:+.1f} % | {:+.1f} % | {} → {} |\n", p.m.case_id,
                             p.m.quantity, p.m.value, p.nominal.predicted, p.calibrated.predicted,
                             100.0 * p.nominal.relative_error, 100.0 * p.calibrated.relative_error,
                             p.nominal.inside ? "yes" : "no", p.calibrated.inside ? "yes" : "no");
        s += "\nValues in SI (N, N m, m). Nominal: the cases' own factors (the start of the fit); calibrated: with "
             "calibrated_options.toml.\n";
    }
    s += "\n## Using the result\n\n```\n";
    s += fmt::format("ihi validate --measured {} --options {}/calibrated_options.toml -o validation_calibrated\n",
                     md_escape(o.measured), o.out);
    s += fmt::format("ihi run SCENARIO --options {}/calibrated_options.toml -o RUN\n```\n", o.out);
    return s;
}

}  // namespace
}  // namespace ihi::cli::calibrate

int run_calibrate(const calibrate_options& o, const std::atomic<bool>* cancel) {
    using namespace ihi::cli::calibrate;
    namespace v = ihi::cli::validate;
    const auto t_start = std::chrono::steady_clock::now();
    if (o.out.empty()) bad("-o DIR is required");
    if (o.measured.empty()) bad("--measured FILE is required (the measured straight-ahead resistance to fit)");
    if (o.max_iterations < 1 || o.max_iterations > 1000)
        bad(fmt::format("--max-iterations: {} is out of range (allowed: 1 .. 1000)", o.max_iterations));
    std::vector<ihi::lsq_parameter> ps = parse_fit(o.fit);

    // The matrix and the measured data, read and checked as `ihi validate` does.
    validate_options vo;
    vo.matrix = o.matrix;
    vo.measured = o.measured;
    vo.cases = o.cases;
    vo.out = o.out;
    vo.quick = o.quick;
    vo.sets = o.sets;
    vo.options_file = o.options_file;
    const v::matrix mx = v::load_matrix(vo);
    std::set<std::string> selected;
    for (const auto& j : mx.jobs) selected.insert(j.id);

    std::vector<fit_row> rows;
    std::vector<ihi::measured_value> predicted_rows;
    std::vector<std::string> predicted_cases;
    for (const auto& m : mx.measured) {
        if (!selected.count(m.case_id)) continue;
        const ihi::scenario& s = mx.base.at(m.case_id);
        if (is_fit_row(m, s)) {
            fit_row r{m, m.uncertainty, false, s};
            if (!(r.u > 0.0)) {
                r.u = default_relative_uncertainty * std::abs(m.value);
                r.u_default = true;
            }
            if (!(r.u > 0.0))
                bad(
                    fmt::format("{}:{}: value: a resistance of 0 N without an uncertainty cannot weight the fit (give "
                                "an uncertainty)",
                                o.measured, m.line));
            rows.push_back(r);
        } else {
            predicted_rows.push_back(m);
            if (std::find(predicted_cases.begin(), predicted_cases.end(), m.case_id) == predicted_cases.end())
                predicted_cases.push_back(m.case_id);
        }
    }
    if (rows.size() < ps.size()) {
        std::string names;
        for (const auto& p : ps) names += (names.empty() ? "" : ", ") + p.name;
        bad(
            fmt::format("{} straight-ahead resistance measurement{} (quantity X of a straight case) among the selected "
                        "cases cannot "
                        "determine {} factor{} ({}): at least as many cases as factors are needed; nothing written",
                        rows.size(), rows.size() == 1 ? "" : "s", ps.size(), ps.size() == 1 ? "" : "s", names));
    }
    // Start from the cases' own values (the first fit case's), clipped into the bounds.
    for (auto& p : ps) p.start = ihi::find_option(p.name)->get(rows.front().sc.model.options);

    ihi::output_directory staging(o.out, "calibration.json", "an ihi calibrate output");
    const int threads = pool_threads(o.jobs, rows.size() * (2 * ps.size()));
    fmt::print(
        "ihi calibrate: {} factor{} ({}) fitted to {} straight-ahead resistances; {} cases predicted; each Jacobian is "
        "{} "
        "runs on {} threads\n",
        ps.size(), ps.size() == 1 ? "" : "s", o.fit, rows.size(), predicted_cases.size(), 2 * ps.size() * rows.size(),
        threads);

    // The residuals of a batch of points: every (point, fit case) run on the pool; predictions kept by point.
    std::map<std::vector<double>, std::vector<double>> predictions_at;
    std::size_t runs = 0;
    const ihi::lsq_batch_fn batch = [&](const std::vector<std::vector<double>>& points) {
        std::vector<ihi::scenario> scs;
        for (const auto& x : points)
            for (const auto& r : rows) {
                ihi::scenario s = r.sc;
                apply(s, ps, x);
                scs.push_back(std::move(s));
            }
        const std::vector<ihi::run_result> res = run_all(scs, o.jobs, cancel);
        runs += res.size();
        std::vector<std::vector<double>> out;
        for (std::size_t k = 0; k < points.size(); ++k) {
            std::vector<double> pred, r;
            for (std::size_t i = 0; i < rows.size(); ++i) {
                pred.push_back(ihi::predicted_value(res[k * rows.size() + i], "X"));
                r.push_back((pred.back() - rows[i].m.value) / rows[i].u);
            }
            predictions_at[points[k]] = pred;
            out.push_back(r);
        }
        std::string xs;
        for (const auto& x : points.front()) xs += fmt::format("{}{:.6g}", xs.empty() ? "" : ", ", x);
        fmt::print("  {} run{} ({} point{}; first: {})\n", res.size(), res.size() == 1 ? "" : "s", points.size(),
                   points.size() == 1 ? "" : "s", xs);
        return out;
    };
    ihi::lsq_settings settings;
    settings.max_iterations = o.max_iterations;
    const ihi::lsq_result f = ihi::fit_bounded_least_squares(ps, rows.size(), batch, settings);
    const std::vector<double> fitted_pred = predictions_at.at(f.x);

    // The other measured cases, predicted at the start values and at the fitted factors.
    std::vector<prediction> preds;
    if (!predicted_cases.empty()) {
        std::vector<ihi::scenario> scs;
        std::vector<double> start;
        for (const auto& p : ps) start.push_back(std::clamp(p.start, p.lo, p.hi));
        for (const std::vector<double>* x : std::initializer_list<const std::vector<double>*>{&start, &f.x})
            for (const auto& id : predicted_cases) {
                ihi::scenario s = mx.base.at(id);
                apply(s, ps, *x);
                scs.push_back(std::move(s));
            }
        fmt::print("ihi calibrate: predicting {} cases at the start and at the fitted factors ({} runs)\n",
                   predicted_cases.size(), scs.size());
        const std::vector<ihi::run_result> res = run_all(scs, o.jobs, cancel);
        runs += res.size();
        const std::size_t n = predicted_cases.size();
        for (const auto& m : predicted_rows) {
            const auto at = static_cast<std::size_t>(
                std::find(predicted_cases.begin(), predicted_cases.end(), m.case_id) - predicted_cases.begin());
            preds.push_back({m, ihi::compare(m, ihi::predicted_value(res[at], m.quantity)),
                             ihi::compare(m, ihi::predicted_value(res[n + at], m.quantity))});
        }
    }

    // calibration.json
    json j;
    j["ihi_version"] = std::string(ihi::library_version());
    j["command"] = {{"measured", o.measured},    {"matrix", o.matrix}, {"cases", o.cases}, {"fit", o.fit},
                    {"options", o.options_file}, {"sets", o.sets},     {"quick", o.quick}};
    j["method"] = {
        {"residual", "r_i = (predicted_i - measured_i) / u_i"},
        {"uncertainty_default",
         fmt::format("u_i = {:g} |measured_i| where the file gives no uncertainty", default_relative_uncertainty)},
        {"jacobian",
         fmt::format("central differences of whole runs, h_j = {:g} max(|x_j|, 1); one-sided (same h_j) at a bound",
                     settings.relative_step)},
        {"solver",
         "Levenberg-Marquardt (first step Gauss-Newton, Marquardt scaling), each step by column-pivoting Householder "
         "QR of [J; "
         "sqrt(lambda) D] (Eigen)"},
        {"bounds",
         "active set: a factor at a bound whose descent direction points outside is held there; steps projected onto "
         "the bounds"},
        {"covariance",
         "(J^T J)^-1 s^2 over the factors not at a bound, s^2 = sum r^2 / (n - p) (1 when n = p), J at the solution"}};
    json factors = json::array();
    for (std::size_t k = 0; k < ps.size(); ++k)
        factors.push_back({{"name", ps[k].name},
                           {"start", ps[k].start},
                           {"value", f.x[k]},
                           {"standard_error", number_or_null(f.standard_error[k])},
                           {"standard_error_unscaled", number_or_null(f.standard_error_unscaled[k])},
                           {"lower_bound", ps[k].lo},
                           {"upper_bound", ps[k].hi},
                           {"at_bound", f.at_bound[k] ? json(bound_text(f.at_bound[k])) : json(nullptr)}});
    j["factors"] = factors;
    json corr = json::array();
    for (const auto& row : f.correlation) {
        json jr = json::array();
        for (double c : row) jr.push_back(number_or_null(c));
        corr.push_back(jr);
    }
    j["correlation"] = corr;
    json hist = json::array();
    for (const auto& h : f.history)
        hist.push_back({{"x", h.x}, {"cost", h.cost}, {"lambda", h.lambda}, {"trials", h.trials}});
    j["fit"] = {{"cases", rows.size()}, {"degrees_of_freedom", f.dof}, {"cost", f.cost},
                {"s2", f.s2},           {"iterations", f.iterations},  {"evaluations", f.evaluations},
                {"runs", runs},         {"converged", f.converged},    {"stop_reason", f.stop_reason},
                {"history", hist}};
    json res = json::array();
    for (std::size_t i = 0; i < rows.size(); ++i)
        res.push_back({{"case", rows[i].m.case_id},
                       {"quantity", "X"},
                       {"ice", ice_label(rows[i].sc)},
                       {"role", "fit"},
                       {"measured", rows[i].m.value},
                       {"uncertainty", rows[i].u},
                       {"uncertainty_is_default", rows[i].u_default},
                       {"predicted", fitted_pred[i]},
                       {"residual", f.residuals[i]}});
    j["residuals"] = res;
    json pj = json::array();
    for (const auto& p : preds)
        pj.push_back({{"case", p.m.case_id},
                      {"quantity", p.m.quantity},
                      {"role", "prediction"},
                      {"measured", p.m.value},
                      {"nominal", p.nominal.predicted},
                      {"calibrated", p.calibrated.predicted},
                      {"relative_error_nominal", p.nominal.relative_error},
                      {"relative_error_calibrated", p.calibrated.relative_error},
                      {"inside_nominal", p.nominal.inside},
                      {"inside_calibrated", p.calibrated.inside}});
    j["predictions"] = pj;

    // calibrated_options.toml: the fitted factors only, each as the shortest text that reads back.
    std::string toml = fmt::format(
        "# Written by `ihi calibrate` (ihi {}): factors fitted to {} straight-ahead resistances of {}\n"
        "# (calibration.json, calibration.md). Apply with `ihi run SCENARIO --options FILE` or\n"
        "# `ihi validate --options FILE`.\n[options]\n",
        ihi::library_version(), rows.size(), o.measured);
    for (std::size_t k = 0; k < ps.size(); ++k)
        toml += fmt::format("{} = {}  # {}\n", ps[k].name, ihi::toml_number(f.x[k]),
                            f.at_bound[k] ? "at its " + bound_text(f.at_bound[k]) + " bound"
                                          : fmt::format("standard error {:.3g}", f.standard_error[k]));

    const fs::path tmp(staging.path());
    ihi::cli::validate::write_file(tmp / "calibration.json", j.dump(2) + "\n");
    ihi::cli::validate::write_file(tmp / "calibrated_options.toml", toml);
    ihi::cli::validate::write_file(tmp / "calibration.md", calibration_md(o, ps, f, rows, fitted_pred, preds));
    staging.publish();

    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    for (std::size_t k = 0; k < ps.size(); ++k)
        fmt::print("ihi calibrate: {} = {:.6g}{}\n", ps[k].name, f.x[k],
                   f.at_bound[k] ? fmt::format(" (at its {} bound {:g})", bound_text(f.at_bound[k]),
                                               f.at_bound[k] < 0 ? ps[k].lo : ps[k].hi)
                                 : fmt::format(" ± {:.3g} (1 standard error)", f.standard_error[k]));
    fmt::print(
        "ihi calibrate: {} after {} accepted step{} ({}), {} runs, {:.0f} s; wrote {}/calibration.json, "
        "calibrated_options.toml, calibration.md\n",
        f.converged ? "converged" : "NOT converged", f.iterations, f.iterations == 1 ? "" : "s", f.stop_reason, runs,
        wall, o.out);
    return 0;
}
