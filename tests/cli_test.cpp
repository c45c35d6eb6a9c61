// The ihi executable: exit codes, one-line errors, nothing left behind on failure.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {
struct result {
    int code;
    std::string output;
};
result run_shell(const std::string& cmd) {
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
// `prefix` goes before the executable (a `cd DIR && ` or environment settings).
result run(const std::string& args, const std::string& prefix = "") {
    return run_shell(prefix + std::string(IHI_CLI_PATH) + " " + args + " 2>&1");
}
// `env` (VAR=value, may be empty) and `args` run from the folder `cwd`.
result run_in(const fs::path& cwd, const std::string& env, const std::string& args) {
    return run_shell("cd '" + cwd.string() + "' && env " + env + " " + std::string(IHI_CLI_PATH) + " " + args +
                     " 2>&1");
}
}  // namespace

TEST(Cli, BadInputExitsTwoWithOneLineAndNoOutput) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path scen = dir / "bad.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[ice]\nthickness = -1.0\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 40\n"
                        << "[simulation]\ndt = 0.01\n";
    const fs::path out = dir / "out";
    const result r = run("run " + scen.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(r.output, "ihi: " + scen.string() + ":4:13: ice.thickness: -1 is out of range (allowed: (0, 5])\n");
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "bad.toml");
}

TEST(Cli, RunWritesTheOutputDirectory) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path scen = dir / "s.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 25\n[simulation]\ndt = 0.01\n"
                        << "[output]\nsteady_from = 20\n";
    const result r = run("run " + scen.string() + " -o " + (dir / "out").string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("total"), std::string::npos);
    EXPECT_NE(r.output.find("real-time factor"), std::string::npos);
    for (const char* f : {"timeseries.csv", "summary.json", "waterline_loads.csv", "channel.json", "channel.svg"})
        EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
}

TEST(Cli, MissingRelativeInputSaysWhatItWasResolvedAgainst) {
    // A relative path on the command line is looked up from the working directory, then in
    // $IHI_DATA_DIR, then in the installed data folder: the message names each folder tried.
    const fs::path dir = ihi::test::test_dir();
    fs::create_directories(dir / "data");
    const std::string cwd = fs::canonical(dir).string(), data = (dir / "data").string();
    for (const std::string args :
         {"hull check nope.toml", "dynamics estimate nope.toml -o x.toml", "run nope.toml -o out",
          "bench --quick --hull nope.toml", "fmu nope.toml -o x.fmu", "sweep nope.toml -o sw"}) {
        const result r = run_in(dir, "IHI_DATA_DIR=" + data, args);
        EXPECT_EQ(r.code, 2) << args << ": " << r.output;
        EXPECT_EQ(
            r.output.rfind("ihi: nope.toml: file not found (a relative path, resolved against the working directory " +
                               cwd + ", then $IHI_DATA_DIR " + data,
                           0),
            0u)
            << args << ": " << r.output;
    }
    // Found in $IHI_DATA_DIR: used from there.
    fs::create_directories(dir / "data" / "hulls");
    fs::copy_file(ihi::test::source_path("hulls/terry_fox_model.toml"), dir / "data" / "hulls" / "tf.toml");
    const result ok = run_in(dir, "IHI_DATA_DIR=" + data, "hull check hulls/tf.toml");
    EXPECT_EQ(ok.code, 0) << ok.output;
    EXPECT_FALSE(fs::exists(dir / "x.toml"));
}

TEST(Cli, HullGenerateAndCheck) {
    const fs::path out = ihi::test::test_dir() / "ihi_cli_hull.toml";
    const result g = run("hull generate " + ihi::test::source_path("hulls/terry_fox.params.toml") + " --scale-ratio 21.8 -o " + out.string());
    EXPECT_EQ(g.code, 0) << g.output;
    const result c = run("hull check " + out.string());
    EXPECT_EQ(c.code, 0) << c.output;
    EXPECT_NE(c.output.find("ok"), std::string::npos);
}

TEST(Cli, RefusesToReplaceWhatIsNotARunDirectory) {
    const fs::path dir = ihi::test::test_dir();
    fs::create_directories(dir / "precious");
    std::ofstream(dir / "precious" / "thesis.tex") << "keep me";
    std::ofstream(dir / "afile") << "keep me too";
    const fs::path scen = dir / "s.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 21\n[simulation]\ndt = 0.01\n"
                        << "[output]\nsteady_from = 20\n";
    for (const char* target : {"precious", "afile"}) {
        const result r = run("run " + scen.string() + " -o " + (dir / target).string());
        EXPECT_EQ(r.code, 1) << r.output;
        EXPECT_NE(r.output.find("refusing to replace it"), std::string::npos) << r.output;
    }
    EXPECT_TRUE(fs::exists(dir / "precious" / "thesis.tex"));
    EXPECT_TRUE(fs::is_regular_file(dir / "afile"));
    // An earlier run directory is replaced.
    EXPECT_EQ(run("run " + scen.string() + " -o " + (dir / "out").string()).code, 0);
    EXPECT_EQ(run("run " + scen.string() + " -o " + (dir / "out").string()).code, 0);
}

