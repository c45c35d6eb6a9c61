#pragma once
#include <string>
/// `ihi bench`: prints the step-cost table and writes it as JSON (if json_path is not empty).
int run_bench(const std::string& hull_path, bool quick, const std::string& json_path);
