// `ihi sweep`: a parameter grid or Monte-Carlo samples over a base scenario, one table row per
// case, shardable over machines (Slurm job arrays, GNU parallel) and joined by `ihi sweep merge`.
// The cases run on the library's sweep pool (run_sweep_outcomes, the pool of `ihi hv`/`ihi validate`).
//
// DIR/sweep.json    the shard's manifest (sweep file, number of cases, shard, table header)
// DIR/cases/NAME.csv one case: the header and its row (written when the case ends: resumable)
// DIR/results.csv   the shard's table: the header and its rows in case order
#include "sweep.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "case_progress.hpp"
#include "ihi/error.hpp"
#include "ihi/scenario.hpp"
#include "ihi/sweep.hpp"

namespace fs = std::filesystem;

namespace {

std::string csv_cell(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

// Writes `text` to `path` through a temporary sibling and a rename: never half-written.
void write_atomically(const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".incomplete";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f << text;
        f.flush();
        if (!f) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw ihi::error(ihi::errc::io_error, path.string() + ": cannot write");
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw ihi::error(ihi::errc::io_error, path.string() + ": " + ec.message());
}

std::string read_text(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw ihi::error(ihi::errc::io_error, path.string() + ": cannot open file");
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

// Number of the shard "I/N" (1-based) and the count; throws invalid_input.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
    std::size_t i = 0, n = 0;
    char slash = 0, extra = 0;
    std::istringstream in(s);
    if (!(in >> i >> slash >> n) || slash != '/' || in >> extra || n < 1 || i < 1 || i > n)
        throw ihi::error(ihi::errc::invalid_input, fmt::format("--shard: '{}' (allowed: I/N with 1 <= I <= N, e.g. 2/8)", s));
    return {i, n};
}

std::string table_header(const ihi::sweep_case& c) {
    std::string h = "case,name";
    for (const auto& v : c.values) h += "," + csv_cell(v.key);
    h += ",status,error";
    for (const auto& [name, value] : ihi::summary_columns(ihi::run_result{})) h += "," + name;
    return h + "\n";
}

// The row of a case: index, name, values, status, error, then the summary (empty cells if it failed).
std::string table_row(const ihi::sweep_case& c, const ihi::sweep_outcome& o) {
    std::string row = fmt::format("{},{}", c.index, c.name);
    for (const auto& v : c.values) row += "," + csv_cell(v.text);
    row += o.ok() ? ",ok," : ",error," + csv_cell(o.error);
    for (const auto& [name, value] : ihi::summary_columns(o.result)) row += o.ok() ? "," + ihi::toml_number(value) : ",";
    return row + "\n";
}

// The first cells of a row (case, name and values): what identifies it within the sweep.
std::string row_key(const ihi::sweep_case& c) {
    std::string k = fmt::format("{},{}", c.index, c.name);
    for (const auto& v : c.values) k += "," + csv_cell(v.text);
    return k + ",";
}

// The cell after the case, name and `n_values` value cells of a table row (its status), reading
// quoted cells as csv_cell() writes them.
std::string status_cell(const std::string& row, std::size_t n_values) {
    std::size_t cell = 0, i = 0;
    const std::size_t want = 2 + n_values;
    std::string text;
    while (i < row.size()) {
        text.clear();
        if (row[i] == '"') {
            for (++i; i < row.size(); ++i) {
                if (row[i] == '"' && i + 1 < row.size() && row[i + 1] == '"') {
                    text += '"';
                    ++i;
                } else if (row[i] == '"') {
                    ++i;
                    break;
                } else {
                    text += row[i];
                }
            }
        } else {
            while (i < row.size() && row[i] != ',' && row[i] != '\n') text += row[i++];
        }
        if (cell == want) return text;
        if (i >= row.size() || row[i] != ',') break;
        ++i;
        ++cell;
    }
    return "";
}

nlohmann::json inputs_json(const std::vector<ihi::sweep_input>& inputs) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& i : inputs) a.push_back({{"path", i.path}, {"fnv1a64", i.hash}});
    return a;
}

