// A vendor's C++ program: builds a model in code from an installed hull file and steps it.
#include <cmath>
#include <cstdio>

#include "ihi/ihi.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: consumer_cpp HULL.toml\n");
        return 2;
    }
    ihi::model_def def;
    def.hull = ihi::load_hull(argv[1]);
    def.ice.thickness = 0.04;
    def.ice.flexural_strength = 31.5e3;
    def.dt = 0.01;
    auto model = ihi::make_model(def);
    ihi::simulation sim(model, ihi::make_straight(0.3));
    for (int k = 0; k < 300; ++k) sim.step();
    const double X = sim.forces().total.X;
    std::printf("ihi %s: X = %.3f N after %lld steps\n", ihi::library_version(), X, static_cast<long long>(sim.step_index()));
    return std::isfinite(X) && X < 0.0 ? 0 : 1;
}
