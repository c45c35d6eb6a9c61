#pragma once
// The sections of `ihi validate` (validate.cpp runs them in order): the matrix and its jobs, the
// comparison with measured data, the numerical checks, the figures (validate_figures.cpp), and
// results.json and report.html (validate_report.cpp). Internal to the CLI.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ihi/ihi.hpp"
#include "svg_plot.hpp"
#include "validate.hpp"

namespace ihi::cli::validate {

namespace fs = std::filesystem;

/// The non-empty fields of `s` split at `sep` (validate.cpp).
std::vector<std::string> split_nonempty(const std::string& s, char sep);
using json = nlohmann::ordered_json;

/// One simulation of the validation: a matrix case (with a run directory) or a check run.
struct job {
    std::string id;
    ihi::scenario sc;
    bool write_dir = true;  ///< matrix cases get a run directory; checks run in memory
    ihi::run_result r;
    std::string error;
    std::string sample_of;  ///< Monte-Carlo sample of this matrix case ("" for the nominal run or a check)
    int sample = -1;        ///< its index (0 .. samples - 1)
    std::string as_run_of;  ///< the matrix case this job runs at its as-run conditions ("" otherwise)
};

/// The as-run conditions of one case (a row of the conditions CSV): the values given, as
/// (column, SI value) and as scenario overrides (key, TOML value).
struct as_run_conditions {
    std::string case_id;
    std::vector<std::pair<std::string, double>> values;
    std::vector<std::pair<std::string, std::string>> overrides;
    std::string source;
    int line = 0;
};

/// The header of a conditions file (validation/README.md, "As-run conditions").
extern const char* const conditions_header;

/// A numerical check run: its job id, the matrix case it is compared with, what it changes.
struct check_def {
    std::string id, base_id, what;
};

/// One compared quantity of a numerical check (figure 7).
struct check_row {
    std::string name, quantity;
    double reference = 0, value = 0, deviation = 0, tolerance = 0;
    bool ok = false;
};

/// The matrix and what runs: every case (loaded), the selected jobs, the measured data.
struct matrix {
    std::vector<std::string> all_ids;
    std::map<std::string, ihi::scenario> base;  ///< every case, loaded (checks start from them)
    std::vector<job> jobs;
    std::vector<job> samples;  ///< the Monte-Carlo samples of the matrix cases (--samples)
    std::vector<ihi::measured_value> measured;
    std::vector<as_run_conditions> conditions;  ///< --conditions
};

/// Reads a conditions CSV (header `conditions_header`; empty cells keep the nominal value).
/// An unknown or repeated case, a non-number, a value out of range or a column that does not
/// fit the case's manoeuvre is `FILE:LINE: COLUMN: problem (allowed: ...)`.
std::vector<as_run_conditions> load_conditions(const std::string& path, const std::map<std::string, ihi::scenario>& cases);

/// One job per selected case with conditions: the case file read again with the as-run values
/// (id "CASE@as_run", in memory), appended to mx.jobs.
void add_as_run_jobs(const validate_options& o, matrix& mx);

/// The jobs that ran, looked up by id.
class case_index {
public:
    explicit case_index(const std::vector<job>& jobs);
    const std::vector<job>& jobs() const { return jobs_; }
    /// A matrix case (not a check run) that ran.
    bool has(const std::string& id) const;
    const job& at(const std::string& id) const { return *by_id_.at(id); }
    const ihi::run_result& res(const std::string& id) const { return at(id).r; }

private:
    const std::vector<job>& jobs_;
    std::map<std::string, const job*> by_id_;
};

/// The measured values compared (their case ran) and those whose case was not selected.
struct comparisons {
    std::vector<ihi::comparison> cmp;
    std::vector<ihi::measured_value> not_run;
    int inside() const;
};

struct case_band;
using bands = std::map<std::string, case_band>;  ///< by case id

/// A figure of the report and its caption.
using figure = std::pair<chart, std::string>;

/// 1.-2. Loads the matrix (every *.toml of o.matrix is a case, named by its file stem), selects
/// the cases of o.cases and reads the measured data: all checked before anything runs.
matrix load_matrix(const validate_options& o);

/// 3. Adds the numerical check runs (and the matrix cases they compare with) to mx.jobs.
std::vector<check_def> add_checks(const validate_options& o, matrix& mx);

/// The order the jobs run in: longest first (deterministic for a given matrix and options; the
/// shards partition this order).
void order_jobs(std::vector<job>& jobs);

/// What the written results count (the last line ihi validate prints).
struct report_counts {
    std::size_t cases = 0, check_rows = 0, checks_ok = 0, compared = 0;
    int inside = 0;
};

/// 5.-9. From the results of every job (and the run directories in dir/runs): the comparison,
/// the checks, the figures, and dir/results.json and dir/report.html.
report_counts write_report(const validate_options& o, const matrix& mx, const std::vector<check_def>& checks,
                           const fs::path& dir);

/// Shard I of N (count = 0: no sharding).
struct shard_spec {
    int index = 0, count = 0;
};

/// Parses "I/N" (1 <= I <= N); "" is no sharding. Throws ihi::error{invalid_input} naming the
/// flag, the text and the allowed range.
shard_spec parse_shard(const std::string& text);

/// Shard s of the ordered jobs: the jobs at positions p with p mod N = I - 1.
std::vector<job> shard_jobs(const std::vector<job>& ordered, const shard_spec& s);

/// shard.json: the shard, the options, a fingerprint of the input files, every job id of the
/// validation in order and the results of this shard's jobs.
json shard_json(const validate_options& o, const shard_spec& s, const std::vector<job>& all, const std::vector<job>& mine);

/// `ihi validate merge` (run_validate_merge).
int merge_shards(const validate_merge_options& mo);

/// One uncertain input: `none` (nominal), normal (a = mean, b = sd) or uniform on [a, b].
struct input_distribution {
    enum class kind { none, normal, uniform };
    kind type = kind::none;
    double a = 0.0, b = 0.0;
};

/// The input uncertainties of the Monte-Carlo samples (validation/README.md, "Uncertainty
/// bands"): thickness as a factor on the nominal, flexural strength as the value [Pa], friction
/// as a factor on the nominal, drift_deg as an offset added to the commanded drift [deg].
struct uncertainty_def {
    input_distribution thickness, flexural_strength, friction, drift_deg;
};

/// The defaults: thickness normal (1, 0.025); flexural strength uniform 31.5-35 kPa; friction
/// factor uniform 0.5-2; drift offset uniform -3.8..+3.8 deg.
uncertainty_def default_uncertainty();

/// The defaults with the tables of a TOML file replacing them ("" = the defaults). Errors name
/// `FILE:LINE:COL: KEY.FIELD: problem (allowed: ...)` (ihi::error{invalid_input}).
uncertainty_def load_uncertainty(const std::string& path);

/// The drawn inputs of one sample of one case (a function of seed, case id and sample only).
struct sampled_inputs {
    double thickness_factor = 1.0, flexural_strength = 0.0, friction_factor = 1.0, drift_offset_deg = 0.0;
};
sampled_inputs sample_inputs(const uncertainty_def& u, std::uint64_t seed, const std::string& case_id, int sample);

/// The quick shortening of the statistics window (--quick), as load_matrix applies it.
void shorten_for_quick(const validate_options& o, ihi::scenario& s);

/// o.samples jobs per matrix case of mx.jobs (in memory, id "CASE#0007"), ordered by case id
/// and sample.
std::vector<job> sample_jobs(const validate_options& o, const matrix& mx, const uncertainty_def& u);

/// P5 / P50 / P95 (nearest rank) of one steady-window mean over the samples of a case.
struct quantity_band {
    double p5 = 0, p50 = 0, p95 = 0;
};
/// The bands of one case: "total.X", "breaking.Y", ..., "channel_width"; n samples.
struct case_band {
    int n = 0;
    std::map<std::string, quantity_band> q;
};
/// The bands of every case with samples among `jobs`.
bands compute_bands(const std::vector<job>& jobs);

/// The band of a measured quantity ("X", "Y", "N", "channel_width") of a case, or null.
const quantity_band* band_of(const bands& b, const std::string& case_id, const std::string& quantity);

/// A measured value against the band widened by its own uncertainty u: inside when
/// P5 - u <= measured <= P95 + u.
struct band_verdict {
    double lo = 0, hi = 0;
    bool inside = false;
};
band_verdict judge_band(const quantity_band& b, const ihi::measured_value& m);

/// Compares every measured value with the prediction of its case.
comparisons compare_measured(const std::vector<ihi::measured_value>& measured, const case_index& ix);

/// The rows of figure 7: each check run against its matrix case.
std::vector<check_row> numerical_checks(const std::vector<check_def>& checks, const case_index& ix,
                                        const std::map<std::string, ihi::scenario>& base);

/// Figures 1-6 from the results and the run directories under `runs_dir`; `lam` is the scale
/// ratio of the matrix (full-scale axes).
std::vector<figure> make_figures(const case_index& ix, const std::map<std::string, ihi::scenario>& base,
                                 const comparisons& cmp, const bands& bd, const fs::path& runs_dir, double lam);

/// results.json: every matrix case's predictions, the comparisons and the numerical checks.
json results_json(const validate_options& o, const case_index& ix, const comparisons& cmp, const bands& bd,
                  const std::vector<as_run_conditions>& cond, const std::vector<check_row>& check_rows, std::size_t n_measured);

/// report.html (self-contained): `n_cases` matrix cases, the figures and the check table.
std::string report_html(const validate_options& o, const case_index& ix, const comparisons& cmp, const bands& bd,
                        const std::vector<as_run_conditions>& cond, const std::vector<check_row>& check_rows, const std::vector<figure>& figs, std::size_t n_cases,
                        double lam);

/// Scale ratio of a scenario's hull (1 / scale).
double lambda_of(const ihi::scenario& s);

/// Writes a file completely or throws ihi::error{io_error}.
void write_file(const fs::path& p, const std::string& text);

}  // namespace ihi::cli::validate
