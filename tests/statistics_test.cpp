// Statistics of load series without holding them (series_statistics.hpp, statistics.hpp), the
// Welch spectrum (spectrum.hpp), the moving mean (ihi/signal.hpp) and the breaking-event
// statistics, on series whose answers are known by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ihi/error.hpp"
#include "ihi/signal.hpp"
#include "series_statistics.hpp"
#include "spectrum.hpp"
#include "statistics.hpp"

namespace {

const double pi = std::acos(-1.0);

// Rows of one column each, from a vector (visited as often as asked).
ihi::row_source rows_of(const std::vector<double>& v, std::size_t channels = 1) {
    return [&v, channels](const std::function<void(const double*)>& fn) {
        for (std::size_t i = 0; i + channels <= v.size(); i += channels) fn(&v[i]);
    };
}

// A deterministic pseudo-random sequence in [-1, 1) (64-bit LCG, Knuth's MMIX constants).
struct lcg {
    std::uint64_t x;
    double next() {
        x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(x >> 11) / 9007199254740992.0 * 2.0 - 1.0;
    }
};

TEST(Statistics, ExactQuantilesEqualNthElementBitForBit) {
    lcg g{42};
    for (std::size_t n : {1u, 2u, 7u, 100u, 1000u, 12345u}) {
        std::vector<double> v(n);
        for (std::size_t i = 0; i < n; ++i) {
            // Negatives, repeats and zeros mixed in, magnitudes over many binades.
            const double u = g.next();
            v[i] = i % 7 == 0 ? 0.0 : i % 5 == 0 ? 3.25 : u * std::pow(10.0, 6.0 * g.next());
        }
        for (double q : {0.05, 0.5, 0.95, 1.0}) {
            std::vector<double> w = v;
            const std::size_t rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n))) - 1;
            std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(rank), w.end());
            const std::vector<double> e = ihi::exact_quantiles(1, n, q, rows_of(v));
            EXPECT_EQ(e[0], w[rank]) << "n = " << n << ", q = " << q;
        }
    }
}

TEST(Statistics, StandardErrorOfTheMeanByBatchMeans) {
    // n = 40, 20 batches of 2: +1 for the first half, -1 for the second. Batch means: ten +1, ten
    // -1; their mean 0, their variance 20 / 19; the standard error sqrt(20 / 19) / sqrt(20) =
    // 1 / sqrt(19).
    std::vector<double> v(40, 1.0);
    std::fill(v.begin() + 20, v.end(), -1.0);
    ASSERT_EQ(ihi::load_stats_batches, 20);
    EXPECT_NEAR(ihi::window_statistics(1, v.size(), 1.0, rows_of(v)).stats[0].mean_se, 1.0 / std::sqrt(19.0), 1e-15);
    // A constant: 0. Fewer than 2 x 20 samples: NaN (no estimate).
    const std::vector<double> c(100, 3.5);
    EXPECT_EQ(ihi::window_statistics(1, c.size(), 1.0, rows_of(c)).stats[0].mean_se, 0.0);
    const std::vector<double> s(39, 1.0);
    EXPECT_TRUE(std::isnan(ihi::window_statistics(1, s.size(), 1.0, rows_of(s)).stats[0].mean_se));
    // Uncorrelated noise, uniform on [-1, 1) (variance 1/3), n = 20000: sigma / sqrt(n) = 0.00408.
    // The batch estimate has 19 degrees of freedom (relative scatter 1 / sqrt(38) = 16 %): within
    // 50 %. Correlated noise (each value held for 50 samples): sqrt(50) x larger, as the batch
    // means see and the naive sigma / sqrt(n) does not.
    lcg g{7};
    std::vector<double> w(20000), held(20000);
    for (double& x : w) x = g.next();
    for (std::size_t i = 0; i < held.size(); ++i) held[i] = i % 50 == 0 ? g.next() : held[i - 1];
    const double naive = std::sqrt(1.0 / 3.0 / 20000.0);
    EXPECT_NEAR(ihi::window_statistics(1, w.size(), 1.0, rows_of(w)).stats[0].mean_se / naive, 1.0, 0.5);
    EXPECT_NEAR(ihi::window_statistics(1, held.size(), 1.0, rows_of(held)).stats[0].mean_se / (naive * std::sqrt(50.0)),
                1.0, 0.5);
}

