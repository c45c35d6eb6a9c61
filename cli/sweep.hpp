#pragma once
#include <string>
#include <vector>

namespace CLI {
class App;
}

/// `ihi sweep SWEEP.toml -o DIR [--shard I/N]` and `ihi sweep merge DIR... [-o FILE]`.
struct sweep_command {
    CLI::App* cmd = nullptr;    ///< `ihi sweep`
    CLI::App* merge = nullptr;  ///< `ihi sweep merge`
    std::string file, out, shard = "1/1";
    int jobs = 0;
    bool restart = false;  ///< --restart: discard finished cases, run all
    bool quiet = false;    ///< -q: no progress lines
    std::vector<std::string> dirs;
    std::string merged;  ///< merge output; empty = stdout
};
/// Adds the subcommands to `app`.
void register_sweep(CLI::App& app, sweep_command& c);
/// Runs whichever of them was given.
int run_sweep_command(const sweep_command& c);
