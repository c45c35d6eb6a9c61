#pragma once
/// @file validation.hpp  Measured data for `ihi validate` (validation/README.md): the CSV format,
/// unit conversion, tolerances and the comparison arithmetic.
#include <string>
#include <vector>

#include "ihi/run.hpp"

namespace ihi {

/// One measured value, converted to SI.
struct measured_value {
    std::string case_id;      ///< a case of the matrix (scenario name)
    std::string quantity;     ///< "X", "Y", "N" or "channel_width"
    double value = 0.0;       ///< SI: N, N m or m
    double uncertainty = 0.0; ///< SI, same unit as value; 0 when not given
    std::string unit;         ///< the unit as written in the file
    std::string source;       ///< free text (report, test number)
    double tolerance = 0.0;   ///< relative tolerance [-] (row value or the quantity's default)
    int line = 0;             ///< line in the file (1 = header)
};

/// Quantities accepted in a measured-data file, with their SI unit.
const std::vector<std::pair<std::string, std::string>>& measured_quantities();

/// Default relative tolerance of a quantity (docs/terry_fox.md §4): X 0.15 (resistance), N 0.25 (yaw
/// moment), Y 0.25 (like the yaw moment: both come from the same PMM balance), channel width 0.10.
double default_tolerance(const std::string& quantity);

/// Converts `value` in `unit` to SI for `quantity`. Throws ihi::error{invalid_input} naming the
/// allowed units when the unit does not fit the quantity.
double to_si(const std::string& quantity, const std::string& unit, double value);

/// Reads a measured-data CSV: header `case_id,quantity,value,unit,uncertainty,source` with an
/// optional seventh column `tolerance_pct`. Rows with an empty value are skipped (the template
/// lists every case with empty values). `known_cases`: the matrix; an unknown case id, quantity
/// or unit, a non-finite number or a duplicated (case, quantity) is an error
/// `FILE:LINE: FIELD: problem (allowed: ...)` (ihi::error{invalid_input}).
std::vector<measured_value> load_measured(const std::string& path, const std::vector<std::string>& known_cases);

/// The prediction of a run for a quantity (SI): the steady-window mean of the total load, or the
/// mean channel width.
double predicted_value(const run_result& r, const std::string& quantity);

/// A prediction against a measurement.
struct comparison {
    measured_value measured;
    double predicted = 0.0;  ///< SI
    double error = 0.0;      ///< predicted - measured, SI
    double relative_error = 0.0;  ///< error / |measured| (0 when measured is 0)
    double allowed = 0.0;    ///< tolerance x |measured| + uncertainty, SI
    bool inside = false;     ///< |error| <= allowed
};

/// The fields of one line of ihi's CSV inputs (measured data, as-run conditions): comma-separated,
/// optionally double-quoted ("" inside quotes is a quote), each trimmed of blanks.
std::vector<std::string> split_csv_fields(const std::string& line);

/// Compares one prediction with one measurement: inside when |predicted - measured| <=
/// tolerance |measured| + uncertainty.
comparison compare(const measured_value& m, double predicted);

}  // namespace ihi
