#pragma once
#include <vector>

#include "ihi/run.hpp"

namespace ihi {
/// Mean, (population) standard deviation and 95th percentile (nearest rank) of `v`.
load_stats compute_stats(std::vector<double> v);
}  // namespace ihi