TEST(Statistics, MeanStdP95OfAKnownSeries) {
    // 1, 2, ..., 10: mean 5.5; population variance (n^2 - 1) / 12 = 99 / 12 = 8.25; nearest-rank
    // p95: rank ceil(0.95 * 10) = 10, the largest value, 10; min 1, max 10.
    std::vector<double> v;
    for (int i = 1; i <= 10; ++i) v.push_back(i);
    const auto s = ihi::window_statistics(1, v.size(), 1.0, rows_of(v));
    EXPECT_DOUBLE_EQ(s.stats[0].mean, 5.5);
    EXPECT_DOUBLE_EQ(s.stats[0].std, std::sqrt(8.25));
    EXPECT_EQ(s.stats[0].p95, 10.0);
    EXPECT_EQ(s.stats[0].min, 1.0);
    EXPECT_EQ(s.stats[0].max, 10.0);
    // The same numbers as the in-memory reference, bit for bit.
    const ihi::load_stats ref = ihi::compute_stats(v);
    EXPECT_EQ(s.stats[0].mean, ref.mean);
    EXPECT_EQ(s.stats[0].std, ref.std);
    EXPECT_EQ(s.stats[0].p95, ref.p95);
}

TEST(Statistics, SineStatisticsAndSpectrum) {
    // x = m + A sin(2 pi f t), A = 2, f = 3.7 Hz, m = -50, fs = 100 Hz, 20000 samples (740 periods):
    // mean m (to the part period at the end: |error| <= A / (pi f T) = 2 / (pi 3.7 200) = 8.6e-4),
    // std A / sqrt(2) = 1.41421 (relative error of the same order), max -> m + A, p95 of a sine:
    // m + A sin(pi/2 - ... ) = m + A cos(0.05 pi) = m + 1.97538 (the 95 % point of the arcsine law
    // is sin(pi (0.95 - 0.5)) = sin(0.45 pi) = 0.98769), two channels at once, the second 3 x.
    const double A = 2.0, f = 3.7, m = -50.0, fs = 100.0;
    const std::size_t n = 20000;
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = A * std::sin(2.0 * pi * f * static_cast<double>(i) / fs);
        v.push_back(m + x);
        v.push_back(3.0 * x);
    }
    const auto s = ihi::window_statistics(2, n, fs, rows_of(v, 2));
    EXPECT_NEAR(s.stats[0].mean, m, 1e-3);
    EXPECT_NEAR(s.stats[0].std, A / std::sqrt(2.0), 1e-3);
    EXPECT_NEAR(s.stats[0].max, m + A, 1e-3);
    EXPECT_NEAR(s.stats[0].p95, m + A * std::sin(0.45 * pi), 5e-3);
    EXPECT_NEAR(s.stats[1].std, 3.0 * A / std::sqrt(2.0), 3e-3);
    // Segment: largest power of two <= 20000 / 8 = 2500 -> 2048 samples, 20.48 s, bins 100/2048 =
    // 0.0488 Hz; the peak is within one bin of f.
    ASSERT_TRUE(s.psd);
    EXPECT_EQ(s.spectrum.segment_samples, 2048u);
    EXPECT_EQ(s.spectrum.segments, (n - 2048) / 1024 + 1);
    EXPECT_NEAR(s.stats[0].dominant_frequency, f, s.spectrum.resolution);
    EXPECT_NEAR(s.stats[1].dominant_frequency, f, s.spectrum.resolution);
    // Parseval: sum of the one-sided density times the bin width = the variance, A^2 / 2 = 2. The
    // Hann window weights the samples of each segment, which for a sine of many periods changes
    // the mean square by less than 0.1 %; stated tolerance 0.5 %.
    for (std::size_t c = 0; c < 2; ++c) {
        double power = 0.0;
        for (std::size_t k = 0; k < s.psd->bins(); ++k) power += s.psd->density(c, k) * s.psd->resolution();
        const double var = s.stats[c].std * s.stats[c].std;
        EXPECT_NEAR(power / var, 1.0, 5e-3) << "channel " << c;
    }
}

