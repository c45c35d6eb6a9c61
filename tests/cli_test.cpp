// The ihi executable: exit codes, one-line errors, nothing left behind on failure.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "support.hpp"

namespace fs = std::filesystem;

namespace {
struct result {
    int code;
    std::string output;
};
result run(const std::string& args) {
    const std::string cmd = std::string(IHI_CLI_PATH) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
}  // namespace

TEST(Cli, BadInputExitsTwoWithOneLineAndNoOutput) {
    const fs::path dir = fs::temp_directory_path() / "ihi_cli_bad";
    fs::remove_all(dir);
    fs::create_directories(dir);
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
    fs::remove_all(dir);
}

TEST(Cli, RunWritesTheOutputDirectory) {
    const fs::path dir = fs::temp_directory_path() / "ihi_cli_run";
    fs::remove_all(dir);
    fs::create_directories(dir);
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
    fs::remove_all(dir);
}

TEST(Cli, HullGenerateAndCheck) {
    const fs::path out = fs::temp_directory_path() / "ihi_cli_hull.toml";
    const result g = run("hull generate " + ihi::test::source_path("hulls/terry_fox.params.toml") + " --scale-ratio 21.8 -o " + out.string());
    EXPECT_EQ(g.code, 0) << g.output;
    const result c = run("hull check " + out.string());
    EXPECT_EQ(c.code, 0) << c.output;
    EXPECT_NE(c.output.find("ok"), std::string::npos);
    fs::remove(out);
}

TEST(Cli, RefusesToReplaceWhatIsNotARunDirectory) {
    const fs::path dir = fs::temp_directory_path() / "ihi_cli_refuse";
    fs::remove_all(dir);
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
    fs::remove_all(dir);
}

TEST(Cli, InterruptedRunLeavesNoOutput) {
    const fs::path dir = fs::temp_directory_path() / "ihi_cli_sigint";
    fs::remove_all(dir);
    fs::create_directories(dir);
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
    fs::remove_all(dir);
}

TEST(Cli, UnwritableDestinationIsAClearError) {
    const fs::path dir = fs::temp_directory_path() / "ihi_cli_unwritable";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "a_file") << "x";
    const fs::path scen = dir / "s.toml";
    std::ofstream(scen) << "[ship]\nhull = \"" << ihi::test::source_path("hulls/terry_fox_model.toml")
                        << "\"\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 21\n[simulation]\ndt = 0.01\n[output]\nsteady_from = 20\n";
    const result r = run("run " + scen.string() + " -o " + (dir / "a_file" / "out").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot create the output's parent directory"), std::string::npos) << r.output;
    fs::remove_all(dir);
}