// What changed between the inputs a sweep started with and today's ("" if nothing).
std::string changed_inputs(const nlohmann::json& old, const std::vector<ihi::sweep_input>& now) {
    if (!old.is_array()) return "the directory records no input fingerprint (made by an older ihi)";
    std::map<std::string, std::string> was;
    for (const auto& i : old) was[i.value("path", "")] = i.value("fnv1a64", "");
    std::vector<std::string> what;
    for (const auto& i : now) {
        auto it = was.find(i.path);
        if (it == was.end())
            what.push_back(i.path + " (new)");
        else if (it->second != i.hash)
            what.push_back(i.path + " (changed)");
        if (it != was.end()) was.erase(it);
    }
    for (const auto& [path, hash] : was) what.push_back(path + " (no longer named)");
    std::string out;
    for (const auto& w : what) out += (out.empty() ? "" : ", ") + w;
    return out;
}

// Exit codes of `ihi sweep` (docs/sweeps.md): 0 every case ran, 3 some failed, 4 all failed;
// 2 bad input (before any case ran), 130 interrupted.
constexpr int exit_some_failed = 3, exit_all_failed = 4;

int run_shard(const sweep_command& o) {
    const ihi::sweep_def def = ihi::load_sweep(o.file);
    const auto [shard, shards] = parse_shard(o.shard);
    const std::vector<ihi::sweep_case> all = ihi::expand_sweep(def);
    // Before anything is written or run: every sweep key is a key of the scenario.
    ihi::check_sweep_keys(def, all.front());
    const std::vector<ihi::sweep_input> inputs = ihi::sweep_inputs(def, all.front());
    std::vector<const ihi::sweep_case*> mine;
    for (const auto& c : all)
        if (c.index % shards == shard - 1) mine.push_back(&c);
    const std::string header = table_header(all.front());
    const fs::path dir(o.out), cases = dir / "cases";
    const fs::path manifest = dir / "sweep.json";
    nlohmann::json m = {{"sweep", fs::absolute(o.file).lexically_normal().string()},
                        {"base", def.base},
                        {"cases", all.size()},
                        {"shard", shard},
                        {"shards", shards},
                        {"header", header},
                        {"inputs", inputs_json(inputs)}};
    std::error_code ec;
    std::string changed;  // the inputs that differ from those the directory's cases ran with
    if (fs::exists(manifest)) {
        const nlohmann::json old = nlohmann::json::parse(read_text(manifest), nullptr, false);
        if (old.is_discarded() || old.value("header", "") != header || old.value("cases", 0u) != all.size() ||
            old.value("shard", 0u) != shard || old.value("shards", 0u) != shards)
            throw ihi::error(ihi::errc::invalid_input, fmt::format("{}: holds another sweep or shard (allowed: the same sweep file "
                                                                   "and --shard to resume, or a new directory)", dir.string()));
        changed = changed_inputs(old.contains("inputs") ? old["inputs"] : nlohmann::json(), inputs);
    }
    if (o.restart) {  // start over: the old cases and tables go, the manifest is rewritten below
        fs::remove_all(cases, ec);
        fs::remove(dir / "results.csv", ec);
        fs::remove(manifest, ec);
    }
    // Resume (read only): a case whose file exists (written only when the case ended) and that ran
    // is done; a case that failed runs again, also with new values from the sweep file.
    std::vector<std::string> rows(mine.size());
    std::vector<std::size_t> todo;
    std::size_t earlier = 0, rerun = 0;
    for (std::size_t k = 0; k < mine.size(); ++k) {
        const fs::path f = cases / (mine[k]->name + ".csv");
        if (!fs::exists(f)) {
            todo.push_back(k);
            continue;
        }
        const std::string text = read_text(f);
        if (text.compare(0, header.size(), header) != 0)
            throw ihi::error(ihi::errc::invalid_input, fmt::format("{}: is a case of another sweep (allowed: a new directory)", f.string()));
        const std::string row = text.substr(header.size());
        const bool same_values = row.compare(0, row_key(*mine[k]).size(), row_key(*mine[k])) == 0;
        const bool ran = status_cell(row, mine[k]->values.size()) == "ok";
        if (!same_values && ran)
            throw ihi::error(
                ihi::errc::invalid_input,
                fmt::format("{}: ran with other values of the sweep file (allowed: the values it ran with, "
                            "--restart to run every case again, or a new directory)",
                            f.string()));
        if (ran) {
            rows[k] = row;
            ++earlier;
        } else {  // failed (with these values or others): it runs again
            ++rerun;
            todo.push_back(k);
        }
    }
    // Only the cases that ran are stale after a change of the inputs; failed cases run again anyway.
    if (!changed.empty() && earlier > 0)
        throw ihi::error(
            ihi::errc::invalid_input,
            fmt::format("{}: the sweep's inputs changed since {} of its cases ran: {}; their rows would be "
                        "stale (allowed: start over with `ihi sweep {} -o {} --restart`, which re-runs every case, "
                        "or give a new -o directory, or restore the inputs)",
                        dir.string(), earlier, changed, o.file, o.out));
    fs::create_directories(cases, ec);
    if (!fs::is_directory(cases))
        throw ihi::error(ihi::errc::io_error, cases.string() + ": cannot create the directory");
    write_atomically(manifest, m.dump(2) + "\n");  // with today's inputs
    ihi::cli::case_progress progress("ihi sweep", todo.size(), !o.quiet);
    std::mutex failures_mutex;
    std::vector<std::pair<std::size_t, std::string>> failures;  // (case index, error)
    ihi::run_sweep_outcomes(
        todo.size(), [&](std::size_t j) { return ihi::load_scenario(def.base, mine[todo[j]]->overrides()); }, o.jobs,
        [&](std::size_t j, const ihi::sweep_outcome& out) {
            const ihi::sweep_case& c = *mine[todo[j]];
            const std::string row = table_row(c, out);
            write_atomically(cases / (c.name + ".csv"), header + row);
            rows[todo[j]] = row;
            if (!out.ok()) {
                {
                    std::lock_guard<std::mutex> lock(failures_mutex);
                    failures.emplace_back(c.index, out.error);
                }
                progress.note(fmt::format("ihi sweep: {} failed: {}", c.name, out.error));
            }
            progress.done(c.name, out.ok(), out.ok() ? "ok" : "failed");
        });
    progress.finish();
    std::string table = header;
    for (const auto& r : rows) table += r;
    write_atomically(dir / "results.csv", table);
    fmt::print("sweep {}: shard {}/{}: {} of {} cases ({} run now{}, {} done earlier, {} failed) -> {}\n", o.file,
               shard, shards, mine.size(), all.size(), todo.size(),
               rerun > 0 ? fmt::format(" of which {} failed before", rerun) : "", earlier, failures.size(),
               (dir / "results.csv").string());
    if (failures.empty()) return 0;
    std::sort(failures.begin(), failures.end());
    std::string names;
    for (std::size_t i = 0; i < failures.size() && i < 10; ++i) names += (i ? ", " : "") + all[failures[i].first].name;
    if (failures.size() > 10) names += fmt::format(", ... ({} more)", failures.size() - 10);
    const bool every = failures.size() == mine.size();
    fmt::print(stderr, "ihi sweep: {} of {} case(s) failed ({}); the first error ({}): {}\n", failures.size(),
               mine.size(), names, all[failures.front().first].name, failures.front().second);
    fmt::print(stderr,
               "ihi sweep: their rows in {} have status \"error\"; fix the cause and run the same command again: the "
               "failed cases run again (a fix in the base scenario or a file it names needs --restart once other cases "
               "have run) (exit code {})\n",
               (dir / "results.csv").string(), every ? exit_all_failed : exit_some_failed);
    return every ? exit_all_failed : exit_some_failed;
}

