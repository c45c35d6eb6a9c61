// Running a scenario: in memory, recorded, or into its run directory (docs/architecture.md §5
// "Outputs of ihi run"). The step loop is io/run_driver.cpp, the files io/run_writers.cpp, the
// case pool io/sweep.cpp.
#include <filesystem>
#include <optional>

#include "ihi/error.hpp"
#include "ihi/output_directory.hpp"
#include "ihi/run.hpp"
#include "ihi/signal.hpp"
#include "io/run_driver.hpp"
#include "io/run_writers.hpp"

namespace fs = std::filesystem;

namespace ihi {

run_result run_scenario(const scenario& s, const progress_fn& progress) {
    const auto m = io::prepare_run(s);
    return io::drive_run(s, m, {}, progress, nullptr, {}, {}).result;
}

run_record run_scenario_recorded(const scenario& s, const progress_fn& progress) {
    const auto m = io::prepare_run(s);
    run_record out;
    std::optional<load_smoother> smoother;
    if (s.output.smoothing_s > 0.0) smoother.emplace(s.output.smoothing_s, m->dt());
    const io::timeseries_layout layout(s);
    out.columns = layout.names();
    io::row_observer keep = [&](const io::step_row& r) {
        out.series.push_back({r.t, *r.s, *r.f, *r.c});
        if (smoother) out.smoothed.push_back(smoother->push(*r.f));
        layout.values(r, smoother ? &out.smoothed.back() : nullptr, out.table);
        if (r.a) out.actuators.push_back(*r.a);
        if (r.h) out.hydro.push_back(*r.h);
    };
    io::run_state st = io::drive_run(s, m, {keep}, progress, nullptr, {}, {});
    out.result = std::move(st.result);
    out.channel = std::move(st.channel);
    return out;
}

run_result run_scenario_to_directory(const scenario& s, const std::string& out_dir, const progress_fn& progress,
                                     const std::atomic<bool>* cancel, const step_fn& on_step) {
    const auto m = io::prepare_run(s);  // bad input fails before anything is written
    output_directory dir(out_dir, "summary.json", "an ihi run directory");
    const fs::path tmp(dir.path());
    try {
        io::timeseries_writer ts(tmp / "timeseries.csv", s);
        io::run_state st =
            io::drive_run(s, m, {[&](const io::step_row& r) { ts.row(r); }}, progress, cancel, on_step, dir.path());
        ts.close();
        io::write_file(tmp / "waterline_loads.csv", io::waterline_csv(*m, st));
        io::write_channel_json(tmp / "channel.json", st);
        io::write_width_csv(tmp / "channel_width.csv", st);
        io::write_channel_svg(tmp / "channel.svg", st, *m);
        io::write_psd_csv(tmp / "psd.csv", st);
        io::write_file(tmp / "summary.json", io::summary_json(s, *m, st));
        st.snapshots.reset();
        st.widths.reset();
        dir.publish();
        return st.result;
    } catch (const fs::filesystem_error& e) {
        throw error(errc::io_error, std::string("writing ") + dir.target() + ": " + e.what());
    }
}

}  // namespace ihi
