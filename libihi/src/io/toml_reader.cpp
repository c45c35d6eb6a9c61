#include "io/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/units.hpp"

namespace ihi::io {

std::string cannot_open(const std::string& path, const std::string& what) {
    namespace fs = std::filesystem;
    std::string msg = path + ": " + what;
    std::error_code ec;
    if (!fs::path(path).is_absolute()) {
        const fs::path cwd = fs::current_path(ec);
        if (!ec)
            msg += fmt::format(" (a relative path, resolved against the working directory {}: {})", cwd.string(),
                               (cwd / path).lexically_normal().string());
    }
    if (!fs::exists(path, ec)) msg += ": no such file";
    return msg;
}

namespace {
thread_local input_file_log* current_input_log = nullptr;
}  // namespace

input_file_log::input_file_log() : outer_(current_input_log) { current_input_log = this; }
input_file_log::~input_file_log() { current_input_log = outer_; }

std::string input_file(table_reader& t, const std::string& key, const std::string& base) {
    namespace fs = std::filesystem;
    const std::string file = t.string(key);
    const bool relative = !fs::path(file).is_absolute();
    const fs::path p = relative ? fs::path(base) / file : fs::path(file);
    if (!fs::exists(p)) {
        std::string why = "file not found: " + p.lexically_normal().string();
        if (relative) {
            std::error_code ec;
            const fs::path abs_base =
                fs::absolute(base.empty() ? fs::path(".") : fs::path(base), ec).lexically_normal();
            why += fmt::format(" (\"{}\" is relative to the directory of {}: {})", file, t.file(),
                               ec ? base : abs_base.string());
        }
        t.fail_node(*t.raw().get(key), key, why);
    }
    if (current_input_log) current_input_log->files.push_back(p.lexically_normal().string());
    return p.lexically_normal().string();
}

toml::table parse_toml_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw error(errc::io_error, cannot_open(path));
    std::stringstream ss;
    ss << in.rdbuf();
    try {
        return toml::parse(ss.str(), path);
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        error_site at;
        at.file = path;
        at.line = static_cast<int>(b.line);
        at.column = static_cast<int>(b.column);
        at.problem = fmt::format("syntax: {}", e.description());
        throw error(errc::invalid_input, fmt::format("{}:{}:{}: {}", path, b.line, b.column, at.problem), at);
    }
}

void fail_at(const std::string& file, const toml::source_region& where, const std::string& key,
             const std::string& problem) {
    // A value given as an override (a sweep case, a Python dict) has no line in the file: its
    // source path names the override instead.
    error_site at;
    at.file = file;
    at.key = key;
    at.problem = problem;
    if (where.path && *where.path != file)
        throw error(errc::invalid_input, fmt::format("{}: {}: {}", *where.path, key, problem), at);
    if (where.begin.line == 0)  // a node without a place (a table an override created)
        throw error(errc::invalid_input, fmt::format("{}: {}: {}", file, key, problem), at);
    at.line = static_cast<int>(where.begin.line);
    at.column = static_cast<int>(where.begin.column);
    throw error(errc::invalid_input,
                fmt::format("{}:{}:{}: {}: {}", file, where.begin.line, where.begin.column, key, problem), at);
}

std::string range::text() const {
    return fmt::format("{}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

bool range::contains(double v) const {
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
}

table_reader::table_reader(const toml::table& table, std::string file, std::string prefix)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)) {}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> d(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t prev = d[0];
        d[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cur = d[j];
            d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
            prev = cur;
        }
    }
    return d[b.size()];
}
}  // namespace

void table_reader::fail(const std::string& key, const std::string& problem) const {
    // A key given but misspelt is the usual cause of a missing key: name it.
    const toml::node* n = table_->get(key);
    if (n) fail_at(file_, n->source(), qualified(key), problem);
    std::string hint;
    for (const auto& [k, v] : *table_) {
        const std::string other(k.str());
        if (!used_.count(other) && edit_distance(other, key) <= 3) {
            hint = fmt::format("; found unknown key '{}' at line {}", other, k.source().begin.line);
            break;
        }
    }
    fail_at(file_, table_->source(), qualified(key), problem + hint);
}

void table_reader::fail_node(const toml::node& node, const std::string& key,
                             const std::string& problem) const {
    fail_at(file_, node.source(), qualified(key), problem);
}

const toml::node* table_reader::get(const std::string& key) {
    used_.insert(key);
    return table_->get(key);
}

static std::optional<double> as_double(const toml::node& n) {
    if (auto v = n.as_floating_point()) return v->get();
    if (auto v = n.as_integer()) return static_cast<double>(v->get());
    return std::nullopt;
}