int run_merge(const sweep_command& o) {
    std::string header;
    std::size_t total = 0;
    std::map<std::size_t, std::string> rows;
    for (const auto& d : o.dirs) {
        const fs::path dir(d);
        const nlohmann::json m = nlohmann::json::parse(read_text(dir / "sweep.json"), nullptr, false);
        if (m.is_discarded() || !m.contains("header") || !m.contains("cases"))
            throw ihi::error(ihi::errc::invalid_input, (dir / "sweep.json").string() + ": not a sweep manifest");
        if (!fs::exists(dir / "results.csv"))
            throw ihi::error(ihi::errc::invalid_input, fmt::format("{}: no results.csv (the shard has not finished: run it again to resume)", d));
        if (header.empty()) {
            header = m["header"].get<std::string>();
            total = m["cases"].get<std::size_t>();
        } else if (m["header"].get<std::string>() != header || m["cases"].get<std::size_t>() != total) {
            throw ihi::error(ihi::errc::invalid_input, fmt::format("{}: a shard of another sweep (its header or case count differs)", d));
        }
        std::istringstream in(read_text(dir / "results.csv"));
        std::string line;
        std::getline(in, line);
        if (line + "\n" != header) throw ihi::error(ihi::errc::invalid_input, (dir / "results.csv").string() + ": header differs from sweep.json");
        while (std::getline(in, line)) {
            const std::size_t index = std::stoul(line.substr(0, line.find(',')));
            if (!rows.emplace(index, line + "\n").second)
                throw ihi::error(ihi::errc::invalid_input, fmt::format("{}: case {} is also in another directory", d, index));
        }
    }
    if (rows.size() != total) {
        std::size_t missing = 0, first = total;
        for (std::size_t i = 0; i < total; ++i)
            if (!rows.count(i)) {
                ++missing;
                first = std::min(first, i);
            }
        throw ihi::error(ihi::errc::invalid_input,
                         fmt::format("{} of {} cases missing (the first is case {}): give every shard's directory", missing, total, first));
    }
    std::string table = header;
    for (const auto& [i, r] : rows) table += r;
    if (o.merged.empty()) {
        fmt::print("{}", table);
    } else {
        write_atomically(o.merged, table);
        fmt::print(stderr, "merged {} cases from {} directories -> {}\n", total, o.dirs.size(), o.merged);
    }
    return 0;
}

}  // namespace

