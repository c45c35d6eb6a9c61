#pragma once
// Shared helpers for the tests: paths, each test's own folder for its files, small scenarios
// built in code.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <system_error>
#include <type_traits>
#include <vector>

#include "ihi/ihi.hpp"

namespace ihi::test {

inline std::string source_path(const std::string& rel) { return std::string(IHI_SOURCE_DIR) + "/" + rel; }

/// The folders test_dir() made for the running test (absolute paths), guarded by their mutex.
struct test_dir_registry {
    std::mutex mutex;
    std::vector<std::filesystem::path> made;
};
inline test_dir_registry& test_dirs_made() {
    static test_dir_registry r;
    return r;
}

/// The running test's own folder, made on the first call in the test (emptied then, in case an
/// earlier process of the same id left it): temp_directory_path() / "ihi-SUITE.NAME-PID", the test's
/// name with every character but [A-Za-z0-9_.-] replaced by '_' (a parameterised test's '/'), or
/// its subfolder `sub` (made too). Two tests, or two runs of a test, never share a file: ctest runs
/// each test as a process of its own, with one TMPDIR for all tests of an executable. The listener
/// of warning_listener.cpp removes the folder when the test ends without a failure (end_test_dirs);
/// a failed test's files are kept.
inline std::filesystem::path test_dir(const std::string& sub = "") {
    namespace fs = std::filesystem;
    const testing::TestInfo* info = testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "outside_a_test";
    for (char& c : name) {
        const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                          c == '.' || c == '-';
        if (!keep) c = '_';
    }
    const fs::path root = fs::temp_directory_path() / ("ihi-" + name + "-" + std::to_string(::getpid()));
    {
        test_dir_registry& r = test_dirs_made();
        const std::lock_guard<std::mutex> lock(r.mutex);
        const fs::path abs = fs::absolute(root);
        if (info && std::find(r.made.begin(), r.made.end(), abs) == r.made.end()) {
            fs::remove_all(abs);
            r.made.push_back(abs);
        }
        fs::create_directories(abs);
    }
    if (sub.empty()) return root;
    const fs::path d = root / sub;
    fs::create_directories(d);
    return d;
}

/// At the end of each test (warning_listener.cpp): removes the folders test_dir() made for it,
/// unless the test failed; then they are kept, and named on stdout.
inline void end_test_dirs(bool failed) {
    std::vector<std::filesystem::path> made;
    {
        test_dir_registry& r = test_dirs_made();
        const std::lock_guard<std::mutex> lock(r.mutex);
        made.swap(r.made);
    }
    for (const std::filesystem::path& d : made) {
        if (failed) {
            std::printf("note: the failed test's files are kept in %s\n", d.string().c_str());
            std::fflush(stdout);
        } else {
            std::error_code ec;
            std::filesystem::remove_all(d, ec);
        }
    }
}

/// Writes `content` to the file `name` in the test's own folder (test_dir()); returns its path.
inline std::string write_temp(const std::string& name, const std::string& content) {
    const std::filesystem::path p = test_dir() / name;
    std::ofstream(p) << content;
    return p.string();
}

/// The message of the ihi::error that `f` throws, or "(no error)".
inline std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const error& e) {
        return e.what();
    }
    return "(no error)";
}

/// The Terry Fox model in the default ice, straight ahead at `speed`, built in code.
inline scenario straight_scenario(double speed = 0.3, double duration = 40.0, double steady_from = 20.0) {
    scenario s;
    s.name = "test_straight";
    s.model.hull = load_hull(source_path("hulls/terry_fox_model.toml"));
    s.model.dt = 0.01;
    s.manoeuvre = make_straight(speed);
    s.duration = duration;
    s.output.steady_from = steady_from;
    return s;
}

/// Where two byte sequences first differ, for the message of a determinism check: "" when equal,
/// else "first difference at byte K of N / M" and, for text, the line number and both lines there.
template <class Bytes>
std::string first_difference(const Bytes& a, const Bytes& b) {
    const std::size_t n = std::min(a.size(), b.size());
    std::size_t k = 0;
    while (k < n && a[k] == b[k]) ++k;
    if (k == n && a.size() == b.size()) return {};
    std::string out = "first difference at byte " + std::to_string(k) + " of " + std::to_string(a.size()) + " / " +
                      std::to_string(b.size());
    if constexpr (std::is_same_v<Bytes, std::string>) {
        const std::size_t line =
            1 + static_cast<std::size_t>(std::count(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(k), '\n'));
        auto line_at = [k](const std::string& s) {
            const std::size_t from =
                k == 0 ? 0 : (s.rfind('\n', k - 1) == std::string::npos ? 0 : s.rfind('\n', k - 1) + 1);
            const std::size_t to = s.find('\n', from);
            return s.substr(from, std::min<std::size_t>(to == std::string::npos ? s.size() - from : to - from, 200));
        };
        out += " (line " + std::to_string(line) + ")\n  a: " + line_at(a) + "\n  b: " + line_at(b);
    }
    return out;
}

}  // namespace ihi::test
