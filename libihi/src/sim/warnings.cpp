// The warnings of the pipeline: their names and the process-wide tally (warning_tally.hpp).
#include "ihi/simulation.hpp"
#include "warning_tally.hpp"

#include <array>
#include <atomic>

namespace ihi {

const char* to_string(warning w) noexcept {
    switch (w) {
        case warning::crossings_truncated:
            return "crossings_truncated";
        case warning::exact_union_fallback:
            return "exact_union_fallback";
        case warning::penetration_capped:
            return "penetration_capped";
        case warning::turning_angle_floor:
            return "turning_angle_floor";
        case warning::bottom_slope_floor:
            return "bottom_slope_floor";
    }
    return "unknown";
}

namespace detail {
namespace {
std::atomic<std::int64_t> tally[warning_kinds];
}  // namespace
void tally_warning(warning w, std::int64_t n) noexcept {
    if (n > 0) tally[static_cast<int>(w)].fetch_add(n, std::memory_order_relaxed);
}
std::array<std::int64_t, warning_kinds> warning_tally() noexcept {
    std::array<std::int64_t, warning_kinds> out{};
    for (int i = 0; i < warning_kinds; ++i) out[static_cast<std::size_t>(i)] = tally[i].load(std::memory_order_relaxed);
    return out;
}
void reset_warning_tally() noexcept {
    for (auto& t : tally) t.store(0, std::memory_order_relaxed);
}
}  // namespace detail

}  // namespace ihi
