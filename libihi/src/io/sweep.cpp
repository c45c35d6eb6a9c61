// Parameter sweeps (docs/sweeps.md): sweep files, the cases of a grid or of Monte-Carlo samples,
// the summary columns of a sweep table, and the case pool (run_case_pool, run_sweep).
#include "ihi/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/random.hpp"
#include "io/toml_reader.hpp"

namespace fs = std::filesystem;

namespace ihi {

std::string toml_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{}", v);  // shortest round-trip text
}

std::string toml_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (u < 0x20 || u == 0x7f) {
            out += fmt::format("\\u{:04X}", u);
        } else {
            out += c;
        }
    }
    return out + "\"";
}

std::vector<std::pair<std::string, std::string>> sweep_case::overrides() const {
    std::vector<std::pair<std::string, std::string>> out;
    out.reserve(values.size());
    for (const auto& v : values) out.emplace_back(v.key, v.toml);
    return out;
}

namespace {

// Each case draws from its own splitmix64 stream (ihi/random.hpp), the same on every machine and in every shard.
using splitmix64 = random::splitmix64_stream;

std::string cell_text(const std::string& toml_text) {
    // A string's cell is its content; anything else is its TOML text.
    if (toml_text.size() >= 2 && toml_text.front() == '"') {
        const toml::table t = toml::parse("v = " + toml_text);
        if (auto s = t["v"].value<std::string>()) return *s;
    }
    return toml_text;
}

void check_key(const std::string& key, const std::string& where) {
    if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
        throw error(errc::invalid_input, fmt::format("{}: '{}' is not a dotted scenario key (allowed: e.g. ice.thickness)", where, key));
}

std::string case_name(std::size_t i) { return fmt::format("case_{:05d}", i); }

}  // namespace

std::vector<sweep_case> expand_sweep(const sweep_def& def) {
    const bool grid = !def.grid.empty(), random = !def.random.empty() || def.samples > 0;
    if (grid == random)
        throw error(errc::invalid_input, fmt::format("sweep of {}: give either a grid or samples (allowed: one of the two)", def.base));
    std::set<std::string> keys;
    std::vector<sweep_case> out;
    if (grid) {
        std::size_t n = 1;
        for (const auto& a : def.grid) {
            check_key(a.key, "grid");
            if (!keys.insert(a.key).second) throw error(errc::invalid_input, fmt::format("grid: {}: given twice", a.key));
            if (a.values.empty()) throw error(errc::invalid_input, fmt::format("grid: {}: no values (allowed: at least one)", a.key));
            if (n > 10000000 / a.values.size())
                throw error(errc::invalid_input, "grid: more than 10^7 cases (allowed: up to 10^7; split the sweep)");
            n *= a.values.size();
        }
        out.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            sweep_case& c = out[i];
            c.index = i;
            c.name = case_name(i);
            c.values.resize(def.grid.size());
            std::size_t rest = i;
            for (std::size_t k = def.grid.size(); k-- > 0;) {  // the last axis varies fastest
                const auto& a = def.grid[k];
                const std::string& v = a.values[rest % a.values.size()];
                rest /= a.values.size();
                c.values[k] = {a.key, v, cell_text(v)};
            }
        }
        return out;
    }
    if (def.samples <= 0 || def.samples > 10000000)
        throw error(errc::invalid_input, fmt::format("samples: {} (allowed: 1 .. 10^7)", def.samples));
    if (def.random.empty()) throw error(errc::invalid_input, "samples: no parameters to draw (allowed: at least one key with a distribution)");
    for (const auto& d : def.random) {
        check_key(d.key, "samples");
        if (!keys.insert(d.key).second) throw error(errc::invalid_input, fmt::format("samples: {}: given twice", d.key));
        if (!std::isfinite(d.a) || !std::isfinite(d.b))
            throw error(errc::invalid_input, fmt::format("samples: {}: non-finite distribution parameters", d.key));
        if (d.type == sweep_distribution::kind::uniform && !(d.a < d.b))
            throw error(errc::invalid_input, fmt::format("samples: {}: uniform [{:g}, {:g}) is empty (allowed: low < high)", d.key, d.a, d.b));
        if (d.type == sweep_distribution::kind::normal && !(d.b >= 0.0))
            throw error(errc::invalid_input, fmt::format("samples: {}: normal standard deviation {:g} (allowed: >= 0)", d.key, d.b));
    }
    out.resize(static_cast<std::size_t>(def.samples));
    for (std::size_t i = 0; i < out.size(); ++i) {
        sweep_case& c = out[i];
        c.index = i;
        c.name = case_name(i);
        // Each case has its own stream: seeded from the sweep's seed and the case index only.
        splitmix64 seeder{def.seed};
        splitmix64 g{seeder.next() ^ (0xD1B54A32D192ED03ull * (static_cast<std::uint64_t>(i) + 1))};
        for (const auto& d : def.random) {
            double x;
            if (d.type == sweep_distribution::kind::uniform) {
                x = d.a + (d.b - d.a) * g.uniform();
            } else {  // Box-Muller, u1 in (0, 1]
                const double u1 = 1.0 - g.uniform(), u2 = g.uniform();
                x = d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
            }
            const std::string t = toml_number(x);
            c.values.push_back({d.key, t, t});
        }
    }
    return out;
}

