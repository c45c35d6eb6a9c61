// The run directory's statistics files (docs/architecture.md §5): psd.csv, the smoothed columns
// of timeseries.csv, the new summary.json blocks, the channel-width spacing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ihi/ihi.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
}

TEST(RunDirectory, SmoothedColumnsPsdAndSummaryBlocks) {
    ihi::scenario s = ihi::test::straight_scenario(0.3, 24.0, 20.0);
    s.output.smoothing_s = 0.05;  // 5 steps of 0.01 s
    s.output.width_spacing = 0.02;
    const fs::path dir = ihi::test::test_dir() / "ihi_run_directory_test";
    const ihi::run_result r = ihi::run_scenario_to_directory(s, dir.string());
    // timeseries.csv: the raw columns as before, the smoothed ones appended: each the mean of the
    // last 5 raw values (to the 9 digits of the file).
    const auto ts = read_csv(dir / "timeseries.csv");
    ASSERT_GT(ts.size(), 2000u);
    const auto& h = ts[0];
    EXPECT_EQ(h[16], "X_total_N");
    const std::size_t raw = column(h, "X_total_N"), sm = column(h, "X_total_smoothed_N");
    EXPECT_GT(sm, raw);
    for (std::size_t i : {1u, 3u, 5u, 1000u, 2400u}) {  // file row i = step i - 1
        double mean = 0.0;
        const std::size_t first = i >= 5 ? i - 4 : 1;
        for (std::size_t k = first; k <= i; ++k) mean += std::stod(ts[k][raw]);
        mean /= static_cast<double>(i - first + 1);
        EXPECT_NEAR(std::stod(ts[i][sm]), mean, 1e-8 * std::abs(mean) + 1e-12) << "row " << i;
    }
    // psd.csv: f = k / (segment dt); the window of 4 s = 400 samples gives a 32-sample segment
    // (400 / 8 = 50 -> 32), bins 0 ... 16 at 100 / 32 = 3.125 Hz.
    const auto psd = read_csv(dir / "psd.csv");
    EXPECT_EQ(psd[0][0], "f_Hz");
    EXPECT_EQ(psd[0].size(), 13u);
    EXPECT_EQ(psd.size(), 1u + 17u);
    EXPECT_EQ(r.spectrum.segment_samples, 32u);
    EXPECT_DOUBLE_EQ(std::stod(psd[2][0]), 3.125);
    // The loads are steady today: no dominant frequency; min <= mean <= max to the rounding of the
    // sum (the mean of 400 equal-to-12-digits values can fall an ulp-sized 1e-11 N outside).
    EXPECT_TRUE(std::isnan(r.total.X.dominant_frequency));
    EXPECT_LE(r.total.X.min, r.total.X.mean + 1e-9 * std::abs(r.total.X.mean));
    EXPECT_LE(r.total.X.mean, r.total.X.max + 1e-9 * std::abs(r.total.X.mean));
    std::ifstream js(dir / "summary.json");
    const std::string j((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
    for (const char* key : {"\"spectrum\"", "\"breaking_events\"", "\"dominant_frequency_Hz\"",
                            "\"smoothing_steps\": 5", "\"width_spacing_m\": 0.02"})
        EXPECT_NE(j.find(key), std::string::npos) << key;
    // channel_width.csv at 0.02 m spacing: over 7.2 m sailed, about 7.2 / 0.02 samples before
    // the last waterline length (the final 1.2 m not yet cut beside the hull).
    const auto w = read_csv(dir / "channel_width.csv");
    const double s_last = std::stod(w.back()[0]), s_first = std::stod(w[1][0]);
    EXPECT_NEAR((s_last - s_first) / static_cast<double>(w.size() - 2), 0.02, 0.002);
}

TEST(RunDirectory, BadSmoothingIsRefusedBeforeAnythingIsWritten) {
    ihi::scenario s = ihi::test::straight_scenario(0.3, 22.0, 20.0);
    s.output.smoothing_s = -1.0;
    const fs::path dir = ihi::test::test_dir() / "ihi_run_directory_bad";
    try {
        ihi::run_scenario_to_directory(s, dir.string());
        ADD_FAILURE() << "no error";
    } catch (const ihi::error& e) {
        EXPECT_EQ(e.code(), ihi::errc::invalid_input);
        EXPECT_NE(std::string(e.what()).find("output.smoothing_s"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir));
    for (const auto& e : fs::directory_iterator(dir.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".ihi_run_directory_bad.incomplete"), std::string::npos);
}

}  // namespace