TEST(Statistics, WelchIntegralOfNoiseEqualsItsVariance) {
    // White noise (uniform on [-1, 1), variance 1/3) plus a 10 Hz sine of amplitude 0.5: Welch's
    // integral equals the series' variance to the estimator's scatter (about 1 / sqrt(segments x
    // segment / 2): 1 %), stated tolerance 3 %; the peak is at 10 Hz.
    lcg g{7};
    const double fs = 50.0;
    const std::size_t n = 30000;
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i)
        v.push_back(g.next() + 0.5 * std::sin(2.0 * pi * 10.0 * static_cast<double>(i) / fs));
    const auto s = ihi::window_statistics(1, n, fs, rows_of(v));
    ASSERT_TRUE(s.psd);
    double power = 0.0;
    for (std::size_t k = 0; k < s.psd->bins(); ++k) power += s.psd->density(0, k) * s.psd->resolution();
    EXPECT_NEAR(power / (s.stats[0].std * s.stats[0].std), 1.0, 0.03);
    EXPECT_NEAR(s.stats[0].dominant_frequency, 10.0, s.spectrum.resolution);
}

TEST(Statistics, ConstantLoadHasNoDominantFrequency) {
    const std::vector<double> v(1000, -87.4);
    const auto s = ihi::window_statistics(1, v.size(), 100.0, rows_of(v));
    // The mean of 1000 equal values is not exact in doubles: std ~ 1e-12, below 1e-9 x 87.4.
    EXPECT_LT(s.stats[0].std, 1e-9 * 87.4);
    EXPECT_TRUE(std::isnan(s.stats[0].dominant_frequency));
}

TEST(Statistics, SegmentLengthRule) {
    EXPECT_EQ(ihi::welch_segment_length(7), 0u);
    EXPECT_EQ(ihi::welch_segment_length(8), 8u);       // at most the series
    EXPECT_EQ(ihi::welch_segment_length(100), 16u);    // 100 / 8 = 12 -> 8, raised to the minimum 16
    EXPECT_EQ(ihi::welch_segment_length(4000), 256u);  // 500 -> 256
    EXPECT_EQ(ihi::welch_segment_length(10000000), 4096u);
}

TEST(Statistics, FftOfACosineIsTwoLines) {
    // cos(2 pi 3 n / 16): X_3 = X_13 = 16 / 2 = 8, every other bin 0.
    std::vector<std::complex<double>> x(16);
    for (std::size_t i = 0; i < 16; ++i) x[i] = std::cos(2.0 * pi * 3.0 * static_cast<double>(i) / 16.0);
    ihi::fft(x);
    for (std::size_t k = 0; k < 16; ++k) EXPECT_NEAR(std::abs(x[k]), (k == 3 || k == 13) ? 8.0 : 0.0, 1e-12) << k;
}

TEST(Statistics, MovingMeanOfAStep) {
    // Window 4, a step from 0 to 1 at sample 3: the trailing mean after sample k is (number of ones
    // among the last 4) / 4 once 4 samples are in, the mean of those there are before that.
    ihi::moving_mean mm(4);
    const double in[] = {0, 0, 0, 1, 1, 1, 1, 1};
    const double want[] = {0, 0, 0, 0.25, 0.5, 0.75, 1.0, 1.0};
    for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(mm.push(in[k]), want[k]) << k;
    // Before the window is full: 1, then (1 + 3) / 2 = 2.
    ihi::moving_mean early(10);
    EXPECT_DOUBLE_EQ(early.push(1.0), 1.0);
    EXPECT_DOUBLE_EQ(early.push(3.0), 2.0);
    EXPECT_THROW(ihi::moving_mean{0}, ihi::error);
}

