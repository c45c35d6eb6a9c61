#pragma once
/// @file options.hpp  The table of model options: one descriptor per member of model_options.
///
/// The table is the single description of every option: the scenario reader reads `[options]`
/// by it, make_model() validates by it (so a C++ embedder gets the file's ranges, NaN included),
/// summary.json echoes by it (an `[options]` table that reads back to the same options), and the
/// docs/options.md's option tables are generated from it (`ihi options --markdown`, checked by a test).
/// The key of an option is the name of its member of model_options and its key in `[options]`;
/// an angle is a member in radians and a key `KEY_deg` (or `KEY_rad`) in files.
#include <functional>
#include <string>
#include <vector>

#include "ihi/model.hpp"

namespace ihi {

enum class option_kind {
    flag,     ///< bool
    number,   ///< double, in the unit of the descriptor
    integer,  ///< whole number
    angle,    ///< double in radians in C++; degrees (`_deg`) or radians (`_rad`) in files
    choice,   ///< one of `choices`
};

/// One model option.
struct option_info {
    std::string key;     ///< member of model_options = key of the scenario's [options] table
    std::string module;  ///< the part of the model that reads it: breaking, cusp_cycle, clearing, buoyancy, channel,
                         ///< free_manoeuvre
    option_kind kind = option_kind::number;
    /// Allowed range in file units (angles in degrees); for a choice, the index range.
    double lo = 0.0, hi = 0.0;
    bool lo_open = false, hi_open = false;
    std::string unit;                  ///< unit of the value in files ("" = dimensionless)
    std::vector<std::string> choices;  ///< kind choice: the names, in the order of the enum
    std::string doc;                   ///< meaning, provenance tag and docs/model.md section
    /// NaN, the default, means "derived by make_model()" (breaking_length_speed_coeff).
    bool nan_is_derived = false;
    /// The value in C++ units: a flag 0/1, an angle in radians, a choice its index in `choices`.
    std::function<double(const model_options&)> get;
    std::function<void(model_options&, double)> set;

    /// The key in files: `key`, or `key_deg` for an angle.
    std::string file_key() const { return kind == option_kind::angle ? key + "_deg" : key; }
    /// The value as a file holds it (degrees for an angle).
    double file_value(const model_options& o) const;
    /// The allowed range as text, e.g. "[0, 100]", "(0, 100] s/m", "one of: a, b".
    std::string allowed() const;
};

/// Every model option, grouped by module, in the order of docs/options.md's tables.
const std::vector<option_info>& model_option_table();

/// The option with this key (member name or file key); null if none.
const option_info* find_option(const std::string& key);

/// Checks every option of `o` against the table (finite, in range, a valid choice) and the rules
/// between options (cusp_angle_max >= cusp_angle_min; channel_tile 0 or >= 0.05). Throws
/// ihi::error{invalid_input} "model: options.KEY: VALUE is out of range (allowed: ...)".
void check_model_options(const model_options& o);

/// `o` as the text of an [options] TOML table: every option, in file units, so that
/// read_options_text() of the text gives `o` back (an angle as the shortest degrees that convert
/// back to its radians where such a decimal exists, else to the last bit or two of the
/// degree conversion).
std::string options_toml(const model_options& o);

/// The default of an option as docs/options.md shows it ("true", "local_edge", "1.6 breaking
/// lengths", "derived").
std::string option_default_text(const option_info& d);

/// The docs/options.md's option tables (Markdown, one table per module), generated from the table.
std::string options_markdown();

}  // namespace ihi