namespace {

// TOML value text of a node of a sweep file's grid.
std::string node_text(const io::table_reader& r, const toml::node& n, const std::string& key) {
    if (auto s = n.value_exact<std::string>()) return toml_string(*s);
    if (auto b = n.value_exact<bool>()) return *b ? "true" : "false";
    if (auto i = n.value_exact<std::int64_t>()) return fmt::format("{}", *i);
    if (n.is_floating_point()) return toml_number(io::array_number(r, n, key));
    r.fail_node(n, key, "expected a number, a string or a boolean");
}

// Flattens nested tables into dotted keys: `ice.thickness = [...]` and `"ice.thickness" = [...]`
// are the same key. `leaf(table)` says whether a table is a value (a distribution) rather than a level.
void flatten(const toml::table& t, const std::string& prefix, const std::function<bool(const toml::table&)>& leaf,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
    for (const auto& [k, v] : t) {
        const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (v.is_table() && !leaf(*v.as_table()))
            flatten(*v.as_table(), key, leaf, out);
        else
            out.emplace_back(key, &v);
    }
}

}  // namespace

sweep_def load_sweep(const std::string& path) {
    const toml::table root = io::parse_toml_file(path);
    io::table_reader r(root, path, "");
    sweep_def def;
    def.path = path;
    const std::string base = r.string("base");
    const fs::path bp = fs::path(base).is_absolute() ? fs::path(base) : fs::path(path).parent_path() / base;
    if (!fs::exists(bp)) r.fail_node(*root.get("base"), "base", "file not found: " + bp.string());
    def.base = bp.lexically_normal().string();
    auto grid = r.optional_table("grid");
    auto samples = r.optional_table("samples");
    if (grid.has_value() == samples.has_value())
        r.fail(grid ? "samples" : "grid", "give exactly one of [grid] and [samples]");
    if (grid) {
        std::vector<std::pair<std::string, const toml::node*>> entries;
        flatten(grid->raw(), "", [](const toml::table&) { return false; }, entries);
        if (entries.empty()) r.fail("grid", "no parameters (allowed: dotted keys with arrays of values)");
        for (const auto& [key, node] : entries) {
            const toml::array* a = node->as_array();
            if (!a || a->empty()) grid->fail_node(*node, key, "expected a non-empty array of values");
            sweep_axis axis{
                key, {}, static_cast<int>(node->source().begin.line), static_cast<int>(node->source().begin.column)};
            for (const auto& v : *a) axis.values.push_back(node_text(*grid, v, key));
            def.grid.push_back(std::move(axis));
        }
    } else {
        def.samples = samples->integer("count", 1, 10000000);
        def.seed = static_cast<std::uint64_t>(samples->integer("seed", 0, 9007199254740991LL));
        std::vector<std::pair<std::string, const toml::node*>> entries;
        toml::table params = samples->raw();
        params.erase("count");
        params.erase("seed");
        auto is_distribution = [](const toml::table& t) { return t.contains("uniform") || t.contains("normal"); };
        flatten(params, "", is_distribution, entries);
        if (entries.empty()) samples->fail("count", "no parameters to draw (allowed: KEY = {uniform = [low, high]} or {normal = [mean, std]})");
        for (const auto& [key, node] : entries) {
            const toml::table* d = node->as_table();
            const toml::node* found = nullptr;
            sweep_distribution dist;
            dist.key = key;
            dist.line = static_cast<int>(node->source().begin.line);
            dist.column = static_cast<int>(node->source().begin.column);
            if (d && d->size() == 1 && d->contains("uniform")) {
                found = d->get("uniform");
                dist.type = sweep_distribution::kind::uniform;
            } else if (d && d->size() == 1 && d->contains("normal")) {
                found = d->get("normal");
                dist.type = sweep_distribution::kind::normal;
            }
            const toml::array* a = found ? found->as_array() : nullptr;
            if (!a || a->size() != 2)
                samples->fail_node(*node, key, "expected {uniform = [low, high]} or {normal = [mean, std]}");
            dist.a = io::array_number(*samples, *a->get(0), key);
            dist.b = io::array_number(*samples, *a->get(1), key);
            def.random.push_back(dist);
        }
        // The parameters were read from a copy: mark them used so that finish() sees them.
        for (const auto& [k, v] : samples->raw())
            if (k.str() != "count" && k.str() != "seed") samples->optional_table(std::string(k.str()));
    }
    r.finish();
    try {
        expand_sweep(def);
    } catch (const error& e) {
        throw error(errc::invalid_input, path + ": " + e.what());
    }
    return def;
}

namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

// The table part of a dotted key ("manoeuvre" of "manoeuvre.speed"; "" for a top-level key).
std::string parent_of(const std::string& key) {
    const std::size_t dot = key.rfind('.');
    return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

std::string read_bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw error(errc::io_error, path + ": cannot open file");
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::string fnv1a64(const std::string& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return fmt::format("{:016x}", h);
}

}  // namespace

void check_sweep_keys(const sweep_def& def, const sweep_case& first) {
    struct key_at {
        std::string key;
        int line, column;
    };
    std::vector<key_at> keys;
    const char* table = def.grid.empty() ? "samples" : "grid";
    for (const auto& a : def.grid) keys.push_back({a.key, a.line, a.column});
    for (const auto& d : def.random) keys.push_back({d.key, d.line, d.column});
    try {
        (void)load_scenario(def.base, first.overrides());
    } catch (const error& e) {
        if (e.code() != errc::invalid_input) return;  // not a key problem: the case itself will fail
        const std::string problem = e.problem(), what = e.what();
        const key_at* bad = nullptr;
        std::string why;
        // A key given twice in two forms names the base's form (manoeuvre.speed_kn for a swept
        // manoeuvre.speed): the swept key it belongs to is the one it extends, else one of its table.
        std::vector<const key_at*> order;
        for (const auto& k : keys)
            if (starts_with(e.key(), k.key + "_") || starts_with(k.key, e.key() + "_")) order.push_back(&k);
        for (const auto& k : keys)
            if (std::find(order.begin(), order.end(), &k) == order.end()) order.push_back(&k);
        for (const key_at* kp : order) {
            const key_at& k = *kp;
            const bool unknown =
                starts_with(problem, "unknown key") &&
                (e.key() == k.key || starts_with(k.key, e.key() + ".") || starts_with(e.key(), k.key + "."));
            const bool not_table = what.find(fmt::format("override key '{}'", k.key)) != std::string::npos &&
                                   what.find("is not a table") != std::string::npos;
            // A key the base gives in another form (speed and speed_kn, x_deg and x_rad): both are
            // in the key's own table, and the problem says so whatever the value.
            const bool twice = problem.find("given twice") != std::string::npos && !e.key().empty() &&
                               parent_of(e.key()) == parent_of(k.key);
            if (unknown || not_table || twice) {
                bad = &k;
                why = twice ? fmt::format("the base scenario {} already gives it in another form: {}", def.base, what)
                      : not_table ? fmt::format("not a key of the scenario: {}", what)
                                  : fmt::format("not a key of the scenario: {}", problem);
                break;
            }
        }
        if (!bad) return;
        error_site at;
        at.file = def.path;
        at.line = bad->line;
        at.column = bad->column;
        at.key = std::string(table) + "." + bad->key;
        at.problem = why;
        const std::string where = def.path.empty() ? std::string("sweep")
                                  : bad->line > 0  ? fmt::format("{}:{}:{}", def.path, bad->line, bad->column)
                                                   : def.path;
        throw error(errc::invalid_input, fmt::format("{}: {}: {}", where, at.key, why), at);
    }
}

std::vector<sweep_input> sweep_inputs(const sweep_def& def, const sweep_case& first) {
    std::vector<sweep_input> out;
    std::set<std::string> seen;
    auto add = [&](const std::string& p) {
        const std::string abs = fs::absolute(p).lexically_normal().string();
        if (!seen.insert(abs).second) return;
        out.push_back({abs, fnv1a64(read_bytes(p))});
    };
    // The sweep file itself is not an input here: its keys are in the table's header and each case's
    // values in its row, both checked case by case on resume.
    add(def.base);
    // The files the base names (with the first case's values: a swept file name counts as named).
    std::vector<std::string> named;
    try {
        named = load_scenario(def.base, first.overrides()).input_files;
    } catch (const error&) {
        try {
            named = load_scenario(def.base).input_files;  // the case fails on its own; the base's files still count
        } catch (const error&) {
            // the base does not load: every case fails with that error, and the base's bytes are covered
        }
    }
    for (const auto& f : named) add(f);
    // A swept file name (e.g. ship.hull = ["a.toml", "b.toml"]): every value that names a file
    // beside the base counts, not only the first case's.
    const fs::path base_dir = fs::path(def.base).parent_path();
    for (const auto& a : def.grid)
        for (const auto& v : a.values) {
            if (v.size() < 2 || v.front() != '"') continue;
            const fs::path p = fs::path(cell_text(v)).is_absolute() ? fs::path(cell_text(v)) : base_dir / cell_text(v);
            std::error_code ec;
            if (fs::is_regular_file(p, ec)) add(p.string());
        }
    return out;
}

