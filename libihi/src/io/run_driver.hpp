#pragma once
// The run driver: steps a scenario's simulation to its end, hands every step to the observers
// (the streaming writers, a recorder) and keeps, in memory bounded independently of the run
// length, what the statistics and the end-of-run writers need; everything that grows with the
// run goes to spill files (docs/architecture.md §5 "Outputs of ihi run").
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ihi/dynamics.hpp"
#include "ihi/run.hpp"
#include "ihi/scenario.hpp"
#include "ihi/simulation.hpp"
#include "io/spill.hpp"
#include "spectrum.hpp"

namespace ihi::io {

/// One step of a run as the observers see it (a row of timeseries.csv); `a`, `h` only in free
/// manoeuvres (else null).
struct step_row {
    std::int64_t k = 0;
    double t = 0.0;
    const motion_sample* s = nullptr;
    const force_breakdown* f = nullptr;
    const contact_summary* c = nullptr;
    const actuator_state* a = nullptr;
    const hydro_breakdown* h = nullptr;
    const simulation* sim = nullptr;
};

/// Called with row 0 (t = 0) and then after every step.
using row_observer = std::function<void(const step_row&)>;

/// Per-segment time sums over the steady window (waterline_loads.csv).
struct segment_sums {
    double contact_time = 0.0;         // steps in contact
    double contact_length = 0.0;       // sum of contact length
    double fn_mode[4] = {0, 0, 0, 0};  // breaking normal force by mode (index failure_mode)
    double fn_clearing = 0.0;
    double f_buoyancy = 0.0;
    generalized_force breaking, clearing, buoyancy;
};

/// One sample of the channel width along the track.
struct width_sample {
    double s, t, x, y, width;
    bool steady;
};

/// What a finished run leaves for the writers: bounded in memory, the rest in spill files.
struct run_state {
    std::shared_ptr<const ihi::model> run_model;  // the model the run used
    run_result result;
    std::vector<polygon_with_holes> channel;  // final channel, earth frame
    std::vector<segment_sums> segs;
    std::int64_t steady_steps = 0;
    // Mean kinematics over the steady window (u, v, r, drift).
    double mean_u = 0.0, mean_v = 0.0, mean_r = 0.0, mean_drift = 0.0;
    // First and last state, the time of the last row, the extent of the track.
    motion_sample first, last;
    vec2 drift_offset_end{};  // how far the ice moved over the run [m] (earth frame)
    double t_last = 0.0;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    // The track decimated to about 2000 rows (channel.json: t, x, y, psi) and 1000 rows (channel.svg: x, y).
    std::vector<double> track_json, track_svg;
    // Channel snapshots: per snapshot t, the polygon count, per polygon the outer ring and the holes
    // (each ring: its point count, then x, y pairs); widths: s, t, x, y, width, steady per sample.
    std::unique_ptr<spill_file> snapshots, widths;
    std::size_t n_snapshots = 0, n_widths = 0, n_widths_steady = 0;
    std::size_t n_widths_open_water = 0;  // width samples left out: in the open water of t = 0
    /// Welch PSD of the 12 loads over the window (null: too short), channels X, Y, N of breaking,
    /// clearing, buoyancy, total.
    std::unique_ptr<welch_psd> psd;
    /// Peak bytes the driver's own buffers held during the run (flat in run length; tested).
    std::size_t buffer_bytes = 0;
};

/// Reads one snapshot back from run_state::snapshots (after rewind()).
bool read_snapshot(spill_file& f, double& t, std::vector<polygon_with_holes>& channel);
/// Reads one width sample back from run_state::widths (after rewind()).
bool read_width(spill_file& f, width_sample& w);

/// Validates the scenario and builds its model (bad input fails here, before anything runs).
std::shared_ptr<const model> prepare_run(const scenario& s);

/// Runs the scenario on model `m` (from prepare_run) to its end. `spill_dir` holds the spill
/// files (empty: the system's temporary directory). `cancel` is polled every step.
run_state drive_run(const scenario& s, const std::shared_ptr<const model>& m,
                    const std::vector<row_observer>& observers, const progress_fn& progress,
                    const std::atomic<bool>* cancel, const step_fn& on_step, const std::string& spill_dir);

}  // namespace ihi::io
