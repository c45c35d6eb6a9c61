#pragma once
/// @file sweep.hpp  Parameter sweeps: a base scenario, a grid or Monte-Carlo samples over dotted
/// scenario keys, each case a deterministic, named sub-run (docs/sweeps.md).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ihi/run.hpp"
#include "ihi/scenario.hpp"

namespace ihi {

/// One grid parameter: a dotted scenario key ("ice.thickness", "options.breaking_factor",
/// "manoeuvre.drift_deg") and its values as TOML value text ("0.04", "\"port\"", "true").
struct sweep_axis {
    std::string key;
    std::vector<std::string> values;
    int line = 0, column = 0;  ///< where the key is in the sweep file (0: built in code)
};

/// One Monte-Carlo parameter: uniform on [a, b), or normal with mean a and standard deviation b.
struct sweep_distribution {
    enum class kind { uniform, normal };
    std::string key;
    kind type = kind::uniform;
    double a = 0.0, b = 0.0;
    int line = 0, column = 0;  ///< where the key is in the sweep file (0: built in code)
};

/// A sweep: the base scenario file and either a grid (every combination, the last axis varying
/// fastest) or `samples` Monte-Carlo cases drawn from `random` with `seed`.
struct sweep_def {
    std::string path;  ///< the sweep file ("" if built in code)
    std::string base;  ///< base scenario file
    std::vector<sweep_axis> grid;
    std::vector<sweep_distribution> random;
    std::int64_t samples = 0;
    std::uint64_t seed = 0;
};

/// One value of a case: the key, the TOML value text given to load_scenario, and the text of a
/// table cell (a string without its quotes).
struct sweep_value {
    std::string key;
    std::string toml;
    std::string text;
};

/// One case: its index in the sweep, its name ("case_00042") and its values. A case depends only
/// on the sweep and its index (sample i draws from its own stream of `seed`), so shards and
/// workers compute the same cases.
struct sweep_case {
    std::size_t index = 0;
    std::string name;
    std::vector<sweep_value> values;
    /// The (key, TOML value text) pairs for load_scenario(path, overrides).
    std::vector<std::pair<std::string, std::string>> overrides() const;
};

/// Checks `def` (throws ihi::error{errc::invalid_input}) and lists its cases in order.
std::vector<sweep_case> expand_sweep(const sweep_def& def);

/// Loads a sweep file (docs/sweeps.md); `base` resolves against the file's folder.
/// Throws ihi::error{errc::invalid_input} with `FILE:LINE:COL: KEY: problem (allowed: ...)`.
sweep_def load_sweep(const std::string& path);

/// Checks the sweep's keys against the scenario schema before any case runs: loads the base
/// scenario with `first`'s values (a case of `def`, normally case 0) and, where that fails because
/// of a key rather than a value (a key the scenario does not have, one the base already gives in
/// another form such as speed_kn for manoeuvre.speed, a key under a value), throws
/// ihi::error{errc::invalid_input} `SWEEP:LINE:COL: grid.KEY: problem (allowed: ...)` at the key's
/// line in the sweep file. A value a case cannot run with is that case's failure, not this check's.
void check_sweep_keys(const sweep_def& def, const sweep_case& first);

/// One input of a sweep and the FNV-1a 64 hash of its bytes (16 hex digits).
struct sweep_input {
    std::string path;
    std::string hash;
};

/// What a sweep's results depend on besides its own keys and values (which the table checks case by
/// case): the base scenario and every file the base
/// names (hull, dynamics, tables, channel and grid files; scenario::input_files of `first`'s
/// scenario), each with the hash of its contents. A resumed sweep compares them with the ones it
/// started with. Throws ihi::error if a file cannot be read.
std::vector<sweep_input> sweep_inputs(const sweep_def& def, const sweep_case& first);

/// The summary statistics of a run as (column name, value): mean/std/p5/p95 of X, Y, N of every
/// module, the channel width statistics, the window and the step counts. The same names for every
/// run (the columns of a sweep table).
std::vector<std::pair<std::string, double>> summary_columns(const run_result& r);

/// The outcome of one case: its result, or the message of the error that stopped it.
struct sweep_outcome {
    run_result result;
    std::string error;  ///< empty if the case ran
    bool ran = false;   ///< false for a case the pool did not start (after a failure, when asked to stop)
    bool ok() const noexcept { return error.empty(); }
};

/// The case pool of every sweep (run_sweep, run_sweep_outcomes, `ihi sweep`, `ihi validate`, the
/// Python ihi.sweep): calls run_case(i) for i in [0, n) on `threads` threads (<= 0: one per
/// hardware thread), each index once, taking the next index as a thread becomes free. A case that
/// throws has the message in its outcome; with `stop_at_first_failure` no case starts after one
/// failed (those keep ran = false). `on_done(i, outcome)` (may be empty) is called from the worker
/// thread as each case finishes (serialise what it prints). Outcomes are in index order.
std::vector<sweep_outcome> run_case_pool(std::size_t n, const std::function<run_result(std::size_t)>& run_case,
                                         int threads = 0,
                                         const std::function<void(std::size_t, const sweep_outcome&)>& on_done = {},
                                         bool stop_at_first_failure = false);

/// Runs n cases on `threads` threads (the pool of run_sweep; <= 0: one per hardware thread).
/// `make(i)` builds case i's scenario (it may throw: that case fails). A failing case does not
/// stop the others; its message is in its outcome. `on_done(i, outcome)` (may be empty) is called
/// from the worker thread as each case finishes. Outcomes are in index order and identical to
/// running the cases one by one.
std::vector<sweep_outcome> run_sweep_outcomes(std::size_t n, const std::function<scenario(std::size_t)>& make, int threads = 0,
                                              const std::function<void(std::size_t, const sweep_outcome&)>& on_done = {});

/// TOML value text of a number (shortest text that reads back as the same double).
std::string toml_number(double v);
/// TOML value text of a string (quoted, escaped).
std::string toml_string(const std::string& s);

}  // namespace ihi
