#pragma once
/// @file signal.hpp  Smoothing of load time series: the trailing moving mean of `[output] smoothing_s`
/// (docs/outputs.md; docs/architecture.md §5). Raw loads stay available beside the smoothed ones.
#include <cstddef>
#include <vector>

#include "ihi/forces.hpp"

namespace ihi {

/// Trailing moving mean over the last `window` samples, the current one included; before
/// `window` samples have arrived, the mean of those there are. The running sum is recomputed
/// from the stored samples once per `window` pushes, so rounding does not accumulate over long
/// runs (deterministic: the same samples give the same bits).
class moving_mean {
public:
    /// `window` >= 1 samples (throws ihi::error{errc::invalid_input} for 0).
    explicit moving_mean(std::size_t window = 1);
    /// Adds a sample and returns the mean of the last min(count, window) samples.
    double push(double x);
    double value() const noexcept { return value_; }
    std::size_t window() const noexcept { return buf_.size(); }
    std::size_t count() const noexcept { return count_; }

private:
    std::vector<double> buf_;
    std::size_t next_ = 0, count_ = 0, since_exact_ = 0;
    double sum_ = 0.0, value_ = 0.0;
};

/// X, Y, N of every module (breaking, clearing, buoyancy, total) smoothed by a trailing moving
/// mean over `window_s` seconds of steps of `dt`: window = max(1, round(window_s / dt)) steps;
/// `window_s` = 0 is off (the smoothed loads are the raw ones). The total is smoothed as a
/// series of its own (equal to the sum of the smoothed modules to rounding).
class load_smoother {
public:
    /// window_s >= 0 and finite, dt > 0 (throws ihi::error{errc::invalid_input} naming the value).
    load_smoother(double window_s, double dt);
    /// Adds one step's loads; returns the smoothed loads.
    const force_breakdown& push(const force_breakdown& raw);
    const force_breakdown& value() const noexcept { return value_; }
    /// Steps in the window (1 when off).
    std::size_t window_steps() const noexcept { return window_; }
    bool enabled() const noexcept { return enabled_; }

private:
    std::size_t window_ = 1;
    bool enabled_ = false;
    moving_mean m_[12];
    force_breakdown value_;
};

}  // namespace ihi
