#include "series_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ihi {

series_statistics window_statistics(std::size_t channels, std::size_t n, double fs, const row_source& rows) {
    series_statistics out;
    out.stats.assign(channels, load_stats{});
    if (n == 0) return out;
    // Visits the first n rows only.
    auto first_n = [&](const std::function<void(const double*)>& fn) {
        std::size_t i = 0;
        rows([&](const double* row) {
            if (i++ < n) fn(row);
        });
    };
    std::vector<double> sum(channels, 0.0), ss(channels, 0.0), lo(channels, 0.0), hi(channels, 0.0);
    bool first = true;
    first_n([&](const double* row) {
        for (std::size_t c = 0; c < channels; ++c) {
            sum[c] += row[c];
            lo[c] = first ? row[c] : std::min(lo[c], row[c]);
            hi[c] = first ? row[c] : std::max(hi[c], row[c]);
        }
        first = false;
    });
    for (std::size_t c = 0; c < channels; ++c) out.stats[c].mean = sum[c] / static_cast<double>(n);
    const std::size_t seg = welch_segment_length(n);
    if (seg > 0) out.psd = std::make_unique<welch_psd>(channels, seg, fs);
    // Batch sums for the standard error of the mean (sample i in batch floor(i B / n)).
    const std::size_t B = load_stats_batches;
    const bool batched = n >= 2 * B;
    std::vector<double> bsum(batched ? channels * B : 0, 0.0);
    std::vector<std::size_t> bcount(batched ? B : 0, 0);
    std::size_t i = 0;
    first_n([&](const double* row) {
        for (std::size_t c = 0; c < channels; ++c) {
            const double d = row[c] - out.stats[c].mean;
            ss[c] += d * d;
        }
        if (batched) {
            const std::size_t b = i * B / n;
            ++bcount[b];
            for (std::size_t c = 0; c < channels; ++c) bsum[b * channels + c] += row[c];
        }
        ++i;
        if (out.psd) out.psd->push(row);
    });
    if (batched)
        for (std::size_t c = 0; c < channels; ++c) {
            double m = 0.0, v = 0.0;
            for (std::size_t b = 0; b < B; ++b) m += bsum[b * channels + c] / static_cast<double>(bcount[b]);
            m /= static_cast<double>(B);
            for (std::size_t b = 0; b < B; ++b) {
                const double d = bsum[b * channels + c] / static_cast<double>(bcount[b]) - m;
                v += d * d;
            }
            out.stats[c].mean_se = std::sqrt(v / static_cast<double>(B - 1) / static_cast<double>(B));
        }
    const std::vector<double> p95 = exact_quantiles(channels, n, 0.95, first_n);
    const std::vector<double> p5 = exact_quantiles(channels, n, 0.05, first_n);
    for (std::size_t c = 0; c < channels; ++c) {
        load_stats& s = out.stats[c];
        s.std = std::sqrt(ss[c] / static_cast<double>(n));
        s.p95 = p95[c];
        s.p5 = p5[c];
        s.min = lo[c];
        s.max = hi[c];
        // The sum's rounding may put the mean of a (nearly) constant load a few ulp outside its
        // range: the mean of values in [min, max] is in [min, max].
        s.mean = std::min(std::max(s.mean, lo[c]), hi[c]);
        const double scale = std::max(std::abs(lo[c]), std::abs(hi[c]));
        s.dominant_frequency =
            out.psd && s.std > 1e-9 * scale ? out.psd->dominant_frequency(c) : std::numeric_limits<double>::quiet_NaN();
    }
    if (out.psd) out.spectrum = {out.psd->segment(), out.psd->segments(), out.psd->resolution()};
    return out;
}

void event_accumulator::add(const breaking_event& e) {
    for (sums* s : {&all_, &by_mode_[std::min(static_cast<int>(e.mode), 4)]}) {
        ++s->n;
        s->radius += e.radius;
        s->angle += e.angle;
        s->force += e.force;
        s->length += e.contact_length;
    }
}

breaking_event_stats event_accumulator::result(double window_s) const {
    auto of = [&](const sums& s) {
        event_stats r;
        r.count = s.n;
        r.rate = window_s > 0.0 ? static_cast<double>(s.n) / window_s : 0.0;
        if (s.n > 0) {
            const double k = 1.0 / static_cast<double>(s.n);
            r.mean_radius = s.radius * k;
            r.mean_angle = s.angle * k;
            r.mean_force = s.force * k;
            r.mean_contact_length = s.length * k;
        }
        return r;
    };
    breaking_event_stats r;
    r.all = of(all_);
    r.crushing = of(by_mode_[static_cast<int>(failure_mode::crushing)]);
    r.bending = of(by_mode_[static_cast<int>(failure_mode::bending)]);
    r.shear = of(by_mode_[static_cast<int>(failure_mode::shear)]);
    r.sliding = of(by_mode_[static_cast<int>(failure_mode::sliding)]);
    return r;
}

}  // namespace ihi