void register_sweep(CLI::App& app, sweep_command& c) {
    c.cmd = app.add_subcommand("sweep", "a parameter grid or Monte-Carlo samples over a base scenario: one table row per case");
    c.cmd->add_option("sweep", c.file, "sweep file (TOML: base scenario and [grid] or [samples])");
    c.cmd->add_option("-o,--output", c.out, "output directory (results.csv, cases/; resumable)");
    c.cmd->add_option("--shard", c.shard, "run only shard I of N (cases with index mod N = I - 1), e.g. 2/8");
    c.cmd->add_option("-j,--jobs", c.jobs, "parallel simulations (default: one per core)")->check(CLI::Range(0, 1024));
    c.cmd->add_flag("--restart", c.restart, "discard the directory's finished cases and run every case again");
    c.cmd->add_flag("-q,--quiet", c.quiet, "no progress lines on stderr (failures and the summary are still printed)");
    c.cmd->require_subcommand(0, 1);
    c.merge = c.cmd->add_subcommand("merge", "join the tables of shards into one (the unsharded table, byte for byte)");
    c.merge->add_option("dirs", c.dirs, "output directories of the shards")->required();
    c.merge->add_option("-o,--output", c.merged, "table to write (default: standard output)");
}

int run_sweep_command(const sweep_command& c) {
    if (*c.merge) return run_merge(c);
    if (c.file.empty() || c.out.empty())
        throw ihi::error(ihi::errc::invalid_input, "ihi sweep: give SWEEP.toml and -o DIR (or: ihi sweep merge DIR...)");
    return run_shard(c);
}
