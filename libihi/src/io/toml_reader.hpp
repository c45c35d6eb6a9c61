#pragma once
// Strict TOML reading: every key is checked (type, finiteness, range) and unknown keys are
// errors. Messages: `FILE:LINE:COL: KEY: problem (allowed: ...)`.
#include <toml++/toml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace ihi::io {

/// Parses a TOML file; throws ihi::error (io_error if unreadable, invalid_input on syntax).
toml::table parse_toml_file(const std::string& path);

/// `path: cannot open file` plus, for a relative path, what it was resolved against (the working
/// directory) — the message of every input file that cannot be opened.
std::string cannot_open(const std::string& path, const std::string& what = "cannot open file");

/// Throws ihi::error{invalid_input} with the position of `node` (or of the table if null).
[[noreturn]] void fail_at(const std::string& file, const toml::source_region& where,
                          const std::string& key, const std::string& problem);

struct range {
    double lo, hi;
    bool lo_open = false, hi_open = false;
    std::string text() const;
    bool contains(double v) const;
};

class table_reader {
public:
    table_reader(const toml::table& table, std::string file, std::string prefix);

    double number(const std::string& key, range r);
    std::optional<double> optional_number(const std::string& key, range r);
    double number_or(const std::string& key, range r, double fallback) {
        auto v = optional_number(key, r);
        return v ? *v : fallback;
    }
    /// A number given either as `<base>_deg` (converted) or `<base>_rad`; `r` is in degrees.
    std::optional<double> optional_angle(const std::string& base, range r_deg);
    long long integer(const std::string& key, long long lo, long long hi);
    std::optional<long long> optional_integer(const std::string& key, long long lo, long long hi);
    std::string string(const std::string& key);
    std::optional<std::string> optional_string(const std::string& key);
    /// A string from a fixed set of choices.
    std::optional<std::string> optional_choice(const std::string& key,
                                               const std::vector<std::string>& choices);
    std::optional<bool> optional_bool(const std::string& key);
    /// A sub-table; nullopt if absent.
    std::optional<table_reader> optional_table(const std::string& key);
    table_reader table(const std::string& key);
    const toml::array* optional_array(const std::string& key);
    /// Calls `fn` with a reader of each table of the array of tables `key` (prefix KEY[i],
    /// 1-based); an element that is not a table fails with `not_a_table`. Returns the count
    /// (0 if the key is absent).
    std::size_t for_each_table(const std::string& key, const std::function<void(table_reader&)>& fn,
                               const std::string& not_a_table = "expected a table");

    /// Errors for every key not read.
    void finish() const;

    const std::string& file() const { return file_; }
    std::string qualified(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
    const toml::table& raw() const { return *table_; }
    [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
    [[noreturn]] void fail_node(const toml::node& node, const std::string& key,
                                const std::string& problem) const;

private:
    const toml::node* get(const std::string& key);
    const toml::table* table_;
    std::string file_;
    std::string prefix_;
    std::set<std::string> used_;
};

/// The file named by string key `key` of `t`, relative to `base` (the directory of t's file) unless
/// absolute; fails at the key, saying what a relative path was resolved against, if it does not
/// exist. Returns the normalised path.
/// While an input_file_log lives, every path input_file() returns on this thread is appended
/// to it (load_scenario: scenario::input_files, the files a sweep's fingerprint covers).
std::string input_file(table_reader& t, const std::string& key, const std::string& base);

/// Records the files input_file() resolves on this thread during its lifetime (innermost log
/// only; logs nest).
class input_file_log {
public:
    input_file_log();
    ~input_file_log();
    input_file_log(const input_file_log&) = delete;
    input_file_log& operator=(const input_file_log&) = delete;
    std::vector<std::string> files;

private:
    input_file_log* outer_;
};

/// Reads a number from an array element (integer or float), checking finiteness.
double array_number(const table_reader& r, const toml::node& node, const std::string& key);

}  // namespace ihi::io
