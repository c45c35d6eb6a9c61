/* The C ABI exercised from C (C99). Exit code 0 = pass; prints "N passed, M failed". */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ihi/c/ihi.h"

static int passed = 0, failed = 0;
#define CHECK(cond)                                                             \
    do {                                                                        \
        if (cond) {                                                             \
            ++passed;                                                           \
        } else {                                                                \
            ++failed;                                                           \
            fprintf(stderr, "%s:%d: CHECK(%s) failed (last error: %s)\n", __FILE__, __LINE__, #cond, \
                    ihi_last_error_message());                                  \
        }                                                                       \
    } while (0)

int main(void) {
    const char* scenario = IHI_SOURCE_DIR "/validation/terry_fox/straight_v030.toml";

    /* version */
    CHECK(strlen(ihi_version()) > 0);
    CHECK(ihi_c_api_version() == IHI_C_API_VERSION);

    /* errors: missing file, null arguments, uninitialised structs */
    ihi_model* model = NULL;
    CHECK(ihi_model_create_from_scenario("/nonexistent/s.toml", &model) == IHI_ERR_IO);
    CHECK(strstr(ihi_last_error_message(), "/nonexistent/s.toml") != NULL);
    CHECK(model == NULL);
    CHECK(ihi_model_create_from_scenario(NULL, &model) == IHI_ERR_INVALID_ARGUMENT);

    CHECK(ihi_model_create_from_scenario(scenario, &model) == IHI_OK);
    CHECK(model != NULL);
    CHECK(strlen(ihi_last_error_message()) == 0);
    double dt = 0.0;
    CHECK(ihi_model_dt(model, &dt) == IHI_OK && fabs(dt - 0.01) < 1e-15);

    ihi_ship_state raw;
    memset(&raw, 0, sizeof raw);
    ihi_sim* bad = NULL;
    CHECK(ihi_sim_create_host_driven(model, &raw, &bad) == IHI_ERR_INVALID_ARGUMENT);
    CHECK(strstr(ihi_last_error_message(), "ihi_sim_create_host_driven: ship state not initialised with ihi_default_ship_state()") != NULL);

    /* mode 1: the scenario's straight run, 20 s */
    ihi_sim* a = NULL;
    CHECK(ihi_sim_create_prescribed(model, &a) == IHI_OK);
    CHECK(ihi_sim_step(a, 2000) == IHI_OK);
    ihi_ship_state sa = ihi_default_ship_state();
    ihi_loads la = ihi_default_loads();
    CHECK(ihi_sim_get_ship_state(a, &sa) == IHI_OK && fabs(sa.x - 6.0) < 1e-9);
    CHECK(ihi_sim_get_loads(a, &la) == IHI_OK && la.X < 0.0 && la.n_contact > 0);
    CHECK(fabs(la.X - (la.X_breaking + la.X_clearing + la.X_buoyancy)) < 1e-9);
    double t = 0.0;
    CHECK(ihi_sim_time(a, &t) == IHI_OK && fabs(t - 20.0) < 1e-12);

    /* mode 2: the host drives the same motion step by step and gets the same loads */
    ihi_ship_state s = ihi_default_ship_state();
    s.u = 0.3;
    ihi_sim* b = NULL;
    CHECK(ihi_sim_create_host_driven(model, &s, &b) == IHI_OK);
    for (int k = 1; k <= 2000; ++k) {
        s.x = 0.3 * (k * 0.01);
        if (ihi_sim_set_ship_state(b, &s) != IHI_OK || ihi_sim_step(b, 1) != IHI_OK) {
            ++failed;
            break;
        }
    }
    ihi_loads lb = ihi_default_loads();
    CHECK(ihi_sim_get_loads(b, &lb) == IHI_OK);
    CHECK(fabs(lb.X - la.X) <= 1e-9 * fabs(la.X));
    CHECK(ihi_sim_set_ship_state(a, &s) == IHI_ERR_ILLEGAL_STATE); /* a follows its manoeuvre */

    /* a non-finite state is a simulation error; the simulation then refuses further steps */
    s.x = NAN;
    CHECK(ihi_sim_set_ship_state(b, &s) == IHI_OK);
    CHECK(ihi_sim_step(b, 1) == IHI_ERR_SIMULATION);
    CHECK(strstr(ihi_last_error_message(), "non-finite") != NULL);
    CHECK(ihi_sim_step(b, 1) == IHI_ERR_ILLEGAL_STATE);

    /* save / restore: 200 steps, save, 200 more; restore, 200 -> the same loads, bit for bit */
    {
        ihi_sim* c = NULL;
        ihi_sim_state* saved = NULL;
        ihi_loads l1 = ihi_default_loads(), l2 = ihi_default_loads();
        double t = 0.0;
        CHECK(ihi_sim_create_prescribed(model, &c) == IHI_OK);
        CHECK(ihi_sim_step(c, 200) == IHI_OK);
        CHECK(ihi_sim_save_state(c, &saved) == IHI_OK);
        CHECK(saved != NULL);
        CHECK(ihi_sim_step(c, 200) == IHI_OK);
        CHECK(ihi_sim_get_loads(c, &l1) == IHI_OK);
        CHECK(ihi_sim_restore_state(c, saved) == IHI_OK);
        CHECK(ihi_sim_time(c, &t) == IHI_OK);
        CHECK(fabs(t - 2.0) < 1e-12);
        CHECK(ihi_sim_step(c, 200) == IHI_OK);
        CHECK(ihi_sim_get_loads(c, &l2) == IHI_OK);
        CHECK(memcmp(&l1, &l2, sizeof l1) == 0);
        CHECK(ihi_sim_restore_state(c, NULL) == IHI_ERR_INVALID_ARGUMENT);
        CHECK(ihi_sim_restore_state(b, saved) == IHI_ERR_INVALID_INPUT); /* another motion */
        CHECK(ihi_sim_state_destroy(saved) == IHI_OK);
        CHECK(ihi_sim_state_destroy(NULL) == IHI_OK);
        CHECK(ihi_sim_destroy(c) == IHI_OK);
    }

    CHECK(ihi_sim_destroy(a) == IHI_OK);
    CHECK(ihi_sim_destroy(b) == IHI_OK);
    CHECK(ihi_model_destroy(model) == IHI_OK);
    CHECK(ihi_sim_destroy(NULL) == IHI_OK);

    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
