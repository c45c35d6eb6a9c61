// Imported hulls in runs (the CLI commands: cli_test.cpp) (hulls/README.md, "Importing a hull").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;
namespace fs = std::filesystem;

TEST(HullImportRun, RoundTripGivesTheStraightAheadResistanceWithinTwoPercent) {
    // export-mesh of the Terry Fox-like hull, imported at the model draught, gives the generated
    // model's straight-ahead ice resistance (mean X over the steady window) within 2 %, by either
    // route to the 1:21.8 model: (a) a mesh at model scale that says so (--source-scale-ratio),
    // (b) the full-scale mesh scaled down (--scale-ratio). Both write scale_ratio 21.8, so the run
    // takes the same (model-ice) defaults as the generated hull.
    const fs::path dir = test::test_dir("x");
    const double lambda = 21.8;
    hull_params p = load_hull_params(test::source_path("hulls/terry_fox.params.toml"));
    const scenario ref = test::straight_scenario(0.3, 40.0, 20.0);
    const run_result a = run_scenario(ref);
    ASSERT_LT(a.total.X.mean, 0.0);
    for (const bool model_scale_mesh : {true, false}) {
        p.scale = model_scale_mesh ? 1.0 / lambda : 1.0;
        write_stl(parametric_hull_surface(p), (dir / "hull.stl").string());
        hull_import_options o;
        o.draught = p.draught * p.scale;
        (model_scale_mesh ? o.source_scale_ratio : o.scale_ratio) = lambda;
        const hull_import_result r = import_hull_mesh((dir / "hull.stl").string(), o);
        EXPECT_NEAR(1.0 / r.hull.scale, lambda, 1e-12);
        EXPECT_NEAR(r.hull.length, ref.model.hull.length, 0.005 * ref.model.hull.length);
        scenario imp = ref;
        imp.model.hull = r.hull;
        const run_result b = run_scenario(imp);
        EXPECT_NEAR(b.total.X.mean, a.total.X.mean, 0.02 * std::abs(a.total.X.mean))
            << (model_scale_mesh ? "model-scale mesh: " : "full-scale mesh: ") << "imported " << b.total.X.mean
            << " N, generated " << a.total.X.mean << " N";
    }
}