TEST(Cli, InterruptedRunLeavesNoOutput) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path scen = dir / "long.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 100000\n[simulation]\ndt = 0.01\n";
    for (const char* sig : {"INT", "TERM"}) {
        const fs::path out = dir / (std::string("out_") + sig);
        // Start the run, signal it after a second, collect its exit code.
        const std::string cmd = std::string(IHI_CLI_PATH) + " run " + scen.string() + " -o " + out.string() + " -q 2> " +
                                (dir / "err.txt").string() + " & pid=$!; sleep 1; kill -" + sig + " $pid; wait $pid; echo $? > " +
                                (dir / "code.txt").string();
        ASSERT_EQ(std::system(("bash -c '" + cmd + "'").c_str()), 0);
        std::ifstream code(dir / "code.txt"), err(dir / "err.txt");
        int c = -1;
        code >> c;
        std::string msg((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
        EXPECT_EQ(c, 130) << sig << ": " << msg;
        EXPECT_NE(msg.find("interrupted at t = "), std::string::npos) << msg;
        EXPECT_NE(msg.find("no output written"), std::string::npos) << msg;
        EXPECT_FALSE(fs::exists(out)) << sig;
        for (const auto& e : fs::directory_iterator(dir))
            EXPECT_EQ(e.path().filename().string().find(".out_"), std::string::npos) << "left behind: " << e.path();
    }
}

TEST(Cli, UnwritableDestinationIsAClearError) {
    const fs::path dir = ihi::test::test_dir();
    std::ofstream(dir / "a_file") << "x";
    const fs::path scen = dir / "s.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 21\n[simulation]\ndt = 0.01\n[output]\nsteady_from = 20\n";
    const result r = run("run " + scen.string() + " -o " + (dir / "a_file" / "out").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot create the output's parent directory"), std::string::npos) << r.output;
}

namespace {
// The reduced matrix of the default test run: a case for every figure, shortened windows.
const char* const reduced_cases =
    "straight_v010,straight_v030,straight_v060,straight_v030_35kpa,turn_r10_v030,turn_r50_v030,drift_r10_v030_m10,"
    "drift_r10_v030_p00,drift_r10_v030_p20,pure_sway_v060,pure_yaw_v060";

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

// --- SVG-level checks of the pictures (legend vs data, markers vs frame, degenerate axes) ---
namespace {
double svg_attr(const std::string& tag, const std::string& name) {
    const auto i = tag.find(" " + name + "=\"");
    if (i == std::string::npos) return NAN;
    return std::strtod(tag.c_str() + i + name.size() + 3, nullptr);
}
std::vector<std::string> svg_tags(const std::string& svg, const std::string& start) {
    std::vector<std::string> out;
    for (std::size_t i = svg.find(start); i != std::string::npos; i = svg.find(start, i + 1))
        out.push_back(svg.substr(i, svg.find('>', i) - i));
    return out;
}
std::vector<std::string> svg_texts(const std::string& svg, const std::string& anchor) {
    std::vector<std::string> out;
    const std::string open = "text-anchor=\"" + anchor + "\">";
    for (std::size_t i = svg.find(open); i != std::string::npos; i = svg.find(open, i + 1)) {
        const std::size_t b = i + open.size();
        out.push_back(svg.substr(b, svg.find('<', b) - b));
    }
    return out;
}
void check_report_svgs(const std::string& html) {
    int figures = 0;
    for (std::size_t i = html.find("<svg class=\"figure\""); i != std::string::npos;
         i = html.find("<svg class=\"figure\"", i + 1)) {
        const std::string svg = html.substr(i, html.find("</svg>", i) - i);
        const std::string id =
            svg.substr(svg.find("id=\"") + 4, svg.find('"', svg.find("id=\"") + 4) - svg.find("id=\"") - 4);
        ++figures;
        const auto frames = svg_tags(svg, "<rect class=\"frame\"");
        ASSERT_EQ(frames.size(), 1u) << id;
        const double fx = svg_attr(frames[0], "x"), fy = svg_attr(frames[0], "y"), fw = svg_attr(frames[0], "width"),
                     fh = svg_attr(frames[0], "height");
        // The legend box lies entirely outside the plot area (so it covers no data).
        for (const auto& lb : svg_tags(svg, "<rect class=\"legend-box\"")) {
            const double lx = svg_attr(lb, "x"), ly = svg_attr(lb, "y"), lw = svg_attr(lb, "width"),
                         lh = svg_attr(lb, "height");
            const bool apart = lx >= fx + fw || lx + lw <= fx || ly >= fy + fh || ly + lh <= fy;
            EXPECT_TRUE(apart) << id << ": legend box " << lb << " overlaps the plot frame " << frames[0];
        }
        // The legend covers no data element: the box of every polyline/polygon vertex, error bar and
        // marker of the data group (as drawn, before clipping) is disjoint from every legend box, and
        // every legend entry lies inside its legend box.
        const std::size_t d0 = svg.find("<g class=\"data\""), d1 = svg.find("</g>", d0);
        const std::string data = svg.substr(d0, d1 - d0);
        double bx0 = INFINITY, by0 = INFINITY, bx1 = -INFINITY, by1 = -INFINITY;
        auto add = [&](double x, double y, double r) {
            bx0 = std::min(bx0, x - r), bx1 = std::max(bx1, x + r), by0 = std::min(by0, y - r),
            by1 = std::max(by1, y + r);
        };
        for (const char* kind : {"<polyline", "<polygon"})
            for (const auto& pl : svg_tags(data, kind)) {
                const auto a = pl.find("points=\"") + 8;
                std::istringstream pts(pl.substr(a, pl.find('"', a) - a));
                double x, y;
                char comma;
                while (pts >> x >> comma >> y) add(x, y, 0.8);
            }
        for (const auto& l : svg_tags(data, "<line")) {
            add(svg_attr(l, "x1"), svg_attr(l, "y1"), 0.5);
            add(svg_attr(l, "x2"), svg_attr(l, "y2"), 0.5);
        }
        for (const auto& c : svg_tags(data, "<circle")) add(svg_attr(c, "cx"), svg_attr(c, "cy"), svg_attr(c, "r"));
        // Drawn data is clipped to the frame: what a reader sees is the intersection.
        bx0 = std::max(bx0, fx), by0 = std::max(by0, fy), bx1 = std::min(bx1, fx + fw), by1 = std::min(by1, fy + fh);
        // No axis padded far beyond its data: the drawn data spans at least 80 % of the frame's width
        // (a 0.02-0.6 m/s sweep on an axis from -0.2 to 0.8 spans 58 %).
        if (bx1 - bx0 > 20.0) {
            EXPECT_GE((bx1 - bx0) / fw, 0.8)
                << id << ": data spans [" << bx0 << ", " << bx1 << "] of the frame " << frames[0];
        }
        const std::size_t g0 = svg.find("<g class=\"legend\">"), g1 = svg.find("</g>", g0);
        const std::string legend = svg.substr(g0, g1 - g0);
        const auto boxes = svg_tags(legend, "<rect class=\"legend-box\"");
        if (bx0 <= bx1)
            for (const auto& lb : boxes) {
                const double lx = svg_attr(lb, "x"), ly = svg_attr(lb, "y"), lw = svg_attr(lb, "width"),
                             lh = svg_attr(lb, "height");
                EXPECT_TRUE(lx >= bx1 || lx + lw <= bx0 || ly >= by1 || ly + lh <= by0)
                    << id << ": legend box " << lb << " covers data drawn within [" << bx0 << ", " << bx1 << "] x ["
                    << by0 << ", " << by1 << "]";
            }
        const auto entries = svg_tags(legend, "<text");
        if (!entries.empty()) {
            ASSERT_EQ(boxes.size(), 1u) << id;
            const double lx = svg_attr(boxes[0], "x"), ly = svg_attr(boxes[0], "y"), lw = svg_attr(boxes[0], "width"),
                         lh = svg_attr(boxes[0], "height");
            for (const auto& t : entries) {
                const double tx = svg_attr(t, "x"), ty = svg_attr(t, "y");
                EXPECT_TRUE(tx >= lx && tx <= lx + lw && ty - 10 >= ly && ty <= ly + lh)
                    << id << ": legend entry " << t << " outside " << boxes[0];
            }
        }
        // Every data marker lies wholly inside the frame (none clipped).
        for (const auto& c : svg_tags(svg.substr(d0, d1 - d0), "<circle")) {
            const double cx = svg_attr(c, "cx"), cy = svg_attr(c, "cy"), r = svg_attr(c, "r");
            EXPECT_TRUE(cx - r >= fx && cx + r <= fx + fw && cy - r >= fy && cy + r <= fy + fh)
                << id << ": marker " << c << " clipped by " << frames[0];
        }
        // No degenerate axis: tick labels along each axis are distinct.
        for (const char* anchor : {"end", "middle"}) {
            std::vector<std::string> t = svg_texts(
                svg.substr(svg.find("<g class=\"labels\""),
                           svg.find("</g>", svg.find("<g class=\"labels\"")) - svg.find("<g class=\"labels\"")),
                anchor);
            std::sort(t.begin(), t.end());
            EXPECT_TRUE(std::adjacent_find(t.begin(), t.end()) == t.end()) << id << ": repeated tick label on an axis";
        }
    }
    EXPECT_GE(figures, 14);  // figures 1, 2, 2b, 3a-b, 4a-b, 5a-d, 6a-c (7 is a table)
}
}  // namespace

TEST(CliValidate, ReducedMatrixWritesReportAndResultsWithComparisons) {
    const fs::path dir = ihi::test::test_dir();
    // Synthetic measured data: straight_v030 X = -100 N (+-15 %: the prediction, about -103 N,
    // is inside), turn_r10_v030 N = -100 N m with a 10 % tolerance (the prediction, about
    // -228 N m, is outside), and a case that is not run (compared nowhere, counted).
    const fs::path meas = dir / "measured.csv";
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n"
                        << "straight_v030,X,-0.1,kN,,synthetic,\n"
                        << "turn_r10_v030,N,-100,N*m,,synthetic,10\n"
                        << "backing_v020,X,-50,N,,synthetic,\n";
    const fs::path out = dir / "report";
    const result r = run("validate --quick --checks -j 2 --matrix " + ihi::test::source_path("validation/terry_fox") +
                         " --cases " + reduced_cases + " --measured " + meas.string() + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string html = slurp(out / "report.html");
    for (const char* id : {"fig1", "fig2", "fig3a", "fig3b", "fig4a", "fig4b", "fig5a", "fig5b", "fig5c", "fig5d", "fig6a", "fig6b", "fig6c", "fig7"})
        EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
    EXPECT_EQ(html.find("no data: no case of this figure was run"), std::string::npos);
    EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no network resources
    const std::string js = slurp(out / "results.json");
    EXPECT_NE(js.find("\"cases\": 11"), std::string::npos) << js.substr(0, 400);
    EXPECT_NE(js.find("\"compared\": 2"), std::string::npos);
    EXPECT_NE(js.find("\"inside_tolerance\": 1"), std::string::npos);
    EXPECT_NE(js.find("\"measured_for_cases_not_run\": 1"), std::string::npos);
    // Every numerical check inside its tolerance (dt, segments: 2 %; Froude: 1 %).
    EXPECT_EQ(js.find("\"ok\": false"), std::string::npos);
    EXPECT_NE(js.find("\"ok\": true"), std::string::npos);
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_TRUE(e.path() == meas || e.path() == out) << e.path();
    // The pictures at SVG level: legends outside the data, markers inside the frame, no
    // degenerate axis; the new figures are there.
    check_report_svgs(html);
    for (const char* k :
         {"id=\"fig2b\"", "imposed y(t) (right axis)", "imposed psi(t) (right axis)", "x / L from the stern",
          ">starboard</text>", ">port</text>", "The ratio ihi / Lindqvist (total −X over R) is "})
        EXPECT_NE(html.find(k), std::string::npos) << k;
    // The announced and the final counts of check runs agree.
    const auto announced = r.output.find(" check runs on ");
    const auto final_line = r.output.find(" check runs (");
    ASSERT_NE(announced, std::string::npos) << r.output;
    ASSERT_NE(final_line, std::string::npos) << r.output;
    auto count_before = [&](std::size_t at) {
        std::size_t b = r.output.rfind("+ ", at);
        return r.output.substr(b + 2, at - b - 2);
    };
    EXPECT_EQ(count_before(announced), count_before(final_line)) << r.output;
}

// Level and pre-sawn twins (docs/model.md §3.11): the report draws them side by side with
// Spencer's decomposition, results.json marks the pre-sawn cases, and level - pre-sawn equals the
// level run's breaking module (pieces of the breaking length: the same contacts and pieces). The
// cusp cycle leaves the pre-sawn cases out, saying so.
TEST(CliValidate, PreSawnTwinsAndTheDecomposition) {
    const fs::path dir = ihi::test::test_dir();
    const std::string matrix = ihi::test::source_path("validation/terry_fox");
    const std::string cases = "straight_v030,presawn_straight_v030,drift_r10_v030_p05,presawn_drift_r10_v030_p05";
    const result r = run("validate --quick --no-checks -j 2 --matrix " + matrix + " --cases " + cases + " -o " +
                         (dir / "v").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string html = slurp(dir / "v" / "report.html");
    for (const char* id : {"fig1c", "fig1d", "fig3c", "fig3d"})
        EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
    const auto js = nlohmann::json::parse(slurp(dir / "v" / "results.json"));
    std::map<std::string, nlohmann::json> by_id;
    for (const auto& c : js["cases"]) by_id[c["case_id"].get<std::string>()] = c;
    ASSERT_EQ(by_id.size(), 4u);
    EXPECT_EQ(by_id["presawn_straight_v030"]["ice_condition"], "pre_sawn");
    EXPECT_FALSE(by_id["straight_v030"].contains("ice_condition"));
    for (const std::string id : {"straight_v030", "drift_r10_v030_p05"}) {
        const auto &l = by_id[id]["predicted"], &p = by_id["presawn_" + id]["predicted"];
        EXPECT_EQ(p["breaking"]["X_N"].get<double>(), 0.0) << id;
        for (const char* q : {"X_N", "Y_N", "N_Nm"}) {
            const double diff = l["total"][q].get<double>() - p["total"][q].get<double>(),
                         brk = l["breaking"][q].get<double>();
            EXPECT_NEAR(diff, brk, 1e-9 * (std::abs(brk) + 1.0)) << id << " " << q;
        }
    }
    const result cusp = run("validate --quick --no-checks -j 2 --matrix " + matrix +
                            " --cases straight_v030,presawn_straight_v030 --set "
                            "options.breaking_process=cusp_cycle -o " +
                            (dir / "c").string());
    ASSERT_EQ(cusp.code, 0) << cusp.output;
    EXPECT_NE(cusp.output.find(
                  "presawn_straight_v030 skipped: pre-sawn ice runs with breaking_process = \"mean_line_load\" only"),
              std::string::npos)
        << cusp.output;
}

TEST(CliValidate, BadMeasuredFileFailsBeforeRunningAndWritesNothing) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path meas = dir / "measured.csv";
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source\nstraight_v030,X,-100,kg,,x\n";
    const fs::path out = dir / "report";
    const std::string matrix = ihi::test::source_path("validation/terry_fox");
    result r = run("validate --matrix " + matrix + " --measured " + meas.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.output, "ihi: " + meas.string() + ":2: unit: unit 'kg' does not fit quantity X (allowed: N, kN, MN)\n");
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source\nstraight_v999,X,-100,N,,x\n";
    r = run("validate --matrix " + matrix + " --measured " + meas.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find(meas.string() + ":2: case_id: unknown case 'straight_v999' (allowed: backing_v020, "), std::string::npos)
        << r.output;
    r = run("validate --matrix " + matrix + " --cases 'nothing_*' -o " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("--cases: 'nothing_*' selects no case"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // A directory that is not an earlier report is never replaced.
    const fs::path keep = dir / "mine";
    fs::create_directories(keep);
    std::ofstream(keep / "notes.txt") << "precious\n";
    r = run("validate --matrix " + matrix + " --cases straight_v030 --quick --no-checks -o " + keep.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("is not an ihi validate output"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(keep / "notes.txt"));
    fs::remove_all(keep);
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path(), meas);
}

namespace {
// A validation output directory as text, file by file, without its timing fields (the only
// bytes that differ between two runs of the same validation): the date line and the µs/step
// column of report.html, wall_time_per_step_s of results.json, the performance block of each
// run's summary.json.
std::map<std::string, std::string> validation_without_timing(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        const std::string rel = fs::relative(e.path(), dir).string();
        std::string text = slurp(e.path());
        const std::string name = e.path().filename().string();
        if (name == "summary.json") {
            auto j = nlohmann::ordered_json::parse(text);
            j.erase("performance");
            text = j.dump();
        } else if (name == "results.json") {
            auto j = nlohmann::ordered_json::parse(text);
            for (auto& c : j["cases"]) c.erase("wall_time_per_step_s");
            text = j.dump();
        } else if (name == "report.html") {
            std::istringstream in(text);
            std::string line, kept;
            while (std::getline(in, line)) {
                if (line.rfind("<p>ihi ", 0) == 0) line = line.substr(line.find(" · matrix "));  // the date
                if (line.rfind("<tr><td class=l>", 0) == 0 && line.size() > 10 &&
                    line.compare(line.size() - 10, 10, "</td></tr>") == 0 && std::count(line.begin(), line.end(), '<') == 24)
                    line = line.substr(0, line.rfind("<td>"));  // an "All cases" row: drop µs/step
                kept += line + "\n";
            }
            text = kept;
        }
        files[rel] = text;
    }
    return files;
}
}  // namespace

TEST(CliValidate, TwoShardsMergedEqualOneRun) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path meas = dir / "measured.csv";
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n"
                        << "straight_v030,X,-0.1,kN,2,synthetic,\nturn_r10_v030,N,-100,N*m,,synthetic,10\n";
    // Three cases and the five check runs (eight jobs): each shard holds cases and check runs.
    const std::string args = "validate --quick --checks -j 2 --matrix " +
                             ihi::test::source_path("validation/terry_fox") +
                             " --cases straight_v030,turn_r10_v030,backing_v020 --measured " + meas.string();
    result r = run(args + " -o " + (dir / "one").string());
    ASSERT_EQ(r.code, 0) << r.output;
    r = run(args + " --shard 2/2 -o " + (dir / "s2").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("shard 2/2: 4 of the 8 jobs"), std::string::npos) << r.output;
    r = run(args + " --shard 1/2 -o " + (dir / "s1").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_FALSE(fs::exists(dir / "s1" / "report.html"));
    r = run("validate merge " + (dir / "s2").string() + " " + (dir / "s1").string() + " -o " + (dir / "merged").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const auto one = validation_without_timing(dir / "one"), merged = validation_without_timing(dir / "merged");
    EXPECT_GE(one.size(), 3u * 6u + 2u);  // report, results and three run directories
    ASSERT_EQ(one.size(), merged.size());
    for (const auto& [name, text] : one) {
        ASSERT_TRUE(merged.count(name)) << name;
        EXPECT_TRUE(merged.at(name) == text) << name << " differs between the single run and the merged shards";
    }
    // The comparison made it through the merge (one value inside, one outside).
    EXPECT_NE(slurp(dir / "merged" / "results.json").find("\"inside_tolerance\": 1"), std::string::npos);

    // Bad shard specs and incomplete or overlapping sets: exit 2, one line, nothing written.
    const fs::path bad = dir / "bad";
    for (const auto& [spec, msg] : std::vector<std::pair<std::string, std::string>>{
             {"0/2", "--shard '0/2': I must be in 1..2 (allowed: 1 <= I <= N)"},
             {"3/2", "--shard '3/2': I must be in 1..2 (allowed: 1 <= I <= N)"},
             {"1/0", "--shard '1/0': N must be at least 1 (allowed: 1 <= I <= N)"},
             {"1/x", "--shard '1/x': I and N must be whole numbers (allowed: I/N with 1 <= I <= N), e.g. 1/4"},
             {"2", "--shard '2': expected I/N (shard I of N, 1 <= I <= N), e.g. 1/4"}}) {
        r = run(args + " --shard " + spec + " -o " + bad.string());
        EXPECT_EQ(r.code, 2) << spec;
        EXPECT_EQ(r.output, "ihi: " + msg + "\n") << spec;
    }
    const std::string s1 = (dir / "s1").string(), s2 = (dir / "s2").string();
    for (const auto& [dirs, msg] : std::vector<std::pair<std::string, std::string>>{
             {s1 + " " + s1 + " " + s2, "overlapping shards: 1/2 is given twice (" + s1 + " and " + s1 + ")"},
             {s1, "missing shards: 2/2 (all of 1/2 .. 2/2 are needed)"},
             {s1 + " " + (dir / "one").string(), (dir / "one").string() + ": not an ihi validate shard (no shard.json; write one with ihi validate --shard I/N)"}}) {
        r = run("validate merge " + dirs + " -o " + bad.string());
        EXPECT_EQ(r.code, 2) << dirs;
        EXPECT_EQ(r.output, "ihi: " + msg + "\n") << dirs;
    }
    // A shard of another split (N = 3) does not join a 2-split.
    r = run(args + " --shard 1/3 -o " + (dir / "t1").string());
    ASSERT_EQ(r.code, 0) << r.output;
    r = run("validate merge " + s1 + " " + (dir / "t1").string() + " -o " + bad.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("shard 1/3 does not belong with " + s1 + " (shard 1/2): different N"), std::string::npos) << r.output;
    // The measured data changed after the shards ran: refused.
    std::ofstream(meas, std::ios::app) << "backing_v020,X,80,N,,synthetic,\n";
    r = run("validate merge " + s1 + " " + s2 + " -o " + bad.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("changed since the shards ran"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(bad));
}

TEST(CliValidate, SamplesGiveDeterministicBandsAroundTheNominal) {
    const fs::path dir = ihi::test::test_dir();
    const std::string base = "validate --quick --no-checks --matrix " + ihi::test::source_path("validation/terry_fox") +
                             " --cases straight_v030,drift_r10_v030_p05";
    auto results = [&](const fs::path& out) { return nlohmann::json::parse(slurp(out / "results.json")); };
    auto band = [](const nlohmann::json& c, const char* q) { return c["uncertainty"]["total"][q]; };

    // 1. One sample at the nominal values (every input "none") is the nominal run, bit for bit.
    const fs::path none = dir / "none.toml";
    std::ofstream(none) << "[thickness]\ndistribution = \"none\"\n[flexural_strength]\ndistribution = \"none\"\n"
                        << "[friction]\ndistribution = \"none\"\n[drift_deg]\ndistribution = \"none\"\n";
    result r = run(base + " --samples 1 --uncertainty " + none.string() + " -o " + (dir / "n1").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json n1 = results(dir / "n1");  // named: a temporary would die before the loop body
    for (const auto& c : n1["cases"])
        for (const char* q : {"X_N", "Y_N", "N_Nm"}) {
            const double nominal = c["predicted"]["total"][q].get<double>();
            for (const char* p : {"p5", "p50", "p95"}) EXPECT_EQ(band(c, q)[p].get<double>(), nominal) << c["case_id"] << " " << q << " " << p;
        }

    // 2. Symmetric uncertainties (thickness normal, 5 %; strength uniform 30-33 kPa about the
    // nominal 31.5 kPa; drift +-2 deg): the resistance grows with both, so the band of straight
    // ahead holds the nominal; every band has a width.
    const fs::path sym = dir / "sym.toml";
    std::ofstream(sym) << "[thickness]\ndistribution = \"normal\"\nmean = 1.0\nsd = 0.05\n"
                       << "[flexural_strength]\ndistribution = \"uniform\"\nmin = 30.0e3\nmax = 33.0e3\n"
                       << "[friction]\ndistribution = \"none\"\n[drift_deg]\ndistribution = \"uniform\"\nmin = -2.0\nmax = 2.0\n";
    const std::string sampled = base + " --samples 6 --uncertainty " + sym.string();
    r = run(sampled + " --seed 3 -j 2 -o " + (dir / "a").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("12 sample runs (6 per case, seed 3); measured cost of one case "), std::string::npos) << r.output;
    const auto ja = results(dir / "a");
    for (const auto& c : ja["cases"]) {
        const auto b = band(c, "X_N");
        EXPECT_LT(b["p5"].get<double>(), b["p50"].get<double>()) << c["case_id"];
        EXPECT_LT(b["p50"].get<double>(), b["p95"].get<double>()) << c["case_id"];
        EXPECT_EQ(c["uncertainty"]["samples"], 6);
        if (c["case_id"] == "straight_v030") {
            const double x = c["predicted"]["total"]["X_N"].get<double>();
            EXPECT_LE(b["p5"].get<double>(), x);
            EXPECT_GE(b["p95"].get<double>(), x);
        }
    }
    // 3. The same seed gives the same bytes (but for the timing fields), on another thread
    // count and split into shards; another seed other bands.
    r = run(sampled + " --seed 3 -j 1 -o " + (dir / "b").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(validation_without_timing(dir / "a") == validation_without_timing(dir / "b"));
    for (const char* k : {"1/2", "2/2"}) {
        r = run(sampled + " --seed 3 --shard " + std::string(k) + " -o " + (dir / ("s" + std::string(1, k[0]))).string());
        ASSERT_EQ(r.code, 0) << r.output;
    }
    r = run("validate merge " + (dir / "s1").string() + " " + (dir / "s2").string() + " -o " + (dir / "m").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(validation_without_timing(dir / "a") == validation_without_timing(dir / "m"));
    r = run(sampled + " --seed 4 -o " + (dir / "c").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(band(results(dir / "c")["cases"][0], "X_N"), band(ja["cases"][0], "X_N"));
    // The report draws the bands and lists them.
    const std::string html = slurp(dir / "a" / "report.html");
    EXPECT_NE(html.find("<h2>Uncertainty bands</h2>"), std::string::npos);
    EXPECT_NE(html.find("stroke-dasharray=\"1.5,3\""), std::string::npos);  // P50, dotted
    EXPECT_NE(html.find("P5–P95 (6 samples)"), std::string::npos);

    // 4. Errors in the uncertainty file name the file, line, key and allowed range; nothing runs.
    const fs::path badf = dir / "bad.toml";
    for (const auto& [text, msg] : std::vector<std::pair<std::string, std::string>>{
             {"[thickness]\ndistribution = \"normal\"\nmean = 1.0\nsd = 0.7\n",
              ":4:6: thickness.sd: 0.7 is out of range (allowed: [0, 0.1]; thickness is the factor on the nominal thickness)"},
             {"[flexural_strength]\ndistribution = \"uniform\"\nmin = 35e3\nmax = 31.5e3\n",
              ":4:7: flexural_strength.max: 31500 is below min 35000 (allowed: max >= min)"},
             {"[friction]\ndistribution = \"lognormal\"\n",
              ":2:16: friction.distribution: 'lognormal' is not a distribution (allowed: \"normal\", \"uniform\", \"none\")"},
             {"[drift]\ndistribution = \"none\"\n", ":1:1: drift: unknown input (allowed: thickness, flexural_strength, friction, drift_deg)"},
             {"[drift_deg]\ndistribution = \"uniform\"\nmin = -3.8\n", "drift_deg.max: missing (a uniform distribution needs min and max)"},
             {"[thickness]\ndistribution = \"normal\"\nmean = 1.0\nsd = 0.02\nsigma = 0.1\n",
              ":5:9: thickness.sigma: not a field of a normal distribution (allowed: distribution, mean, sd)"}}) {
        std::ofstream(badf) << text;
        r = run(base + " --samples 2 --uncertainty " + badf.string() + " -o " + (dir / "bad").string());
        EXPECT_EQ(r.code, 2) << text;
        EXPECT_NE(r.output.find(badf.string()), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(msg), std::string::npos) << r.output;
    }
    r = run(base + " --uncertainty " + sym.string() + " -o " + (dir / "bad").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("--uncertainty: needs --samples N"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(CliValidate, AsRunConditionsRunBesideTheNominalCases) {
    const fs::path dir = ihi::test::test_dir();
    const std::string header =
        "case_id,thickness_m,flexural_strength_Pa,compressive_strength_Pa,shear_strength_Pa,speed_mps,drift_deg,source\n";
    const fs::path cond = dir / "conditions.csv";
    // Known answers: straight_v030 at its nominal values is the nominal run bit for bit; the
    // p05 drift case run at drift 0 is the p00 case (the two files differ only in drift and
    // output settings); thicker ice costs more resistance.
    std::ofstream(cond) << header << "straight_v030,0.040,31.5e3,,,0.3,,\"sheet 3, as planned\"\n"
                        << "straight_v060,0.044,,,,,,thicker sheet\n"
                        << "drift_r10_v030_p05,,,,,,0.0,drift not reached\n";
    const fs::path meas = dir / "measured.csv";
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n"
                        << "drift_r10_v030_p05,Y,-150,N,,synthetic,10\n";
    const std::string base = "validate --quick --no-checks -j 2 --matrix " + ihi::test::source_path("validation/terry_fox") +
                             " --cases straight_v030,straight_v060,drift_r10_v030_p00,drift_r10_v030_p05";
    result r = run(base + " --measured " + meas.string() + " --conditions " + cond.string() + " -o " + (dir / "out").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("4 cases + 3 as-run runs + 0 check runs"), std::string::npos) << r.output;
    const auto j = nlohmann::json::parse(slurp(dir / "out" / "results.json"));
    std::map<std::string, nlohmann::json> by_id;
    for (const auto& c : j["cases"]) by_id[c["case_id"].get<std::string>()] = c;
    EXPECT_FALSE(by_id["drift_r10_v030_p00"].contains("as_run"));
    EXPECT_EQ(by_id["straight_v030"]["as_run"]["predicted"], by_id["straight_v030"]["predicted"]);
    EXPECT_EQ(by_id["drift_r10_v030_p05"]["as_run"]["predicted"], by_id["drift_r10_v030_p00"]["predicted"]);
    EXPECT_EQ(by_id["drift_r10_v030_p05"]["as_run"]["conditions"]["drift_deg"], 0.0);
    EXPECT_LT(by_id["straight_v060"]["as_run"]["predicted"]["total"]["X_N"].get<double>(),
              by_id["straight_v060"]["predicted"]["total"]["X_N"].get<double>());
    // The measurement (Y = -150 N +-10 %) is far from the nominal p05 prediction (about +670 N)
    // and inside at the as-run drift (about -142 N).
    const auto& m = by_id["drift_r10_v030_p05"]["measured"][0];
    EXPECT_FALSE(m["inside_tolerance"].get<bool>());
    EXPECT_TRUE(m["as_run_inside_tolerance"].get<bool>());
    const std::string html = slurp(dir / "out" / "report.html");
    EXPECT_NE(html.find("<h2>As-run conditions</h2>"), std::string::npos);
    EXPECT_NE(html.find("predicted at the as-run conditions"), std::string::npos);

    // Errors name file, line, column and the allowed range; nothing runs or is written.
    for (const auto& [row, msg] : std::vector<std::pair<std::string, std::string>>{
             {"straight_v999,0.04,,,,,,x", ":2: case_id: unknown case 'straight_v999' (allowed: backing_v020, "},
             {"straight_v030,-0.04,,,,,,x", ":2: thickness_m: -0.04 is out of range (allowed: (0, 5])"},
             {"straight_v030,,abc,,,,,x", ":2: flexural_strength_Pa: 'abc' is not a finite number"},
             {"straight_v030,,,,,,3.0,x",
              ":2: drift_deg: case 'straight_v030' is a straight manoeuvre (allowed: drift only for constant_radius cases)"},
             {"straight_v030,0.04,,,,,x", ":2: row: 7 fields, expected 8"},
             {"straight_v030,0.04,,,,,,x\nstraight_v030,0.05,,,,,,y", ":3: case_id: 'straight_v030' is given twice"}}) {
        std::ofstream(cond) << header << row << "\n";
        r = run(base + " --conditions " + cond.string() + " -o " + (dir / "bad").string());
        EXPECT_EQ(r.code, 2) << row;
        EXPECT_NE(r.output.find(cond.string() + msg), std::string::npos) << r.output;
    }
    std::ofstream(cond) << "case_id,thickness\nstraight_v030,0.04\n";
    r = run(base + " --conditions " + cond.string() + " -o " + (dir / "bad").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find(cond.string() + ":1: header: 'case_id,thickness' (expected: " + header.substr(0, header.size() - 1) + ")"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

TEST(Cli, RealtimePacesTheRunAgainstTheWallClock) {
    // 1.5 s of simulated time at dt = 0.01 s: paced, the run cannot finish in less than 1.5 s of
    // wall time (a lower bound: it holds on any machine); every step is reported as paced.
    const fs::path dir = ihi::test::test_dir();
    const fs::path scen = dir / "s.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 1.5\n[simulation]\ndt = 0.01\n"
                        << "[output]\nsteady_from = 0.5\n";
    const auto t0 = std::chrono::steady_clock::now();
    const result r = run("run --realtime " + scen.string() + " -o " + (dir / "out").string());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_GE(wall, 1.49);
    EXPECT_NE(r.output.find("realtime   150 steps paced at dt = 0.01 s: "), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
}

TEST(CliFree, TurningCircleWritesIndicesAndActuatorColumns) {
    const fs::path out = ihi::test::test_dir() / "ihi_cli_turn";
    const result r = run("run " + ihi::test::source_path("validation/kvlcc2/turning_35_stbd.toml") + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("tactical_diameter_L"), std::string::npos) << r.output;
    std::ifstream js(out / "summary.json");
    const std::string j((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
    for (const char* k : {"\"free_manoeuvre\"", "\"advance_m\"", "\"tactical_diameter_m\"", "\"turning_circle\"", "\"open_water\": true",
                          "\"imo_msc137_76\"", "\"limit\": 4.5", "\"limit\": 5.0", "\"pass\": true"})
        EXPECT_NE(j.find(k), std::string::npos) << k;
    std::ifstream ts(out / "timeseries.csv");
    std::string header;
    std::getline(ts, header);
    EXPECT_NE(header.find(",rudder_rad,rudder_order_rad,propeller_rate_rps"), std::string::npos) << header;
}

TEST(CliFree, HvCurveFallsWithThicknessAndBadInputIsOneLine) {
    const fs::path csv = ihi::test::test_dir() / "ihi_cli_hv.csv";
    const std::string scen = ihi::test::source_path("validation/free/terry_fox_self_propelled_40mm.toml");
    const result r = run("hv " + scen + " --thickness-m 0.02,0.04,0.07 -o " + csv.string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "thickness_m,speed_mps,propeller_rate_rps,ice_resistance_N,stalled,thickness_full_scale_m,speed_full_scale_kn");
    std::vector<double> v;
    std::vector<int> stalled;
    while (std::getline(in, line)) {
        double h, s, n, x, hf, vf;
        int st;
        ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%d,%lf,%lf", &h, &s, &n, &x, &st, &hf, &vf), 7) << line;
        v.push_back(s);
        stalled.push_back(st);
    }
    ASSERT_EQ(v.size(), 3u);
    EXPECT_GT(v[0], v[1]);
    EXPECT_GT(v[1], v[2]);
    EXPECT_EQ(stalled[0], 0);
    EXPECT_EQ(stalled[2], 1);  // 1.5 m full scale: beyond the estimated propellers
    fs::remove(csv);
    // A prescribed scenario is refused with one line.
    const result bad = run("hv " + ihi::test::source_path("validation/terry_fox/straight_v030.toml") + " --thickness-m 0.02");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.output.find("manoeuvre.type is 'straight' (allowed: self_propelled)"), std::string::npos) << bad.output;
}

TEST(CliFree, BadDynamicsFileNamesFileLineAndKey) {
    const fs::path dir = ihi::test::test_dir();
    std::ifstream src(ihi::test::source_path("hulls/kvlcc2_l7.dynamics.toml"));
    std::string d((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
    d.replace(d.find("f_alpha = 2.747"), 15, "f_alfa = 2.747");
    std::ofstream(dir / "d.toml") << d;
    std::ofstream(dir / "s.toml") << "[ship]\nhull = \"" << ihi::test::source_path("hulls/kvlcc2_l7.toml") << "\"\ndynamics = \"d.toml\"\n"
                                  << "[ice]\nopen_water = true\n[simulation]\ndt = 0.05\n[manoeuvre]\ntype = \"turning_circle\"\nspeed = 1.0\nduration = 10\n";
    const result r = run("run " + (dir / "s.toml").string() + " -o " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("d.toml:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("rudder[1].f_alpha: missing required key"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, HullImportShowAndErrors) {
    const fs::path dir = ihi::test::test_dir();
    const std::string params = ihi::test::source_path("hulls/terry_fox.params.toml");
    result r = run("hull export-mesh " + params + " --scale-ratio 21.8 -o " + (dir / "m.stl").string());
    ASSERT_EQ(r.code, 0) << r.output;
    r = run("hull import " + (dir / "m.stl").string() + " --draught-m 0.4 --trim-deg 0.5 --density-kgpm3 1000 -o " +
            (dir / "m.toml").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("stem: phi"), std::string::npos) << r.output;
    const ihi::hull_def h = ihi::load_hull((dir / "m.toml").string());
    EXPECT_EQ(h.source.kind, "mesh");
    EXPECT_EQ(h.source.file, "m.stl");
    EXPECT_NE(h.provenance.find("trim 0.5 deg"), std::string::npos) << h.provenance;
    EXPECT_NE(h.provenance.find(h.source.sha256), std::string::npos);
    r = run("hull show " + (dir / "m.toml").string() + " -o " + (dir / "m.svg").string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::stringstream svg;
    svg << std::ifstream(dir / "m.svg").rdbuf();
    EXPECT_NE(svg.str().find("sha256 matches"), std::string::npos);
    EXPECT_NE(svg.str().find("Body plan"), std::string::npos);
    EXPECT_GT(svg.str().size(), 20000u) << "waterline, psi chart and sections drawn";
    // A heeled hull's body plan is drawn in the upright frame with the heeled waterline inclined.
    r = run("hull import " + (dir / "m.stl").string() + " --draught-m 0.4 --heel-deg 5 --density-kgpm3 1000 -o " +
            (dir / "heeled.toml").string());
    ASSERT_EQ(r.code, 0) << r.output;
    r = run("hull show " + (dir / "heeled.toml").string() + " -o " + (dir / "heeled.svg").string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::stringstream hs;
    hs << std::ifstream(dir / "heeled.svg").rdbuf();
    EXPECT_NE(hs.str().find("waterline heeled 5 deg (starboard side)"), std::string::npos);
    EXPECT_NE(hs.str().find("upright, heeled waterline in red"), std::string::npos);
    EXPECT_NE(hs.str().find("sha256 matches"), std::string::npos);
    // A hull open below the waterline: exit 2, the file and the problem named, nothing written.
    std::ofstream(dir / "open.off") << "OFF\n4 1 0\n0 -1 0\n10 -1 0\n10 1 0\n0 1 0\n4 0 1 2 3\n";
    r = run("hull import " + (dir / "open.off").string() + " --draught-m 0.5 -o " + (dir / "open.toml").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("open.off: the mesh is not watertight below the waterline"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "open.toml"));
    EXPECT_FALSE(fs::exists(dir / "open.toml.incomplete"));
    r = run("hull import " + (dir / "m.stl").string() + " --draught-m -1 -o " + (dir / "bad.toml").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--draught-m"), std::string::npos) << r.output;
    // Relative inputs are found in $IHI_DATA_DIR like those of the other commands: the imported
    // example and its source, from another directory.
    const std::string in_dir = "cd " + dir.string() + " && ";
    r = run("hull show hulls/box_barge.toml -o " + (dir / "box.svg").string(),
            in_dir + "IHI_DATA_DIR=" + ihi::test::source_path("") + " ");
    ASSERT_EQ(r.code, 0) << r.output;
    std::stringstream box;
    box << std::ifstream(dir / "box.svg").rdbuf();
    EXPECT_NE(box.str().find("source box_barge.offsets.csv (sha256 matches)"), std::string::npos);
    r = run("hull import no_such.stl --draught-m 1 -o " + (dir / "none.toml").string(), in_dir);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("no_such.stl: file not found (a relative path, resolved against the working directory " +
                            dir.string()),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "none.toml"));
}

namespace {
// A 100 m polar icebreaker-like hull (full scale, the parametric generator's inputs).
const char* const icebreaker_100m_params =
    "name = \"ib100\"\nlength_m = 100.0\nbeam_m = 20.0\ndraught_m = 7.0\ndisplacement_t = 8400.0\nbow_length_m = 30.0\n"
    "midbody_length_m = 36.0\ntransom_half_beam_m = 6.0\nentrance_angle_deg = 30.0\nstem_angle_deg = "
    "25.0\nmidbody_flare_deg = 10.0\n"
    "run_angle_deg = 18.0\nstern_flare_deg = 25.0\ntransom_rake_deg = 35.0\nlcg_from_midship_m = -1.0\n";
}  // namespace

TEST(CliNaval, EstimatedIcebreakerTurnsWithARealisticTacticalDiameter) {
    // The naval architect's first hour: a 100 m icebreaker of one's own, `ihi hull generate`,
    // `ihi dynamics estimate`, an open-water 35 deg turn at 7 m/s (13.6 kn). The tactical diameter
    // must lie in the usual range 2.5-4.5 L (IMO MSC.137(76) §5.3.1: at most 5 L; free-running
    // 35 deg turns of ordinary ships lie at about 2.5-4.5 L, e.g. KVLCC2 3.0 L in
    // validation/kvlcc2). The linear hull (before the non-linear terms) gave 1.8 L.
    const fs::path dir = ihi::test::test_dir();
    std::ofstream(dir / "ib100.params.toml") << icebreaker_100m_params;
    ASSERT_EQ(
        run("hull generate " + (dir / "ib100.params.toml").string() + " -o " + (dir / "ib100.toml").string()).code, 0);
    const result e =
        run("dynamics estimate " + (dir / "ib100.toml").string() + " -o " + (dir / "ib100.dynamics.toml").string());
    ASSERT_EQ(e.code, 0) << e.output;
    const std::string dyn = slurp(dir / "ib100.dynamics.toml");
    for (const char* k : {"Yvvv = -0.445 ", "# Yoshimura & Masumoto 2012: -0.185 L/B + 0.48", "# Clarke 1983",
                          "# Denny-Mumford", "# Fujii", "Nvrr = 0.05243902", "# Kijima et al. 1990"})
        EXPECT_NE(dyn.find(k), std::string::npos) << k << "\n" << dyn;
    std::ofstream(dir / "turn.toml")
        << "[ship]\nhull = \"ib100.toml\"\ndynamics = \"ib100.dynamics.toml\"\n[ice]\nopen_water = true\n"
        << "[simulation]\ndt = 0.1\n[manoeuvre]\ntype = \"turning_circle\"\nspeed = 7.0\nrudder_deg = 35.0\n"
        << "duration = 400.0\n";
    const ihi::run_result r = ihi::run_scenario(ihi::load_scenario((dir / "turn.toml").string()));
    const double td = ihi::index_value(r.indices, "tactical_diameter_L"),
                 adv = ihi::index_value(r.indices, "advance_L");
    EXPECT_GE(td, 2.5);
    EXPECT_LE(td, 4.5);
    EXPECT_LE(adv, 4.5);  // IMO advance limit
    // The same hull without the non-linear terms turns far too tight.
    ASSERT_EQ(run("dynamics estimate " + (dir / "ib100.toml").string() + " --linear-hull -o " +
                  (dir / "ib100.dynamics.toml").string())
                  .code,
              0);
    const ihi::run_result lin = ihi::run_scenario(ihi::load_scenario((dir / "turn.toml").string()));
    EXPECT_LT(ihi::index_value(lin.indices, "tactical_diameter_L"), 2.0);
}

TEST(CliNaval, HullCheckPrintsDerivedQuantitiesAndWarns) {
    const fs::path dir = ihi::test::test_dir();
    const result ok = run("hull check " + ihi::test::source_path("hulls/terry_fox_model.toml"));
    ASSERT_EQ(ok.code, 0) << ok.output;
    for (const char* k : {"C_B          0.5854", "waterplane", "stem angle phi = atan(tan psi sin alpha) = 21.9",
                          "psi range    35.00 .. 80.00 deg", "segments     60 per side"})
        EXPECT_NE(ok.output.find(k), std::string::npos) << k << "\n" << ok.output;
    EXPECT_EQ(ok.output.find("warning"), std::string::npos) << ok.output;
    // 100 x 20 x 7 m with 8000 kg (C_B 0.0006) went through silently; 6 segments per side too.
    std::string params = icebreaker_100m_params;
    params.replace(params.find("displacement_t = 8400.0"), 23, "displacement_t = 8.0");
    std::ofstream(dir / "light.params.toml") << params;
    ASSERT_EQ(
        run("hull generate " + (dir / "light.params.toml").string() + " -o " + (dir / "light.toml").string()).code, 0);
    const result w = run("hull check " + (dir / "light.toml").string() + " --segments-per-side 6");
    EXPECT_EQ(w.code, 0) << w.output;
    EXPECT_NE(w.output.find("warning: C_B = m / (rho L B T) = 0.000557 is implausible"), std::string::npos) << w.output;
    EXPECT_NE(w.output.find("warning: options.segments_per_side = 6 is below the converged range"), std::string::npos)
        << w.output;
}

TEST(CliNaval, StraightRunPrintsCleanNumbersLindqvistTermsRatioAndAngles) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path scen = dir / "s.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 25\n[simulation]\ndt = 0.01\n"
                        << "[output]\nsteady_from = 20\n[options]\nsegments_per_side = 30\n";
    const result r = run("run " + scen.string() + " -o " + (dir / "out").string());
    ASSERT_EQ(r.code, 0) << r.output;
    // A straight run has Y = N = 0 to within rounding: printed as 0, never as -4.4e-10.
    EXPECT_EQ(r.output.find("e-1"), std::string::npos) << r.output;
    for (const char* k : {"v -> 0 terms: crushing", "ratio      ihi / Lindqvist = -X_total / R = ",
                          "hull file's first two nodes give phi 21.9 deg",
                          "warning    options.segments_per_side = 30 is below the converged range"})
        EXPECT_NE(r.output.find(k), std::string::npos) << k << "\n" << r.output;
    // channel.svg: axes in metres, a scale bar, the initial ice edge and its heading.
    const std::string svg = slurp(dir / "out" / "channel.svg");
    for (const char* k :
         {"x [m] (north: the initial heading)", "y [m] (east", "class=\"scale-bar\"", "class=\"ice-edge\"",
          "initial ice edge, running 90.0 deg / 270.0 deg (across the initial heading 0.0 deg)"})
        EXPECT_NE(svg.find(k), std::string::npos) << k;
}

// An ice field run: the console and summary.json say that the ice line and the Lindqvist
// cross-check are for the background ice; the existing channel's source is echoed (a track and
// width, and a channel file with the t_s and step it records); doubtful input (an ice edge behind
// the ship, a default window counted from t = 0) is a warning on stderr and in summary.json.
TEST(CliNaval, IceFieldRunsEchoTheirSourcesAndWarn) {
    const fs::path dir = ihi::test::test_dir();
    const std::string head = "[ship]\nhull = \"" + ihi::test::source_path("hulls/terry_fox_model.toml") +
                             "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 20\n[simulation]\ndt = 0.05\n"
                             "[options]\nsegments_per_side = 30\n";
    const fs::path first = dir / "first.toml";
    std::ofstream(first) << head << "[output]\nsteady_from = 3\n";
    ASSERT_EQ(run("run -q " + first.string() + " -o " + (dir / "first").string()).code, 0);
    const fs::path second = dir / "second.toml";
    std::ofstream(second) << head
                          << "[ice_field]\nchannel_file = \"first/channel.json\"\n"
                             "channel_track_m = [[20.0, 0.0], [30.0, 0.0]]\nchannel_width_m = 1.5\n"
                             "ice_edge_m = [[-3.0, -5.0], [-3.0, 5.0]]\n";
    const result r = run("run " + second.string() + " -o " + (dir / "second").string());
    ASSERT_EQ(r.code, 0) << r.output;
    // What the open water at t = 0 is (a track and a file), not how many polygons it is built from.
    for (const char* k :
         {"an existing channel 1.5 m wide along a track of 2 point(s) and the existing channel of "
          "first/channel.json, an ice edge polyline: the line above is the background [ice] only",
          "note       Lindqvist uses the background [ice] only",
          "ihi: warning: ice_field.ice_edge_m: the ray of the initial heading from the start (0, 0) does "
          "not meet the edge",
          "ihi: warning: output.steady_from: the default window starts at 1.5 L / V"})
        EXPECT_NE(r.output.find(k), std::string::npos) << k << "\n" << r.output;
    const nlohmann::json j = nlohmann::json::parse(slurp(dir / "second" / "summary.json"));
    const nlohmann::json& ec = j["ice_field"]["existing_channel"];
    EXPECT_EQ(ec["channel_file"]["file"], "first/channel.json");
    const nlohmann::json saved = nlohmann::json::parse(slurp(dir / "first" / "channel.json"));
    // A run's channel.json is the channel at the end of its track: t_s from the track's last row
    // (20 s), no step (a channel saved by save_channel_file records both: ExistingChannel.*).
    EXPECT_EQ(ec["channel_file"]["t_s"], saved["track"].back()[0]);
    EXPECT_EQ(ec["channel_file"]["t_s"], 20.0);
    EXPECT_TRUE(ec["channel_file"]["step"].is_null());
    EXPECT_EQ(ec["track"]["width_m"], 1.5);
    EXPECT_EQ(ec["track"]["points_m"], nlohmann::json::parse("[[20.0, 0.0], [30.0, 0.0]]"));
    EXPECT_EQ(j["warnings"]["ice_edge_not_ahead"], 1);
    EXPECT_EQ(j["warnings"]["steady_window_from_t0"], 1);
    // (and no channel width in the 20 s run's window: the last waterline length is not sampled)
    EXPECT_EQ(j["warnings"]["channel_width_no_samples"], 1);
    EXPECT_EQ(j["warning_notes"].size(), 3u);
    EXPECT_EQ(j["window"]["reason"], "default: 1.5 L / V from t = 0; the ice does not start at the stem: set [output] steady_from");
    EXPECT_NE(j["cross_check"]["lindqvist_1989"]["note"].get<std::string>().find("background [ice] only"), std::string::npos);
    // The plain run has none of these.
    const nlohmann::json p = nlohmann::json::parse(slurp(dir / "first" / "summary.json"));
    EXPECT_FALSE(p.contains("warning_notes"));
    EXPECT_FALSE(p["warnings"].contains("ice_edge_not_ahead"));
    EXPECT_EQ(p["cross_check"]["lindqvist_1989"]["note"].get<std::string>().find("background"), std::string::npos);
}

namespace {
// The rings of channel.json's "channel" (outer boundaries and holes alike): a ring is an array
// whose elements are [x, y] pairs.
struct jnode {
    std::vector<jnode> kids;
    double v = NAN;
};
jnode parse_jarray(const std::string& s, std::size_t& i) {
    jnode n;
    ++i;  // '['
    while (i < s.size()) {
        const char c = s[i];
        if (c == '[')
            n.kids.push_back(parse_jarray(s, i));
        else if (c == ']') {
            ++i;
            return n;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            char* end = nullptr;
            jnode k;
            k.v = std::strtod(s.c_str() + i, &end);
            n.kids.push_back(k);
            i = static_cast<std::size_t>(end - s.c_str());
        } else if (c == '"')
            i = s.find('"', i + 1) + 1;
        else
            ++i;
    }
    return n;
}
void collect_rings(const jnode& n, std::vector<std::vector<std::pair<double, double>>>& out) {
    const bool ring = !n.kids.empty() && std::all_of(n.kids.begin(), n.kids.end(), [](const jnode& k) {
        return k.kids.size() == 2 && std::isfinite(k.kids[0].v) && std::isfinite(k.kids[1].v);
    });
    if (ring) {
        out.emplace_back();
        for (const auto& k : n.kids) out.back().emplace_back(k.kids[0].v, k.kids[1].v);
        return;
    }
    for (const auto& k : n.kids) collect_rings(k, out);
}
double distance_to_segment(double px, double py, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(px - ax - t * dx, py - ay - t * dy);
}
}  // namespace

TEST(CliNaval, ChannelSvgDrawsTheChannelsOwnEdgesInsideTheView) {
    // A run whose initial open water is turned 20 deg against the axes and reaches out of the view:
    // every drawn edge of the channel, where it is visible, lies on an edge of channel.json's rings
    // (a vertex moved onto the view's border would turn the edges through it).
    const fs::path dir = ihi::test::test_dir();
    std::ofstream(dir / "s.toml")
        << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
        << "\"\n[ice]\nthickness = 0.04\nflexural_strength = 31.5e3\n[manoeuvre]\ntype = \"constant_radius\"\n"
        << "speed = 0.3\nradius = 10.0\ndrift_deg = 20.0\nturn = \"starboard\"\nduration = 6.0\n"
        << "[simulation]\ndt = 0.01\n[output]\nsteady_from = 3.0\n";
    const result r = run("run " + (dir / "s.toml").string() + " -o " + (dir / "out").string() + " -q");
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string js = slurp(dir / "out" / "channel.json"), svg = slurp(dir / "out" / "channel.svg");
    std::vector<std::vector<std::pair<double, double>>> rings;
    {
        const std::size_t a = js.find("\"channel\""), b = js.find("\"frame\"");
        ASSERT_TRUE(a != std::string::npos && b != std::string::npos && a < b);
        const std::string sub = js.substr(a, b - a);
        std::size_t i = sub.find('[');
        collect_rings(parse_jarray(sub, i), rings);
    }
    ASSERT_FALSE(rings.empty());
    // The view in metres: the nested <svg viewBox="ymin -xmax w h">.
    const std::size_t vb = svg.find("viewBox=\"", svg.find("<svg x=")) + 9;
    std::istringstream vbs(svg.substr(vb, svg.find('"', vb) - vb));
    double y0, mx1, w, h;
    vbs >> y0 >> mx1 >> w >> h;
    const double x1 = -mx1, x0 = x1 - h, y1 = y0 + w;
    const std::size_t d0 = svg.find("<path d=\"", vb) + 9;
    // "M y -x L y -x ... Z": the letters separate the rings (M starts one).
    std::vector<std::vector<std::pair<double, double>>> drawn;
    {
        const std::string raw = svg.substr(d0, svg.find('"', d0) - d0);
        std::size_t i = 0;
        while (i < raw.size()) {
            const char c = raw[i];
            if (c == 'M' || c == 'L') {
                char* end = nullptr;
                const double sy = std::strtod(raw.c_str() + i + 1, &end);
                const double sx = std::strtod(end, &end);
                if (c == 'M') drawn.emplace_back();
                drawn.back().emplace_back(-sx, sy);  // earth (x, y) from screen (y, -x)
                i = static_cast<std::size_t>(end - raw.c_str());
            } else {
                ++i;
            }
        }
    }
    ASSERT_FALSE(drawn.empty());
    int visible = 0, off = 0;
    for (const auto& ring : drawn)
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const auto [ax, ay] = ring[i];
            const auto [bx, by] = ring[(i + 1) % ring.size()];
            for (double t : {0.25, 0.5, 0.75}) {
                const double px = ax + t * (bx - ax), py = ay + t * (by - ay);
                if (!(px > x0 && px < x1 && py > y0 && py < y1)) continue;
                ++visible;
                double best = INFINITY;
                for (const auto& o : rings)
                    for (std::size_t k = 0; k < o.size(); ++k)
                        best = std::min(
                            best, distance_to_segment(px, py, o[k].first, o[k].second, o[(k + 1) % o.size()].first,
                                                      o[(k + 1) % o.size()].second));
                if (best > 1e-5) ++off;
            }
        }
    EXPECT_GT(visible, 10);
    EXPECT_EQ(off, 0) << "drawn channel edges off the channel's own edges inside the view";
}

TEST(CliFree, ImoCriteriaNotReachedAndNotApplicable) {
    const fs::path dir = ihi::test::test_dir();
    // Open water, stopped after 20 s: the KVLCC2 has not turned 90 deg yet -> not reached, pass null.
    std::ofstream(dir / "short.toml")
        << "[ship]\nhull = \"" << ihi::test::source_path("hulls/kvlcc2_l7.toml") << "\"\ndynamics = \""
        << ihi::test::source_path("hulls/kvlcc2_l7.dynamics.toml")
        << "\"\n[ice]\nopen_water = true\n[simulation]\ndt = 0.05\n[manoeuvre]\ntype = \"turning_circle\"\n"
        << "speed = 1.179\nrudder_deg = 35.0\nduration = 20.0\n";
    result r = run("run " + (dir / "short.toml").string() + " -o " + (dir / "a").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(
        r.output.find("imo        tactical_diameter_L          not reached (the run ended before this index; limit 5)"),
        std::string::npos)
        << r.output;
    std::string j = slurp(dir / "a" / "summary.json");
    EXPECT_NE(j.find("\"status\": \"not reached\""), std::string::npos) << j;
    EXPECT_EQ(j.find("\"pass\": false"), std::string::npos) << j;
    // In ice: the open-water standards do not apply.
    std::ofstream(dir / "ice.toml")
        << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml") << "\"\ndynamics = \""
        << ihi::test::source_path("hulls/terry_fox_model.dynamics.toml")
        << "\"\n[ice]\nthickness = 0.04\nflexural_strength = 31.5e3\n[simulation]\ndt = 0.01\n"
        << "[manoeuvre]\ntype = \"turning_circle\"\nspeed = 0.3\nrpm = 900.0\nrudder_deg = 35.0\nduration = 8.0\n";
    r = run("run " + (dir / "ice.toml").string() + " -o " + (dir / "b").string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("imo        advance_L                    not applicable (a run in ice; the IMO standards "
                            "are for open water)"),
              std::string::npos)
        << r.output;
    j = slurp(dir / "b" / "summary.json");
    EXPECT_NE(j.find("\"status\": \"not applicable\""), std::string::npos) << j;
    EXPECT_NE(j.find("\"pass\": null"), std::string::npos) << j;
    EXPECT_EQ(j.find("\"pass\": false"), std::string::npos) << j;
}

TEST(Cli, BenchSetTakesModelOptionsOnlyAndNamesABadOne) {
    // Exit 2 with one line naming the --set and the key, before any path runs.
    const std::string hull = " --hull " + ihi::test::source_path("hulls/terry_fox_model.toml");
    const result a = run("bench --quick" + hull + " --set ice.thickness=0.05");
    EXPECT_EQ(a.code, 2) << a.output;
    EXPECT_EQ(
        a.output,
        "ihi: ihi bench --set ice.thickness=0.05: only model options can be set (options.KEY; the bench fixes the "
        "hull, the ice, dt and the paths)\n");
    const result b =
        run("bench --quick" + hull + " --set options.breaking_process=cusp_cycle --set options.cusp_scatter=2");
    EXPECT_EQ(b.code, 2) << b.output;
    EXPECT_NE(b.output.find("ihi bench --set:2:"), std::string::npos) << b.output;  // the second --set
    EXPECT_NE(b.output.find("options.cusp_scatter"), std::string::npos) << b.output;
    EXPECT_NE(b.output.find("[0, 0.45]"), std::string::npos) << b.output;
    EXPECT_EQ(b.output.find("median us"), std::string::npos) << b.output;
}

TEST(Cli, BenchSegmentSweepReportsEveryCountWithItsUpdateDistance) {
    // `ihi bench --only sweep`: the R = 10 m turn at 30 ... 480 segments per side, median and
    // p99 step cost and their ratio per doubling, in the table and the JSON. Costs are reported,
    // never asserted; the structure and the update distances are.
    const fs::path json = ihi::test::test_dir() / "ihi_cli_bench_sweep.json";
    // --set reaches the model options (a cusp-cycle option: no effect on the default process) and
    // is echoed in the header and the JSON.
    const result r = run("bench --quick --only sweep --hull " + ihi::test::source_path("hulls/terry_fox_model.toml") +
                         " --json " + json.string() + " --set options.cusp_seed=7");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("segment sweep: R = 10 m, 0.3 m/s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("one thread --set options.cusp_seed=7"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("straight 0.3 m/s"), std::string::npos) << "--only sweep runs no path";
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_TRUE(j["paths"].empty());
    EXPECT_EQ(j["sets"], nlohmann::json({{"options.cusp_seed", "7"}}));
    const auto& pts = j["segment_sweep"]["points"];
    ASSERT_EQ(pts.size(), 5u);
    const double L = ihi::load_hull(ihi::test::source_path("hulls/terry_fox_model.toml")).length;
    int n = 30;
    for (std::size_t i = 0; i < pts.size(); ++i, n *= 2) {
        const auto& p = pts[i];
        EXPECT_EQ(p["segments_per_side"].get<int>(), n);
        const double seg = p["segment_length_m"].get<double>(), upd = p["update_distance_m"].get<double>();
        EXPECT_NEAR(upd, std::max(0.5 * seg, 0.002 * L), 1e-8 * upd) << n;
        EXPECT_GT(p["median_us"].get<double>(), 0.0);
        EXPECT_GE(p["p99_us"].get<double>(), p["median_us"].get<double>());
        EXPECT_EQ(p["median_ratio_per_doubling"].is_null(), i == 0);
        EXPECT_EQ(p["p99_ratio_per_doubling"].is_null(), i == 0);
        if (i > 0) {
            EXPECT_NEAR(p["median_ratio_per_doubling"].get<double>(),
                        p["median_us"].get<double>() / pts[i - 1]["median_us"].get<double>(), 1e-3);
        }
        EXPECT_LT(p["mean_Y_N"].get<double>(), 0.0) << "a starboard turn pushes the hull to port";
    }
}

namespace {
// A small calibration matrix: six straight runs (0.10 .. 0.35 m/s, each 2.4 m into the ice) and
// one R = 10 m turn, coarse enough to run in a fraction of a second each.
fs::path write_calibration_matrix(const fs::path& dir) {
    const fs::path m = dir / "matrix";
    fs::create_directories(m);
    const std::string head = "[ship]\nhull = \"" + ihi::test::source_path("hulls/terry_fox_model.toml") +
                             "\"\n[ice]\nthickness = 0.04\nflexural_strength = 31.5e3\nfriction = 0.01\n";
    for (int i = 2; i <= 7; ++i) {
        const double v = 0.05 * i, T = 2.4 / v;
        std::ofstream(m / fmt::format("straight_v{:03d}.toml", 5 * i))
            << head << fmt::format("[manoeuvre]\ntype = \"straight\"\nspeed = {}\nduration = {}\n", v, T)
            << fmt::format("[simulation]\ndt = 0.02\n[output]\nsteady_from = {}\n", 0.5 * T);
    }
    std::ofstream(m / "turn_r10_v020.toml")
        << head
        << "[manoeuvre]\ntype = \"constant_radius\"\nspeed = 0.2\nradius = 10.0\nturn = \"starboard\"\n"
           "duration = 14\n[simulation]\ndt = 0.02\n[output]\nsteady_from = 8\n";
    return m;
}

// The steady-window mean total X of a matrix case run in this process with the given factors:
// what `ihi calibrate` compares with the measured value.
double resistance_of(const fs::path& scenario, double kb, double kc) {
    const ihi::scenario s = ihi::load_scenario(scenario.string(), {{"options.breaking_factor", ihi::toml_number(kb)},
                                                                   {"options.clearing_factor", ihi::toml_number(kc)}});
    return ihi::predicted_value(ihi::run_scenario(s), "X");
}

// splitmix64 + Box-Muller: a seeded standard normal, the same on every platform.
double seeded_normal(std::uint64_t i) {
    const double u1 = ihi::random::open_unit(ihi::random::splitmix64(2 * i));
    const double u2 = ihi::random::open_unit(ihi::random::splitmix64(2 * i + 1));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

TEST(CliCalibrate, RecoversKnownFactorsFromIhisOwnResistanceWithinTheStatedStandardError) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path mx = write_calibration_matrix(dir);
    // The module means at factor 1: total X = kb B + kc C + S exactly (prescribed motion: the
    // channel does not depend on the loads; docs/calibration.md §1).
    std::vector<std::string> ids;
    std::vector<double> B, C, S;
    for (int i = 2; i <= 7; ++i) {
        ids.push_back(fmt::format("straight_v{:03d}", 5 * i));
        const ihi::run_result r = ihi::run_scenario(ihi::load_scenario((mx / (ids.back() + ".toml")).string()));
        B.push_back(r.breaking.X.mean);
        C.push_back(r.clearing.X.mean);
        S.push_back(r.buoyancy.X.mean);
    }
    const double kb = 1.3, kc = 0.8;
    std::vector<double> truth;
    for (std::size_t i = 0; i < ids.size(); ++i) truth.push_back(resistance_of(mx / (ids[i] + ".toml"), kb, kc));
    // Linear in the factors to rounding (the premise of the hand estimate below).
    for (std::size_t i = 0; i < ids.size(); ++i)
        EXPECT_NEAR(truth[i], kb * B[i] + kc * C[i] + S[i], 1e-9 * std::abs(truth[i]));
    auto write_measured = [&](const fs::path& f, double sigma) {
        std::ofstream out(f);
        out << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n";
        for (std::size_t i = 0; i < ids.size(); ++i)
            out << fmt::format("{},X,{:.17g},N,{},synthetic,\n", ids[i], truth[i] + sigma * seeded_normal(7 + i),
                               sigma > 0 ? fmt::format("{:.17g}", sigma) : "");
        out << "turn_r10_v020,N,-40,N*m,,synthetic,\n";
    };
    auto factors_of = [&](const fs::path& out) {
        const nlohmann::json j = nlohmann::json::parse(slurp(out / "calibration.json"));
        return j;
    };

    // 1. Noise-free: recovered to a tight tolerance (5 % default uncertainties).
    write_measured(dir / "exact.csv", 0.0);
    const result r1 = run("calibrate --measured " + (dir / "exact.csv").string() + " --matrix " + mx.string() +
                          " --fit breaking_factor,clearing_factor -j 2 -o " + (dir / "exact").string());
    ASSERT_EQ(r1.code, 0) << r1.output;
    const nlohmann::json j1 = factors_of(dir / "exact");
    EXPECT_NEAR(j1["factors"][0]["value"].get<double>(), kb, 1e-6);
    EXPECT_NEAR(j1["factors"][1]["value"].get<double>(), kc, 1e-6);
    EXPECT_TRUE(j1["fit"]["converged"].get<bool>());
    EXPECT_EQ(j1["residuals"].size(), 6u);
    EXPECT_EQ(j1["predictions"].size(), 1u);
    EXPECT_EQ(j1["predictions"][0]["case"], "turn_r10_v020");
    EXPECT_EQ(j1["predictions"][0]["role"], "prediction");
    EXPECT_TRUE(j1["residuals"][0]["uncertainty_is_default"].get<bool>());
    const std::string md = slurp(dir / "exact" / "calibration.md");
    EXPECT_NE(md.find("## Fit cases (straight-ahead resistance)"), std::string::npos);
    EXPECT_NE(md.find("## Predictions (not fitted)\n"), std::string::npos);
    EXPECT_NE(md.find("| turn_r10_v020 | N |"), std::string::npos) << md;

    // 2. Noise of known size sigma = 0.1 N (seeded), u_i = sigma: each factor within 3 of its
    // standard errors of the truth, and the standard errors within a factor 2 of the linear
    // regression's sqrt(diag((AᵀA)⁻¹)), A_i = (B_i, C_i) / sigma.
    // (Clearing is a small part of the resistance at these speeds: with sigma = 1 N its standard
    // error would be 0.4; at 0.1 N it is about 0.04 and the 3-SE test is sharp.)
    const double sigma = 0.1;
    write_measured(dir / "noisy.csv", sigma);
    const result r2 = run("calibrate --measured " + (dir / "noisy.csv").string() + " --matrix " + mx.string() +
                          " --fit breaking_factor,clearing_factor -j 2 -o " + (dir / "noisy").string());
    ASSERT_EQ(r2.code, 0) << r2.output;
    const nlohmann::json j2 = factors_of(dir / "noisy");
    double a11 = 0, a12 = 0, a22 = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        a11 += B[i] * B[i] / (sigma * sigma);
        a12 += B[i] * C[i] / (sigma * sigma);
        a22 += C[i] * C[i] / (sigma * sigma);
    }
    const double det = a11 * a22 - a12 * a12;
    const double hand[2] = {std::sqrt(a22 / det), std::sqrt(a11 / det)};
    const double truth_k[2] = {kb, kc};
    for (int k = 0; k < 2; ++k) {
        const auto& f = j2["factors"][k];
        const double se = f["standard_error"].get<double>();
        EXPECT_LE(std::abs(f["value"].get<double>() - truth_k[k]), 3.0 * se) << f.dump();
        EXPECT_GT(se, 0.5 * hand[k]) << f.dump();
        EXPECT_LT(se, 2.0 * hand[k]) << f.dump();
        // Unscaled (u_i taken as 1 sigma): the hand formula itself, to the finite differences' rounding.
        EXPECT_NEAR(f["standard_error_unscaled"].get<double>(), hand[k], 1e-4 * hand[k]) << f.dump();
    }
    EXPECT_LT(std::abs(j2["correlation"][0][1].get<double>()), 1.0);
    EXPECT_NEAR(j2["correlation"][0][1].get<double>(), -a12 / std::sqrt(a11 * a22), 1e-4);

    // 3. The options TOML round-trips through `ihi run`: the run with --options gives the
    // calibrated resistance of the fit, bit for bit, and echoes the factors.
    const fs::path opts = dir / "noisy" / "calibrated_options.toml";
    const result r3 = run("run " + (mx / "straight_v020.toml").string() + " --options " + opts.string() + " -q -o " +
                          (dir / "run").string());
    ASSERT_EQ(r3.code, 0) << r3.output;
    const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "run" / "summary.json"));
    EXPECT_EQ(summary["options"]["breaking_factor"].get<double>(), j2["factors"][0]["value"].get<double>());
    EXPECT_EQ(summary["options"]["clearing_factor"].get<double>(), j2["factors"][1]["value"].get<double>());
    const double fitted_v020 = j2["residuals"][2]["predicted"].get<double>();
    EXPECT_EQ(j2["residuals"][2]["case"], "straight_v020");
    const ihi::scenario s020 =
        ihi::load_scenario((mx / "straight_v020.toml").string(),
                           {{"options.breaking_factor", ihi::toml_number(j2["factors"][0]["value"].get<double>())},
                            {"options.clearing_factor", ihi::toml_number(j2["factors"][1]["value"].get<double>())}});
    EXPECT_EQ(ihi::predicted_value(ihi::run_scenario(s020), "X"), fitted_v020);
    EXPECT_NE(summary.dump().find("\"total\""), std::string::npos);
}

TEST(CliCalibrate, PreSawnTwinsSeparateBreakingFromBuoyancy) {
    // Straight ahead in level ice the buoyancy is almost the same at every speed, so breaking and
    // buoyancy factors are nearly indistinguishable from level runs alone (docs/calibration.md). A
    // pre-sawn twin of each run (docs/model.md §3.11) has zero breaking and the level run's clearing
    // and buoyancy, X_ps = kc C + ks S, so with the twins all three factors are identifiable.
    const fs::path dir = ihi::test::test_dir();
    const fs::path mx = write_calibration_matrix(dir);
    std::vector<std::string> ids;
    for (int i = 2; i <= 7; ++i) {
        const std::string id = fmt::format("straight_v{:03d}", 5 * i);
        ids.push_back(id);
        std::string text = slurp(mx / (id + ".toml"));
        const std::string key = "friction = 0.01\n";
        text.replace(text.find(key), key.size(), key + "condition = \"pre_sawn\"\n");
        std::ofstream(mx / ("presawn_" + id + ".toml")) << text;
        ids.push_back("presawn_" + id);
    }
    const double kb = 1.3, kc = 0.8, ks = 1.2;
    auto X_of = [&](const std::string& id, double b, double c, double sb) {
        const ihi::scenario s = ihi::load_scenario((mx / (id + ".toml")).string(),
                                                   {{"options.breaking_factor", ihi::toml_number(b)},
                                                    {"options.clearing_factor", ihi::toml_number(c)},
                                                    {"options.buoyancy_factor", ihi::toml_number(sb)}});
        return ihi::predicted_value(ihi::run_scenario(s), "X");
    };
    {
        std::ofstream out(dir / "m.csv");
        out << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n";
        for (const std::string& id : ids) out << fmt::format("{},X,{:.17g},N,,synthetic,\n", id, X_of(id, kb, kc, ks));
    }
    // The twins carry no breaking: their X does not move with the breaking factor.
    EXPECT_EQ(X_of("presawn_straight_v020", 1.0, 1.0, 1.0), X_of("presawn_straight_v020", 2.0, 1.0, 1.0));
    const result r = run("calibrate --measured " + (dir / "m.csv").string() + " --matrix " + mx.string() +
                         " --fit breaking_factor,clearing_factor,buoyancy_factor -j 2 -o " + (dir / "out").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "calibration.json"));
    const double truth[3] = {kb, kc, ks};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["factors"][k]["value"].get<double>(), truth[k], 1e-6) << j["factors"][k].dump();
    EXPECT_EQ(j["residuals"].size(), 12u);
    // Breaking and buoyancy are told apart: their correlation is far from ±1 (level runs alone: −0.999).
    EXPECT_LT(std::abs(j["correlation"][0][2].get<double>()), 0.9) << j["correlation"].dump();
    int presawn_rows = 0;
    for (const auto& row : j["residuals"]) presawn_rows += row["ice"] == "pre_sawn";
    EXPECT_EQ(presawn_rows, 6);
    EXPECT_NE(slurp(dir / "out" / "calibration.md").find("| pre_sawn |"), std::string::npos);
}

TEST(CliCalibrate, RefusesTooFewCasesAndUnknownFactorsAndReportsABound) {
    const fs::path dir = ihi::test::test_dir();
    const fs::path mx = write_calibration_matrix(dir);
    const fs::path meas = dir / "m.csv";
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n"
                        << "straight_v030,X,-200,N,,synthetic,\nturn_r10_v020,X,-60,N,,synthetic,\n";
    // One straight resistance for two factors: refused, nothing written (the turn's X is a
    // prediction, not a fit case).
    const fs::path out = dir / "out";
    result r = run("calibrate --measured " + meas.string() + " --matrix " + mx.string() +
                   " --fit breaking_factor,buoyancy_factor -o " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(
        r.output,
        "ihi: calibrate: 1 straight-ahead resistance measurement (quantity X of a straight case) among the selected "
        "cases "
        "cannot determine 2 factors (breaking_factor, buoyancy_factor): at least as many cases as factors are needed; "
        "nothing written\n");
    EXPECT_FALSE(fs::exists(out));
    r = run("calibrate --measured " + meas.string() + " --matrix " + mx.string() +
            " --fit breaking_factor,friction -o " + out.string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(r.output,
              "ihi: calibrate: --fit: 'friction' is not a factor that can be fitted (allowed: breaking_factor, "
              "clearing_factor, "
              "buoyancy_factor)\n");
    EXPECT_FALSE(fs::exists(out));
    // A resistance twenty times the model's breaking wants breaking_factor far above 10: it
    // stops at its bound, and the report says so.
    const double x = resistance_of(mx / "straight_v030.toml", 1.0, 1.0);
    std::ofstream(meas) << "case_id,quantity,value,unit,uncertainty,source,tolerance_pct\n"
                        << fmt::format("straight_v030,X,{:.17g},N,,synthetic,\n", 40.0 * x);
    r = run("calibrate --measured " + meas.string() + " --matrix " + mx.string() + " --cases straight_v030 -o " +
            out.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("breaking_factor = 10 (at its upper bound 10)"), std::string::npos) << r.output;
    const nlohmann::json j = nlohmann::json::parse(slurp(out / "calibration.json"));
    EXPECT_EQ(j["factors"][0]["value"].get<double>(), 10.0);
    EXPECT_EQ(j["factors"][0]["at_bound"], "upper");
    EXPECT_TRUE(j["factors"][0]["standard_error"].is_null());
    EXPECT_NE(slurp(out / "calibration.md").find("**at its upper bound**"), std::string::npos);
    EXPECT_NE(slurp(out / "calibrated_options.toml").find("breaking_factor = 10  # at its upper bound"),
              std::string::npos);
    // Deterministic: one thread or all cores, the same bytes (calibration.md names its own folder).
    r = run("calibrate --measured " + meas.string() + " --matrix " + mx.string() + " --cases straight_v030 -j 1 -o " +
            (dir / "out1").string());
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"calibration.json", "calibrated_options.toml"})
        EXPECT_EQ(slurp(out / f), slurp(dir / "out1" / f)) << f;
    // ihi validate applies the file to every case (before any --set).
    r = run("validate --quick --no-checks --cases straight_v030 --matrix " + mx.string() + " --options " +
            (out / "calibrated_options.toml").string() + " -o " + (dir / "val").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const nlohmann::json vs = nlohmann::json::parse(slurp(dir / "val" / "runs" / "straight_v030" / "summary.json"));
    EXPECT_EQ(vs["options"]["breaking_factor"].get<double>(), 10.0);
    // A bad options file names file, line and key.
    std::ofstream(dir / "bad.toml") << "[options]\nbreaking_factor = 1.2\nclearing_factor = -3.0\n";
    r = run("run " + (mx / "straight_v030.toml").string() + " --options " + (dir / "bad.toml").string() + " -o " +
            (dir / "run").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(r.output, "ihi: --options: " + (dir / "bad.toml").string() +
                            ":3:19: options.clearing_factor: -3 is out of range (allowed: [0, 100])\n");
}
