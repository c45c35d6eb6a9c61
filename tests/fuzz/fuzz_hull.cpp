#include "fuzz_support.hpp"
#include "ihi/ihi.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string p = fuzz::write_input("hull.toml", data, size);
    try {
        const ihi::hull_def h = ihi::load_hull(p);
        ihi::model_def d;
        d.hull = h;
        d.options.segments_per_side = 16;
        (void)ihi::make_model(d);
    } catch (const ihi::error&) {
    }
    return 0;
}
