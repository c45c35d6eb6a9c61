#pragma once
/// @file scenario.hpp  Scenario files (TOML, docs/architecture.md §5) -> model_def + manoeuvre + outputs.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ihi/model.hpp"
#include "ihi/motion.hpp"

namespace ihi {

class simulation;

/// Output options of a run.
struct output_def {
    double steady_from = 0.0;  ///< start of the statistics window [s]
    int timeseries_every = 1;  ///< write every n-th step to timeseries.csv [-]
    std::string steady_reason = "set by the caller";  ///< why the window starts where it does
    double snapshot_every = 0.0;  ///< channel outline snapshots in channel.json/svg every this many s; 0 = none
    /// Trailing moving mean of the loads over this many seconds (ihi::load_smoother): smoothed
    /// columns in timeseries.csv and run_record::smoothed; 0 = off [s].
    double smoothing_s = 0.0;
    /// Along-track spacing of the channel_width.csv samples [m]; 0 = one mean segment length (to
    /// resolve cusps of breaking length R, choose at most R / 4).
    double width_spacing = 0.0;
    /// Named statistics windows besides the steady window ([[output.window]] name, from_s, to_s):
    /// e.g. before and after a change of the drift direction. summary.json "windows".
    struct window {
        std::string name;
        double from = 0.0, to = 0.0;  ///< [s]
    };
    std::vector<window> windows;
};

/// A free manoeuvre (mode 3): the control law and where it starts.
struct free_run {
    std::shared_ptr<const control_law> law;
    motion_sample initial;     ///< start pose and body velocities
    actuator_state actuators;  ///< start rudder angle and propeller rate (and orders)
};

/// A complete run description.
struct scenario {
    std::string path;        ///< the scenario file (empty if built in code)
    std::string name;        ///< file stem or user-given name
    model_def model;
    std::shared_ptr<const motion> manoeuvre;  ///< prescribed manoeuvres (null for a free one)
    std::optional<free_run> free;             ///< free manoeuvres (then `manoeuvre` is null)
    double duration = 0.0;   ///< [s]
    output_def output;
    /// Where the existing channel of [ice_field] came from, echoed in summary.json: a channel file
    /// (as given, and the "t_s" / "step" it records; NaN / -1 if it has none) and a track and width.
    struct channel_source {
        std::string file;
        double t_s = std::numeric_limits<double>::quiet_NaN();
        long long step = -1;
        std::vector<vec2> track;
        double width = 0.0;
    } channel_source;
    /// Doubtful but runnable input found while reading, (kind, message): summary.json lists the kinds
    /// in "warnings" (count 1) and the messages in "warning_notes"; `ihi run` prints them on stderr.
    std::vector<std::pair<std::string, std::string>> warnings;
    /// The files the scenario file names and load_scenario read (hull, dynamics, tables, channel
    /// and grid files), as resolved paths in the order read; empty if built in code.
    std::vector<std::string> input_files;
};

/// The manoeuvre's type name ("straight", ..., "turning_circle", "zigzag", ...).
std::string manoeuvre_type(const scenario& s);
/// The prescribed manoeuvre's nominal speed, or a free run's initial speed [m/s].
double nominal_speed(const scenario& s);
/// The manoeuvre's parameters (name with unit, value).
std::vector<std::pair<std::string, double>> manoeuvre_parameters(const scenario& s);

/// Loads a scenario file. Relative paths (the hull) resolve against the file's folder.
/// Throws ihi::error{errc::invalid_input} with `FILE:LINE:COL: KEY: problem (allowed: ...)`.
scenario load_scenario(const std::string& path);

/// A scenario without [manoeuvre]: a model for host-driven use only (no manoeuvre, no run).
bool is_host_only(const scenario& s) noexcept;

/// The keys of an [options] table given as TOML text (e.g. "segments_per_side = 90"), checked as
/// the scenario reader checks them (or an [options] table of them, as options_toml() writes); errors read `SOURCE:LINE:COL: options.KEY: problem (allowed: ...)`.
model_options read_options_text(const std::string& text, const std::string& source_name = "options");

/// The final channel of a run directory's channel.json (outer boundaries, earth frame) as
/// existing channel polygons, or of a file save_channel_file() wrote. A channel with islands of
/// intact ice (holes) is refused: ihi does not start from one yet. Errors name the file and the
/// problem.
std::vector<ring> load_channel_file(const std::string& path);
/// As load_channel_file(path), also giving the file's "t_s" and "step" (a run's channel.json has no
/// "t_s": the time of its track's last row; NaN and -1 if there is none).
std::vector<ring> load_channel_file(const std::string& path, double& t_s, long long& step);

/// Writes the simulation's channel now (simulation::channel(): earth frame, the ice's drift
/// applied) as a channel.json that load_channel_file() reads: "frame", "orientation", the time
/// "t_s" and "step" it belongs to, the ice's offset "ice_drift_offset_m" and "channel" (outer
/// boundaries counter-clockwise, holes clockwise). Written to PATH.incomplete-PID-N and renamed onto
/// PATH, so PATH is either the old file or the whole new one. Throws ihi::error{errc::io_error}
/// naming the path if it cannot be written.
void save_channel_file(const simulation& sim, const std::string& path);

/// Reads an ice grid file (docs/model.md §2.7): CSV with the header `x_m,y_m` and one or more of
/// thickness_m, flexural_strength_pa, crushing_strength_pa, shear_strength_pa, elastic_modulus_pa,
/// poisson, density_kgpm3, friction; one row per node of a regular rectangular grid (ice frame, any
/// order). The properties not given are `background`'s. Errors name the file, the line and the
/// column: a hole (a missing node), a node twice, an irregular spacing, NaN or out-of-range values,
/// an unknown column.
ice_grid_def load_ice_grid(const std::string& path, const ice_def& background);

/// Loads a scenario file with some keys replaced first: `overrides` are (dotted key, TOML value
/// text) pairs such as {"ice.thickness", "0.05"}, {"manoeuvre.turn", "\"port\""}, applied to the
/// parsed file (missing tables are created) and then checked like the file's own keys. An error
/// in an override reads `PATH (override KEY = VALUE): KEY: problem (allowed: ...)`.
scenario load_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides);

/// Checks consistency of a scenario built in code (duration, window, dt against speed).
void validate_scenario(const scenario& s);
/// The same with `m`, the model already made from s.model (make_model is not called again).
void validate_scenario(const scenario& s, const model& m);

}  // namespace ihi
