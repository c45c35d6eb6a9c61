// Measured-data files for `ihi validate`: format, units, tolerances and comparison arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ihi/error.hpp"
#include "ihi/validation.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace ihi;

namespace {
const std::vector<std::string> cases{"straight_v030", "turn_r10_v030", "drift_r10_v030_p20"};

std::string write(const std::string& name, const std::string& text) {
    return test::write_temp("ihi_measured_" + name + ".csv", text);
}

std::string error_of(const std::string& path) {
    try {
        load_measured(path, cases);
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_input);
        return e.what();
    }
    return "no error";
}

const char* head = "case_id,quantity,value,unit,uncertainty,source\n";
}  // namespace

TEST(Measured, ReadsConvertsAndAppliesDefaultTolerances) {
    const std::string p = write("ok", std::string(head) +
                                          "straight_v030,X,-0.1,kN,5,\"Lau 2007, table 3\"\n"
                                          "turn_r10_v030,N,-0.2,kN*m,,test 12\n"
                                          "turn_r10_v030,Y,,N,,empty rows of the template are skipped\n"
                                          "drift_r10_v030_p20,channel_width,1650,mm,20,photo\n");
    const auto m = load_measured(p, cases);
    ASSERT_EQ(m.size(), 3u);
    EXPECT_DOUBLE_EQ(m[0].value, -100.0);  // -0.1 kN
    EXPECT_DOUBLE_EQ(m[0].uncertainty, 5000.0);  // 5 kN: same unit as the value
    EXPECT_EQ(m[0].source, "Lau 2007, table 3");
    EXPECT_DOUBLE_EQ(m[0].tolerance, 0.15);  // resistance
    EXPECT_DOUBLE_EQ(m[1].value, -200.0);
    EXPECT_DOUBLE_EQ(m[1].tolerance, 0.25);  // yaw moment
    EXPECT_DOUBLE_EQ(m[2].value, 1.65);
    EXPECT_DOUBLE_EQ(m[2].uncertainty, 0.02);
    EXPECT_EQ(m[2].line, 5);
}

TEST(Measured, ComparisonArithmeticOnASyntheticFile) {
    // Measured X = -100 N, +-15 % -> allowed 15 N (+ uncertainty 2 N = 17 N).
    // Predicted -116 N: error -16 N, relative -0.16, inside (16 <= 17).
    // Predicted -118 N: error -18 N, outside. Row tolerance 10 %: allowed 10 + 2 = 12 N.
    const std::string p = write("cmp", "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n"
                                       "straight_v030,X,-100,N,2,synthetic,\n"
                                       "turn_r10_v030,N,-200,N*m,0,synthetic,10\n");
    const auto m = load_measured(p, cases);
    ASSERT_EQ(m.size(), 2u);
    const comparison a = compare(m[0], -116.0);
    EXPECT_DOUBLE_EQ(a.error, -16.0);
    EXPECT_DOUBLE_EQ(a.relative_error, -0.16);
    EXPECT_DOUBLE_EQ(a.allowed, 17.0);
    EXPECT_TRUE(a.inside);
    EXPECT_FALSE(compare(m[0], -118.0).inside);
    EXPECT_TRUE(compare(m[0], -83.0).inside);  // error +17 N: on the boundary, inside
    EXPECT_DOUBLE_EQ(m[1].tolerance, 0.10);
    const comparison b = compare(m[1], -225.0);  // |error| 25 > 20
    EXPECT_DOUBLE_EQ(b.allowed, 20.0);
    EXPECT_FALSE(b.inside);
    EXPECT_TRUE(compare(m[1], -181.0).inside);
}

TEST(Measured, PredictedValueReadsTheRunResult) {
    run_result r;
    r.total.X.mean = -1;
    r.total.Y.mean = -2;
    r.total.N.mean = -3;
    r.channel_width_mean = 0.85;
    EXPECT_EQ(predicted_value(r, "X"), -1);
    EXPECT_EQ(predicted_value(r, "Y"), -2);
    EXPECT_EQ(predicted_value(r, "N"), -3);
    EXPECT_EQ(predicted_value(r, "channel_width"), 0.85);
    EXPECT_THROW(predicted_value(r, "Z"), error);
}

TEST(Measured, BadFilesGiveOneClearLine) {
    struct bad {
        const char* name;
        std::string text;
        std::string expect;  // after "PATH:"
    };
    const std::vector<bad> table{
        {"unit", std::string(head) + "straight_v030,X,-100,N*m,,x\n",
         "2: unit: unit 'N*m' does not fit quantity X (allowed: N, kN, MN)"},
        {"unit_moment", std::string(head) + "turn_r10_v030,N,-100,N,,x\n",
         "2: unit: unit 'N' does not fit quantity N (allowed: N*m, N m, Nm, kN*m, kN m, kNm, MN*m, MNm)"},
        {"case", std::string(head) + "straight_v031,X,-100,N,,x\n",
         "2: case_id: unknown case 'straight_v031' (allowed: straight_v030, turn_r10_v030, drift_r10_v030_p20)"},
        {"quantity", std::string(head) + "straight_v030,R,-100,N,,x\n",
         "2: quantity: unknown quantity 'R' (allowed: X, Y, N, channel_width)"},
        {"number", std::string(head) + "straight_v030,X,-1OO,N,,x\n", "2: value: '-1OO' is not a finite number"},
        {"nan", std::string(head) + "straight_v030,X,nan,N,,x\n", "2: value: 'nan' is not a finite number"},
        {"negative_unc", std::string(head) + "straight_v030,X,-100,N,-1,x\n",
         "2: uncertainty: -1 is negative (allowed: >= 0, same unit as value)"},
        {"twice", std::string(head) + "straight_v030,X,-100,N,,x\nstraight_v030,X,-101,N,,y\n",
         "3: case_id: 'straight_v030' X is given twice"},
        {"fields", std::string(head) + "straight_v030,X,-100,N\n", "2: row: 4 fields, expected 6 (straight_v030,X,-100,N)"},
        {"header", "case,quantity,value,unit,uncertainty,source\n",
         "1: header: 'case,quantity,value,unit,uncertainty,source' (expected: "
         "case_id,quantity,value,unit,uncertainty,source[,tolerance_pct])"},
        {"tolerance", "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\nstraight_v030,X,-100,N,,x,0\n",
         "2: tolerance_pct: 0 is out of range (allowed: (0, 100])"},
    };
    for (const bad& b : table) {
        const std::string p = write(b.name, b.text);
        EXPECT_EQ(error_of(p), p + ":" + b.expect) << b.name;
    }
    EXPECT_EQ(error_of("/nonexistent/m.csv"), "/nonexistent/m.csv: cannot open the measured-data file: no such file");
}

TEST(Measured, TheTemplateListsEveryCaseOfTheMatrix) {
    std::vector<std::string> ids;
    for (const auto& e : fs::directory_iterator(test::source_path("validation/terry_fox")))
        if (e.path().extension() == ".toml") ids.push_back(e.path().stem().string());
    const std::string tpl = test::source_path("validation/terry_fox/measured_template.csv");
    EXPECT_TRUE(load_measured(tpl, ids).empty());  // loads: every id known, no values
    std::ifstream in(tpl);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const auto& id : ids)
        for (const char* q : {",X,", ",Y,", ",N,", ",channel_width,"})
            EXPECT_NE(text.find("\n" + id + q), std::string::npos) << id << q;
}