TEST(Statistics, LoadSmootherWindowAndRawWhenOff) {
    // smoothing_s = 0.05 s at dt = 0.01 s: 5 steps. A step of X_total from 0 to 10 N at step 2:
    // after steps 2, 3, ..., 6: 10 * (1, 2, 3, 4, 5) / 5 ... but only 3, 4 samples are in at steps 2, 3.
    ihi::load_smoother sm(0.05, 0.01);
    EXPECT_EQ(sm.window_steps(), 5u);
    ihi::force_breakdown f;
    const double want[] = {0.0, 0.0, 10.0 / 3.0, 20.0 / 4.0, 30.0 / 5.0, 40.0 / 5.0, 50.0 / 5.0, 10.0};
    for (int k = 0; k < 8; ++k) {
        f.total.X = k >= 2 ? 10.0 : 0.0;
        EXPECT_DOUBLE_EQ(sm.push(f).total.X, want[k]) << k;
    }
    ihi::load_smoother off(0.0, 0.01);
    f.total.Y = 123.0;
    EXPECT_EQ(off.push(f).total.Y, 123.0);
    EXPECT_FALSE(off.enabled());
    EXPECT_THROW((ihi::load_smoother{-1.0, 0.01}), ihi::error);
    EXPECT_THROW((ihi::load_smoother{std::nan(""), 0.01}), ihi::error);
}

TEST(Statistics, BreakingEventsOnAHandMadeList) {
    // Three bending events (R 0.2, 0.3, 0.4 m; theta 60, 90, 120 deg) and one shear event (R 0.1 m,
    // theta 30 deg) in a 2 s window: 4 events, 2 per second; mean R (0.2+0.3+0.4+0.1)/4 = 0.25 m;
    // bending: 3 events, 1.5 /s, mean R 0.3 m, mean theta 90 deg; shear: 1, 0.5 /s; crushing none.
    ihi::event_accumulator acc;
    auto ev = [](double R, double deg, ihi::failure_mode m) {
        ihi::breaking_event e;
        e.radius = R;
        e.angle = deg * pi / 180.0;
        e.force = 100.0 * R;
        e.contact_length = 0.1;
        e.mode = m;
        return e;
    };
    acc.add(ev(0.2, 60, ihi::failure_mode::bending));
    acc.add(ev(0.3, 90, ihi::failure_mode::bending));
    acc.add(ev(0.4, 120, ihi::failure_mode::bending));
    acc.add(ev(0.1, 30, ihi::failure_mode::shear));
    const ihi::breaking_event_stats r = acc.result(2.0);
    EXPECT_EQ(r.all.count, 4);
    EXPECT_DOUBLE_EQ(r.all.rate, 2.0);
    EXPECT_DOUBLE_EQ(r.all.mean_radius, 0.25);
    EXPECT_DOUBLE_EQ(r.all.mean_angle, 75.0 * pi / 180.0);
    EXPECT_DOUBLE_EQ(r.all.mean_force, 25.0);
    EXPECT_EQ(r.bending.count, 3);
    EXPECT_DOUBLE_EQ(r.bending.rate, 1.5);
    EXPECT_DOUBLE_EQ(r.bending.mean_radius, 0.3);
    EXPECT_DOUBLE_EQ(r.bending.mean_angle, 90.0 * pi / 180.0);
    EXPECT_EQ(r.shear.count, 1);
    EXPECT_DOUBLE_EQ(r.shear.rate, 0.5);
    EXPECT_EQ(r.crushing.count, 0);
    EXPECT_EQ(r.crushing.mean_radius, 0.0);
}

}  // namespace
