// The table of model options (ihi/options.hpp): one description drives the scenario reader, the
// model's validation, the summary.json echo and the tables of docs/options.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "ihi/ihi.hpp"
#include "ihi/options.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

// A value inside the option's range that differs from `o`'s (to see it travel through a reader
// or an echo): the other choice or flag, the middle of a finite range, or a number near the
// default's.
double other_value(const ihi::option_info& d, const ihi::model_options& o) {
    const double v = d.get(o);
    switch (d.kind) {
        case ihi::option_kind::flag:
            return v != 0.0 ? 0.0 : 1.0;
        case ihi::option_kind::choice:
            return v + 1.0 <= d.hi ? v + 1.0 : 0.0;
        case ihi::option_kind::integer:
            return v + 1.0 <= d.hi ? v + 1.0 : v - 1.0;
        default:
            break;
    }
    const double lo = d.kind == ihi::option_kind::angle ? ihi::units::deg_to_rad(d.lo) : d.lo;
    const double hi = d.kind == ihi::option_kind::angle ? ihi::units::deg_to_rad(d.hi) : d.hi;
    // 0.37 of the way: no default sits there, and its decimal text is not short.
    return lo + 0.37 * (hi - lo);
}

// Equal in every option; angles to 4 ulp (degrees -> radians in the reader), all else exactly.
void expect_same_options(const ihi::model_options& a, const ihi::model_options& b) {
    for (const ihi::option_info& d : ihi::model_option_table()) {
        const double x = d.get(a), y = d.get(b);
        if (d.kind == ihi::option_kind::angle)
            EXPECT_NEAR(x, y, 4.0 * std::numeric_limits<double>::epsilon() * std::abs(x)) << d.key;
        else if (std::isnan(x))
            EXPECT_TRUE(std::isnan(y)) << d.key;
        else
            EXPECT_EQ(x, y) << d.key;
    }
}

}  // namespace

TEST(OptionsTable, KeysAreUniqueAndEveryDescriptorReadsAndWritesItsOwnMember) {
    std::set<std::string> keys;
    for (const ihi::option_info& d : ihi::model_option_table()) {
        EXPECT_TRUE(keys.insert(d.key).second) << "duplicate key " << d.key;
        EXPECT_FALSE(d.doc.empty()) << d.key;
        // Setting one option changes that option only.
        ihi::model_options o;
        const double v = other_value(d, o);
        d.set(o, v);
        EXPECT_EQ(d.get(o), v) << d.key;
        for (const ihi::option_info& e : ihi::model_option_table()) {
            if (&e == &d) continue;
            const double a = e.get(o), b = e.get(ihi::model_options{});
            EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << "setting " << d.key << " changed " << e.key;
        }
    }
    // A member added to model_options without a descriptor changes the size of the struct: add its
    // descriptor to libihi/src/options.cpp (and regenerate the table in docs/options.md), then this number.
    EXPECT_EQ(sizeof(ihi::model_options), 328u) << "model_options changed: is every member in the table of options?";
}

TEST(OptionsTable, DefaultsAreInsideTheirRanges) {
    ihi::model_options o;
    o.breaking_length_speed_coeff = -0.1;  // NaN by default: derived from the hull's scale by make_model()
    EXPECT_NO_THROW(ihi::check_model_options(o));
}

TEST(OptionsTable, AnEmbedderGetsTheFileRangesNanIncluded) {
    const ihi::model_def d = ihi::test::straight_scenario().model;
    auto expect_refused = [&](const char* what, auto&& change, const std::string& key) {
        ihi::model_def bad = d;
        change(bad.options);
        try {
            ihi::make_model(bad);
            ADD_FAILURE() << what << ": accepted";
        } catch (const ihi::error& e) {
            EXPECT_EQ(e.code(), ihi::errc::invalid_input) << what;
            EXPECT_EQ(e.key(), key) << what << ": " << e.what();
            EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
        }
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expect_refused(
        "NaN absorb tolerance", [&](ihi::model_options& o) { o.absorb_tolerance = nan; }, "options.absorb_tolerance");
    expect_refused(
        "NaN re-entry dilation", [&](ihi::model_options& o) { o.reentry_dilation = nan; }, "options.reentry_dilation");
    expect_refused(
        "negative factor", [](ihi::model_options& o) { o.breaking_factor = -1.0; }, "options.breaking_factor");
    expect_refused(
        "cusp angle of 0.5 deg (allowed from 1 deg, as in files)",
        [](ihi::model_options& o) { o.cusp_angle = ihi::units::deg_to_rad(0.5); }, "options.cusp_angle");
    expect_refused(
        "a cast enum", [](ihi::model_options& o) { o.turning_drag = static_cast<ihi::turning_drag_kind>(7); },
        "options.turning_drag");
    expect_refused(
        "max below min", [](ihi::model_options& o) { o.cusp_angle_max = 0.5 * o.cusp_angle_min; },
        "options.cusp_angle_max");
    expect_refused(
        "a tiny tile", [](ihi::model_options& o) { o.channel_tile = 0.01; }, "options.channel_tile");
}

TEST(OptionsTable, TheTomlTextReadsBackToTheSameOptionsForEveryOption) {
    // The defaults (breaking_length_speed_coeff stays derived: NaN in, NaN out).
    expect_same_options(ihi::read_options_text(ihi::options_toml(ihi::model_options{}), "defaults"),
                        ihi::model_options{});
    // Each option moved off its default, one at a time: through the writer and the reader.
    for (const ihi::option_info& d : ihi::model_option_table()) {
        ihi::model_options o;
        d.set(o, other_value(d, o));
        expect_same_options(ihi::read_options_text(ihi::options_toml(o), d.key), o);
    }
}

TEST(OptionsTable, TheDocsTablesAreTheGeneratedOnes) {
    std::ifstream in(fs::path(IHI_SOURCE_DIR) / "docs" / "options.md");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    const std::string begin = "<!-- options table: generated by `ihi options --markdown`; do not edit by hand -->\n";
    const std::string end = "<!-- end of the options table -->";
    const auto a = doc.find(begin), b = doc.find(end);
    ASSERT_NE(a, std::string::npos) << "docs/options.md has no generated options table";
    ASSERT_NE(b, std::string::npos);
    EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), ihi::options_markdown())
        << "docs/options.md's options table is stale: regenerate it with `build/cli/ihi options --markdown`";
}

TEST(OptionsTable, SummaryEchoIsAnOptionsTableThatReadsBackToTheRunsOptions) {
    ihi::scenario s = ihi::test::straight_scenario(0.3, 4.0, 2.0);
    s.model.options.cusp_sliding_angle = ihi::units::deg_to_rad(12.5);
    s.model.options.drag_coefficient = 0.8125;
    s.model.options.coverage = ihi::coverage_rule::full;
    const fs::path dir = ihi::test::test_dir() / "ihi_options_echo";
    ihi::run_scenario_to_directory(s, dir.string());
    std::ifstream js(dir / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(js);
    // The echo as the text of an [options] table, value for value.
    std::string toml = "[options]\n";
    for (const auto& [key, v] : j.at("options").items()) {
        ASSERT_NE(ihi::find_option(key), nullptr) << "summary.json options." << key << " is no option";
        toml += key + " = " + (v.is_string() ? "\"" + v.get<std::string>() + "\"" : v.dump()) + "\n";
    }
    const ihi::model_options back = ihi::read_options_text(toml, "summary.json");
    const auto m = ihi::make_model(s.model);
    expect_same_options(back, m->options());
    EXPECT_EQ(j.at("options").size(), ihi::model_option_table().size());
}