std::vector<std::pair<std::string, double>> summary_columns(const run_result& r) {
    std::vector<std::pair<std::string, double>> out;
    const std::pair<const char*, const force_stats*> modules[] = {
        {"total", &r.total}, {"breaking", &r.breaking}, {"clearing", &r.clearing}, {"buoyancy", &r.buoyancy}};
    for (const auto& [name, f] : modules) {
        const std::pair<const char*, const load_stats*> loads[] = {{"X", &f->X}, {"Y", &f->Y}, {"N", &f->N}};
        for (const auto& [load, st] : loads) {
            const char* unit = load[0] == 'N' ? "Nm" : "N";
            out.emplace_back(fmt::format("{}_{}_mean_{}", load, name, unit), st->mean);
            out.emplace_back(fmt::format("{}_{}_std_{}", load, name, unit), st->std);
            out.emplace_back(fmt::format("{}_{}_p5_{}", load, name, unit), st->p5);
            out.emplace_back(fmt::format("{}_{}_p95_{}", load, name, unit), st->p95);
        }
    }
    out.emplace_back("F_total_mean_N", r.resultant.magnitude.mean);
    out.emplace_back("F_total_std_N", r.resultant.magnitude.std);
    out.emplace_back("F_total_p95_N", r.resultant.magnitude.p95);
    out.emplace_back("F_dir_body_deg", r.resultant.dir_body_deg);
    out.emplace_back("F_dir_earth_deg", r.resultant.dir_earth_deg);
    // A width of 0 is no sample in the window (a channel is never 0 m wide): NaN, not 0.
    const double nan = std::nan("");
    out.emplace_back("channel_width_mean_m", r.channel_width_mean > 0.0 ? r.channel_width_mean : nan);
    out.emplace_back("channel_width_min_m", r.channel_width_mean > 0.0 ? r.channel_width_min : nan);
    out.emplace_back("channel_width_max_m", r.channel_width_mean > 0.0 ? r.channel_width_max : nan);
    out.emplace_back("steady_from_s", r.steady_from);
    out.emplace_back("duration_s", r.duration);
    out.emplace_back("steps", static_cast<double>(r.steps));
    out.emplace_back("channel_updates", static_cast<double>(r.channel_updates));
    return out;
}

std::vector<sweep_outcome> run_case_pool(std::size_t n, const std::function<run_result(std::size_t)>& run_case,
                                         int threads,
                                         const std::function<void(std::size_t, const sweep_outcome&)>& on_done,
                                         bool stop_at_first_failure) {
    std::vector<sweep_outcome> out(n);
    if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, n)));
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    auto worker = [&] {
        for (std::size_t i = next++; i < n && !stop; i = next++) {
            try {
                out[i].result = run_case(i);
            } catch (const std::exception& e) {
                out[i].error = e.what();
                if (out[i].error.empty()) out[i].error = "unknown error";
            } catch (...) {
                out[i].error = "unknown error";
            }
            out[i].ran = true;
            if (!out[i].ok() && stop_at_first_failure) stop = true;
            if (on_done) on_done(i, out[i]);
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    return out;
}

std::vector<sweep_outcome> run_sweep_outcomes(std::size_t n, const std::function<scenario(std::size_t)>& make,
                                              int threads,
                                              const std::function<void(std::size_t, const sweep_outcome&)>& on_done) {
    return run_case_pool(
        n, [&](std::size_t i) { return run_scenario(make(i)); }, threads, on_done, false);
}

std::vector<run_result> run_sweep(const std::vector<scenario>& scenarios, int threads) {
    // The first failure (in index order among the cases that ran) is rethrown as it was.
    std::vector<std::exception_ptr> errors(scenarios.size());
    const auto outcomes = run_case_pool(
        scenarios.size(),
        [&](std::size_t i) {
            try {
                return run_scenario(scenarios[i]);
            } catch (...) {
                errors[i] = std::current_exception();
                throw;
            }
        },
        threads, {}, true);
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);
    std::vector<run_result> out;
    out.reserve(outcomes.size());
    for (const auto& o : outcomes) out.push_back(o.result);
    return out;
}

}  // namespace ihi
