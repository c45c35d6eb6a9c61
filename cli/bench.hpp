#pragma once
#include <string>
#include <utility>
#include <vector>
/// What `ihi bench` measures: the four paths, the segment sweep, or both.
enum class bench_part { all, paths, sweep };
/// `ihi bench`: prints the step-cost tables and writes them as JSON (if json_path is not empty).
/// `sets`: (dotted key, TOML value) pairs as cli::parse_sets gives them, `options.KEY` only,
/// applied to the model options of every path and sweep point (the sweep then sets
/// segments_per_side per point). Any other key, or a bad option, throws ihi::error naming it.
int run_bench(const std::string& hull_path, bool quick, const std::string& json_path, bench_part part = bench_part::all,
              const std::vector<std::pair<std::string, std::string>>& sets = {});
