#include "case_progress.hpp"

#include <unistd.h>

#include <fmt/format.h>

namespace ihi::cli {

case_progress::case_progress(std::string who, std::size_t total, bool enabled, std::FILE* out)
    : who_(std::move(who)),
      total_(total),
      enabled_(enabled),
      tty_(::isatty(::fileno(out)) != 0),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

case_progress::~case_progress() { finish(); }

std::string case_progress::clock(double seconds) {
    if (!(seconds >= 0.0)) seconds = 0.0;
    const long s = static_cast<long>(seconds);
    if (s >= 3600) return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
    return fmt::format("{:02d}:{:02d}", s / 60, s % 60);
}

std::string case_progress::status_locked() const {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string left = "--:--";
    if (done_ > 0 && done_ < total_)
        left = clock(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
    if (done_ >= total_) left = clock(0.0);
    return fmt::format("{}/{} done, {} failed, {} elapsed, ~{} left", done_, total_, failed_, clock(elapsed), left);
}

void case_progress::done(const std::string& name, bool ok, const std::string& detail) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (!ok) ++failed_;
    if (!enabled_) return;
    if (tty_) {
        fmt::print(out_, "\r\033[K{}: {}", who_, status_locked());
        live_ = true;
    } else {
        const std::string d = detail.empty() ? (ok ? "ok" : "failed") : detail;
        fmt::print(out_, "{}: [{}/{}] {} {} ({})\n", who_, done_, total_, name, d, status_locked());
    }
    std::fflush(out_);
}

void case_progress::note(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!enabled_) return;
    if (tty_ && live_) {
        fmt::print(out_, "\r\033[K{}\n{}: {}", line, who_, status_locked());
    } else {
        fmt::print(out_, "{}\n", line);
    }
    std::fflush(out_);
}

void case_progress::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (enabled_ && tty_ && live_) {
        fmt::print(out_, "\n");
        std::fflush(out_);
    }
    live_ = false;
}

std::size_t case_progress::completed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return done_;
}

std::size_t case_progress::failed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return failed_;
}

}  // namespace ihi::cli
