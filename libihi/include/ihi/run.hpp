#pragma once
/// @file run.hpp  Running a scenario to completion and writing the run directory.
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ihi/forces.hpp"
#include "ihi/scenario.hpp"
#include "ihi/simulation.hpp"

namespace ihi {

/// Statistics of one load channel over the steady window: mean, its standard error (batch
/// means), (population) standard deviation, the exact nearest-rank 95th percentile, the extremes,
/// and the frequency of the largest density of its Welch spectrum above zero (NaN when the load
/// does not fluctuate: std <= 1e-9 of its magnitude, or the window is too short for a spectrum).
struct load_stats {
    double mean = 0.0;
    /// Standard error of the mean by batch means: the window cut into load_stats_batches
    /// consecutive batches (sample i in batch floor(i B / n)), the standard deviation of their
    /// means (n - 1 in the denominator: B - 1) / sqrt(B). Sound when a batch is much longer than
    /// the load's correlation time. NaN for windows of fewer than 2 B samples.
    double mean_se = std::numeric_limits<double>::quiet_NaN();
    double std = 0.0;
    double p5 = 0.0;   ///< 5th percentile (for a negative load, its largest magnitude side)
    double p95 = 0.0;  ///< 95th percentile
    double min = 0.0;
    double max = 0.0;
    double dominant_frequency = std::numeric_limits<double>::quiet_NaN();  ///< [Hz]
};

/// Batches of the standard error of the mean (load_stats::mean_se).
inline constexpr int load_stats_batches = 20;

/// Statistics of the three loads of one module.
struct force_stats {
    load_stats X, Y, N;
};

/// The resultant horizontal ice load over a window: statistics of its magnitude |F| = hypot(X, Y)
/// of the total load, and the direction of the mean load vector (towards which it acts) in the
/// body frame (from x towards y, starboard) and in the earth frame (the body vector rotated by
/// the heading at each step, then averaged) [deg, (-180, 180]; NaN for a zero mean].
struct resultant_stats {
    load_stats magnitude;  ///< [N]
    double dir_body_deg = std::numeric_limits<double>::quiet_NaN();
    double dir_earth_deg = std::numeric_limits<double>::quiet_NaN();
};

/// The statistics of a named window ([[output.window]]): every module and the resultant.
struct window_stats {
    std::string name;
    double from = 0.0, to = 0.0;  ///< [s]
    std::size_t samples = 0;      ///< steps in the window
    force_stats breaking, clearing, buoyancy, total;
    resultant_stats resultant;
};

/// Statistics of the ice-breaking events of one failure mode (or all) over the steady window
/// (simulation::breaking_events()): means of R, theta, the failure force and the contact length.
struct event_stats {
    std::int64_t count = 0;
    double rate = 0.0;                 ///< events per second of the window [1/s]
    double mean_radius = 0.0;          ///< [m]
    double mean_angle = 0.0;           ///< [rad]
    double mean_force = 0.0;           ///< [N]
    double mean_contact_length = 0.0;  ///< [m]
};

/// The breaking events of the steady window, in all and by failure mode.
struct breaking_event_stats {
    event_stats all, bending, shear, crushing;
    event_stats sliding;  ///< cusp cycle: sliding contacts (the cusp goes without load, docs/model.md §3.10)
};

/// The Welch spectrum the dominant frequencies come from (psd.csv of a run directory).
struct spectrum_info {
    std::size_t segment_samples = 0;  ///< Hann window length (0: the window was too short)
    std::size_t segments = 0;         ///< averaged half-overlapping segments
    double resolution = 0.0;          ///< bin width [Hz]
};

/// Result of a complete run.
/// The ice the contacts met over the steady window (docs/model.md §2.7): every contact piece of
/// every step, weighted by its length (and so by the time it was in contact).
struct ice_met_stats {
    double contact_length_time = 0.0;  ///< sum over the window's steps of the contact length x dt [m s] (0: none met)
    double thickness_mean = 0.0, thickness_min = 0.0, thickness_max = 0.0;                          ///< [m]
    double flexural_strength_mean = 0.0, flexural_strength_min = 0.0, flexural_strength_max = 0.0;  ///< [Pa]
};

struct run_result {
    force_stats breaking, clearing, buoyancy, total;
    resultant_stats resultant;          ///< the resultant ice load over the steady window
    std::vector<window_stats> windows;  ///< the scenario's [[output.window]]s, in order
    ice_met_stats ice_met;        ///< the ice the contacts met over the steady window
    double steady_from = 0.0;     ///< [s]
    /// End of the statistics window [s]: the duration, or earlier where a default window of a
    /// steady manoeuvre (straight, backing, constant radius) met no intact ice at all for one
    /// waterline length of travel (re-entry into its own channel, or open water): the window ends
    /// where that stretch began, and `window_note` says so.
    double steady_to = 0.0;
    std::string window_note;      ///< why the window ended early ("" if it did not)
    double duration = 0.0;        ///< [s]
    std::int64_t steps = 0;
    std::int64_t channel_updates = 0;
    warning_counts warnings;      ///< the simulation's warnings at the end of the run (summary.json "warnings")
    double wall_time = 0.0;       ///< [s]
    double real_time_factor = 0.0;  ///< simulated time / wall time [-]
    double wall_time_per_step = 0.0;  ///< [s]
    double channel_width_mean = 0.0;  ///< over the steady window [m]
    double channel_width_min = 0.0;
    double channel_width_max = 0.0;
    breaking_event_stats events;  ///< over the steady window
    spectrum_info spectrum;
    /// Free manoeuvres: the standard indices (turning circle, zig-zag) and the mean surge speed
    /// and propeller rate over the statistics window ("mean_surge_speed_mps", ...).
    std::vector<std::pair<std::string, double>> indices;
    /// Free manoeuvres: the ship's L/V [s] (the run's L / U0 x sqrt(scale ratio), Froude scaling)
    /// and the IMO MSC.137(76) criteria of a standard turning or zig-zag test (imo_msc137_criteria).
    double ship_L_over_V = 0.0;
    std::vector<imo_criterion> imo;
    /// Doubts about the run's own results, (kind, message), e.g. ("turning_stalled", "stalled: the
    /// speed fell to ..."): summary.json lists the kinds in "warnings" and the messages in
    /// "warning_notes" (with the scenario's), `ihi run` prints them on stderr.
    std::vector<std::pair<std::string, std::string>> run_warnings;
};

/// Progress callback: fraction done in [0, 1].
using progress_fn = std::function<void(double)>;
/// Called after every step with the step index and the simulated time [s] (e.g. to pace a run
/// against the wall clock).
using step_fn = std::function<void(std::int64_t, double)>;

/// Runs the scenario in memory (no files). `progress` may be empty.
run_result run_scenario(const scenario& s, const progress_fn& progress = {});

/// One recorded step of a run (a row of timeseries.csv): time, pose and body velocities, loads
/// per module and the contact counts.
struct run_sample {
    double t = 0.0;  ///< [s]
    motion_sample state;
    force_breakdown forces;
    contact_summary contact;
};

/// A run in memory: the result, every step (t = 0 first) and the final channel.
struct run_record {
    run_result result;
    std::vector<run_sample> series;
    /// Free manoeuvres: the actuators and open-water forces at each row of `series` (else empty).
    std::vector<actuator_state> actuators;
    std::vector<hydro_breakdown> hydro;
    std::vector<polygon_with_holes> channel;  ///< final channel, earth frame
    /// With `[output] smoothing_s` > 0: the loads of each row of `series` smoothed (ihi::load_smoother), else empty.
    std::vector<force_breakdown> smoothed;
    /// The columns of timeseries.csv for this scenario (the same names in the same order) and
    /// their values at each row of `series`, row-major (columns.size() values a row).
    std::vector<std::string> columns;
    std::vector<double> table;
};

/// Runs the scenario in memory and keeps the time series and the channel (what run_scenario_to_directory
/// writes, without files). The result equals run_scenario's.
run_record run_scenario_recorded(const scenario& s, const progress_fn& progress = {});

/// Runs the scenario and writes the run directory `out_dir` (timeseries.csv, summary.json,
/// waterline_loads.csv, channel.json, channel.svg, channel_width.csv, psd.csv). timeseries.csv is
/// written as the run goes and the statistics come from spill files, so memory stays flat in the
/// run length. Files are written into a temporary sibling
/// directory that is renamed to `out_dir` only when complete; an existing `out_dir` is replaced
/// only then. Throws ihi::error{errc::io_error} if the directory cannot be written.
/// `cancel` (may be null) is polled every step: when it becomes true the run stops with
/// ihi::error{errc::interrupted} and nothing is written (an earlier run directory is kept).
/// `on_step` (may be empty) is called after every step.
run_result run_scenario_to_directory(const scenario& s, const std::string& out_dir,
                                     const progress_fn& progress = {}, const std::atomic<bool>* cancel = nullptr,
                                     const step_fn& on_step = {});

/// Runs many scenarios in parallel, one simulation per thread (no shared mutable state: each
/// run builds its own model and simulation). `threads` <= 0 uses every hardware thread.
/// Results are in the order of `scenarios` and identical to running them one by one.
/// The first failure is rethrown after all threads have stopped.
std::vector<run_result> run_sweep(const std::vector<scenario>& scenarios, int threads = 0);

}  // namespace ihi
