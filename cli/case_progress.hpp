#pragma once
// Progress of a pool of cases (`ihi sweep`, `ihi validate`, `ihi calibrate`) on standard error:
// cases done / total, failures so far, elapsed and estimated remaining time. On a terminal one
// line is rewritten in place; piped (a log file, a cluster job), one line per case, flushed.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace ihi::cli {

class case_progress {
public:
    /// `who` starts every line ("ihi sweep"); `total` cases are expected. `enabled` false prints
    /// nothing (--quiet).
    case_progress(std::string who, std::size_t total, bool enabled = true, std::FILE* out = stderr);
    ~case_progress();
    case_progress(const case_progress&) = delete;
    case_progress& operator=(const case_progress&) = delete;

    /// One case ended (thread-safe). `detail` is appended to a piped line (e.g. "ok", the loads).
    void done(const std::string& name, bool ok, const std::string& detail = "");
    /// A full line that must not be overwritten (a failure's message): printed above the live line.
    void note(const std::string& line);
    /// Ends the live line on a terminal (also done by the destructor).
    void finish();

    std::size_t completed() const;
    std::size_t failed() const;

    /// "1:02:03" or "02:03" for a duration [s] (rounded down to the second).
    static std::string clock(double seconds);

private:
    std::string status_locked() const;
    std::string who_;
    std::size_t total_;
    bool enabled_, tty_;
    std::FILE* out_;
    std::chrono::steady_clock::time_point start_;
    mutable std::mutex mutex_;
    std::size_t done_ = 0, failed_ = 0;
    bool live_ = false;  // a rewritable line is on the terminal
};

}  // namespace ihi::cli
