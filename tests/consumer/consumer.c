/* A vendor's C program against libihi_c: a scenario, stepped by the host. */
#include <stdio.h>

#include "ihi/c/ihi.h"

int main(int argc, char** argv) {
    ihi_model* model = NULL;
    ihi_sim* sim = NULL;
    ihi_loads loads = ihi_default_loads();
    if (argc != 2) {
        fprintf(stderr, "usage: consumer_c SCENARIO.toml\n");
        return 2;
    }
    if (ihi_model_create_from_scenario(argv[1], &model) != IHI_OK || ihi_sim_create_prescribed(model, &sim) != IHI_OK ||
        ihi_sim_step(sim, 300) != IHI_OK || ihi_sim_get_loads(sim, &loads) != IHI_OK) {
        fprintf(stderr, "consumer_c: %s\n", ihi_last_error_message());
        return 1;
    }
    printf("ihi %s (C ABI): X = %.3f N\n", ihi_version(), loads.X);
    ihi_sim_destroy(sim);
    ihi_model_destroy(model);
    return loads.X < 0.0 ? 0 : 1;
}
