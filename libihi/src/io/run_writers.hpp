#pragma once
// The run-directory writers (docs/architecture.md §5 "Outputs of ihi run"): timeseries.csv row by
// row as the run goes, the other files from the run driver's run_state (io/run_driver.hpp).
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "ihi/signal.hpp"
#include "io/run_driver.hpp"

namespace ihi::io {

/// Shortest round-trip-safe text of the run files (9 significant digits).
std::string num(double v);
/// Writes a file completely or throws ihi::error{errc::io_error}.
void write_file(const std::filesystem::path& p, const std::string& content);

/// How a column of timeseries.csv is written: the time with 6 decimals, a count as an integer,
/// anything else as num().
enum class column_kind : char { time, integer, real };

/// The columns of timeseries.csv for a scenario (names in order and kinds) and their values at a
/// step: the one definition behind the file and run_record::columns (Python's to_pandas).
class timeseries_layout {
public:
    explicit timeseries_layout(const scenario& s);
    const std::vector<std::string>& names() const { return names_; }
    const std::vector<column_kind>& kinds() const { return kinds_; }
    /// Appends the row's values, one per name; `smoothed` = the moving mean of the loads (or null
    /// when the scenario has no smoothing).
    void values(const step_row& r, const force_breakdown* smoothed, std::vector<double>& out) const;

private:
    std::vector<std::string> names_;
    std::vector<column_kind> kinds_;
    bool free_ = false;
    bool drift_ = false;      // the ice drifts: its velocity and offset are columns
    bool local_ice_ = false;  // the ice is not uniform: the ice at the bow is a column pair
    bool smoothed_ = false;   // [output] smoothing_s > 0
};

/// The earth-frame direction [deg, (-180, 180]] of a load whose body-frame direction is
/// `dir_body_deg` on a ship at heading `psi` [rad].
double load_direction_earth_deg(double dir_body_deg, double psi);

/// timeseries.csv, one row per `timeseries_every` steps, written as the run goes (flat memory).
class timeseries_writer {
public:
    timeseries_writer(const std::filesystem::path& path, const scenario& s);
    void row(const step_row& r);
    /// Flushes and closes; throws if anything could not be written.
    void close();

private:
    std::filesystem::path path_;
    char buffer_[1 << 16];
    std::ofstream out_;
    std::string line_;
    std::vector<double> values_;
    int every_ = 1;
    timeseries_layout layout_;
    std::unique_ptr<load_smoother> smoother_;  // [output] smoothing_s > 0
};

std::string waterline_csv(const model& m, const run_state& st);
void write_width_csv(const std::filesystem::path& path, run_state& st);
void write_channel_json(const std::filesystem::path& path, run_state& st);
void write_channel_svg(const std::filesystem::path& path, run_state& st, const model& m);
void write_psd_csv(const std::filesystem::path& path, const run_state& st);
std::string summary_json(const scenario& s, const model& m, const run_state& st);

}  // namespace ihi::io
