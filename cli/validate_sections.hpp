#pragma once
// The sections of `ihi validate` (validate.cpp runs them in order): the matrix and its jobs, the
// comparison with measured data, the numerical checks, the figures (validate_figures.cpp), and
// results.json and report.html (validate_report.cpp). Internal to the CLI.
#include <cstddef>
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
using json = nlohmann::ordered_json;

/// One simulation of the validation: a matrix case (with a run directory) or a check run.
struct job {
    std::string id;
    ihi::scenario sc;
    bool write_dir = true;  ///< matrix cases get a run directory; checks run in memory
    ihi::run_result r;
    std::string error;
};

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
    std::vector<ihi::measured_value> measured;
};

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

/// Compares every measured value with the prediction of its case.
comparisons compare_measured(const std::vector<ihi::measured_value>& measured, const case_index& ix);

/// The rows of figure 7: each check run against its matrix case.
std::vector<check_row> numerical_checks(const std::vector<check_def>& checks, const case_index& ix,
                                        const std::map<std::string, ihi::scenario>& base);

/// Figures 1-6 from the results and the run directories under `runs_dir`; `lam` is the scale
/// ratio of the matrix (full-scale axes).
std::vector<figure> make_figures(const case_index& ix, const std::map<std::string, ihi::scenario>& base,
                                 const comparisons& cmp, const fs::path& runs_dir, double lam);

/// results.json: every matrix case's predictions, the comparisons and the numerical checks.
json results_json(const validate_options& o, const case_index& ix, const comparisons& cmp,
                  const std::vector<check_row>& check_rows, std::size_t n_measured);

/// report.html (self-contained): `n_cases` matrix cases, the figures and the check table.
std::string report_html(const validate_options& o, const case_index& ix, const comparisons& cmp,
                        const std::vector<check_row>& check_rows, const std::vector<figure>& figs, std::size_t n_cases,
                        double lam);

/// Scale ratio of a scenario's hull (1 / scale).
double lambda_of(const ihi::scenario& s);

/// Writes a file completely or throws ihi::error{io_error}.
void write_file(const fs::path& p, const std::string& text);

}  // namespace ihi::cli::validate