std::optional<double> table_reader::optional_number(const std::string& key, range r) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto v = as_double(*n);
    if (!v) fail_node(*n, key, "expected a number (allowed: " + r.text() + ")");
    if (!std::isfinite(*v)) fail_node(*n, key, "not a finite number (allowed: " + r.text() + ")");
    if (!r.contains(*v))
        fail_node(*n, key, fmt::format("{:g} is out of range (allowed: {})", *v, r.text()));
    return v;
}

double table_reader::number(const std::string& key, range r) {
    auto v = optional_number(key, r);
    if (!v) fail(key, "missing required key (allowed: " + r.text() + ")");
    return *v;
}

std::optional<double> table_reader::optional_angle(const std::string& base, range r_deg) {
    auto deg = optional_number(base + "_deg", r_deg);
    range r_rad{units::deg_to_rad(r_deg.lo), units::deg_to_rad(r_deg.hi), r_deg.lo_open, r_deg.hi_open};
    auto rad = optional_number(base + "_rad", r_rad);
    if (deg && rad) fail(base + "_deg", "given twice (as _deg and _rad); keep one");
    if (deg) return units::deg_to_rad(*deg);
    return rad;
}

std::optional<long long> table_reader::optional_integer(const std::string& key, long long lo,
                                                        long long hi) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto v = n->as_integer();
    const std::string allowed = fmt::format("(allowed: integer in [{}, {}])", lo, hi);
    if (!v) fail_node(*n, key, "expected an integer " + allowed);
    if (v->get() < lo || v->get() > hi)
        fail_node(*n, key, fmt::format("{} is out of range {}", v->get(), allowed));
    return v->get();
}

long long table_reader::integer(const std::string& key, long long lo, long long hi) {
    auto v = optional_integer(key, lo, hi);
    if (!v) fail(key, fmt::format("missing required key (allowed: integer in [{}, {}])", lo, hi));
    return *v;
}

std::optional<std::string> table_reader::optional_string(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto v = n->as_string();
    if (!v) fail_node(*n, key, "expected a string");
    return v->get();
}

std::string table_reader::string(const std::string& key) {
    auto v = optional_string(key);
    if (!v) fail(key, "missing required key (allowed: a string)");
    return *v;
}

std::optional<std::string> table_reader::optional_choice(const std::string& key,
                                                         const std::vector<std::string>& choices) {
    const toml::node* n = table_->get(key);
    auto v = optional_string(key);
    if (!v) return std::nullopt;
    for (const auto& c : choices)
        if (*v == c) return v;
    std::string allowed;
    for (const auto& c : choices) allowed += (allowed.empty() ? "" : ", ") + c;
    fail_node(*n, key, "'" + *v + "' is not a valid choice (allowed: " + allowed + ")");
}

std::optional<bool> table_reader::optional_bool(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto v = n->as_boolean();
    if (!v) fail_node(*n, key, "expected true or false");
    return v->get();
}

std::optional<table_reader> table_reader::optional_table(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto t = n->as_table();
    if (!t) fail_node(*n, key, "expected a table");
    return table_reader(*t, file_, qualified(key));
}

table_reader table_reader::table(const std::string& key) {
    auto t = optional_table(key);
    if (!t) fail(key, "missing required table [" + qualified(key) + "]");
    return *t;
}

const toml::array* table_reader::optional_array(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    auto a = n->as_array();
    if (!a) fail_node(*n, key, "expected an array");
    return a;
}

std::size_t table_reader::for_each_table(const std::string& key, const std::function<void(table_reader&)>& fn,
                                         const std::string& not_a_table) {
    const toml::array* a = optional_array(key);
    if (!a) return 0;
    std::size_t i = 0;
    for (const toml::node& n : *a) {
        ++i;
        const toml::table* t = n.as_table();
        if (!t) fail_node(n, key, not_a_table);
        table_reader r(*t, file_, qualified(fmt::format("{}[{}]", key, i)));
        fn(r);
    }
    return i;
}

void table_reader::finish() const {
    // Every key this reader asked for is an allowed key; anything else is a typo or a stray.
    std::string allowed;
    for (const auto& k : used_) allowed += (allowed.empty() ? "" : ", ") + k;
    for (const auto& [k, v] : *table_) {
        const std::string key(k.str());
        // An override's key has no place in the file; its value names the override (fail_at).
        const toml::source_region& where = k.source().begin.line > 0 ? k.source() : v.source();
        if (!used_.count(key)) fail_at(file_, where, qualified(key), "unknown key (allowed: " + allowed + ")");
    }
}

double array_number(const table_reader& r, const toml::node& node, const std::string& key) {
    auto v = as_double(node);
    if (!v) r.fail_node(node, key, "expected a number");
    if (!std::isfinite(*v)) r.fail_node(node, key, "not a finite number");
    return *v;
}

}  // namespace ihi::io
