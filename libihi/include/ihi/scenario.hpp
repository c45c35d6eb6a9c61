#pragma once
/// @file scenario.hpp  Scenario files (TOML, DESIGN.md §5) -> model_def + manoeuvre + outputs.
#include <memory>
#include <string>

#include "ihi/model.hpp"
#include "ihi/motion.hpp"

namespace ihi {

/// Output options of a run.
struct output_def {
    double steady_from = 0.0;  ///< start of the statistics window [s]
    int timeseries_every = 1;  ///< write every n-th step to timeseries.csv [-]
    std::string steady_reason = "set by the caller";  ///< why the window starts where it does
    double snapshot_every = 0.0;  ///< channel outline snapshots in channel.json/svg every this many s; 0 = none
};

/// A complete run description.
struct scenario {
    std::string path;        ///< the scenario file (empty if built in code)
    std::string name;        ///< file stem or user-given name
    model_def model;
    std::shared_ptr<const motion> manoeuvre;
    double duration = 0.0;   ///< [s]
    output_def output;
};

/// Loads a scenario file. Relative paths (the hull) resolve against the file's folder.
/// Throws ihi::error{errc::invalid_input} with `FILE:LINE:COL: KEY: problem (allowed: ...)`.
scenario load_scenario(const std::string& path);

/// Checks consistency of a scenario built in code (duration, window, dt against speed).
void validate_scenario(const scenario& s);

}  // namespace ihi
