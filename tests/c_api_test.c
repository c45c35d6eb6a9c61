/* The C ABI exercised from C (C99). Exit code 0 = pass; prints "N passed, M failed". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

    /* warnings: every kind has a name; a plain straight run raises none */
    CHECK(ihi_warning_kinds() == IHI_WARNING_KINDS);
    for (int w = 0; w < ihi_warning_kinds(); ++w) {
        const char* name = NULL;
        int64_t count = -1;
        CHECK(ihi_sim_get_warning(a, w, &name, &count) == IHI_OK);
        CHECK(name != NULL && strlen(name) > 0);
        CHECK(count == 0);
        CHECK(ihi_sim_get_warning(a, w, NULL, NULL) == IHI_OK);
    }
    {
        const char* name = NULL;
        int64_t count = 0;
        CHECK(ihi_sim_get_warning(a, 0, &name, &count) == IHI_OK && strcmp(name, "crossings_truncated") == 0);
        CHECK(ihi_sim_get_warning(a, IHI_WARNING_KINDS, &name, &count) == IHI_ERR_INVALID_ARGUMENT);
        CHECK(strstr(ihi_last_error_message(), "ihi_sim_get_warning: index 5 is out of range (allowed: 0 .. 4)") !=
              NULL);
        CHECK(ihi_sim_get_warning(a, -1, &name, &count) == IHI_ERR_INVALID_ARGUMENT);
        CHECK(ihi_sim_get_warning(NULL, 0, &name, &count) == IHI_ERR_INVALID_ARGUMENT);
    }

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

    /* a non-finite or jumping host state is refused with a message naming the C function; the
     * simulation stays usable (it dead-reckons from its last state) */
    {
        ihi_ship_state bad = s;
        bad.x = NAN;
        CHECK(ihi_sim_set_ship_state(b, &bad) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "ihi_sim_set_ship_state: non-finite") != NULL);
        bad = s;
        bad.x += 50.0;
        CHECK(ihi_sim_set_ship_state(b, &bad) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "more than one segment") != NULL);
        bad = s;
        bad.psi = 1e6;
        CHECK(ihi_sim_set_ship_state(b, &bad) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "psi") != NULL);
        CHECK(ihi_sim_step(b, 1) == IHI_OK);
    }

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
        /* through bytes into a second simulation of the same model: the same loads */
        {
            size_t n = 0;
            CHECK(ihi_sim_state_size(saved, &n) == IHI_OK);
            CHECK(n > 100);
            unsigned char* buf = (unsigned char*)malloc(n);
            CHECK(ihi_sim_state_write(saved, buf, n - 1) == IHI_ERR_INVALID_ARGUMENT);
            CHECK(strstr(ihi_last_error_message(), "ihi_sim_state_write: buffer of") != NULL);
            CHECK(ihi_sim_state_write(saved, buf, n) == IHI_OK);
            ihi_sim* d = NULL;
            ihi_sim_state* back = NULL;
            ihi_loads l3 = ihi_default_loads();
            CHECK(ihi_sim_create_prescribed(model, &d) == IHI_OK);
            CHECK(ihi_sim_state_read(d, buf, n / 2, &back) == IHI_ERR_INVALID_INPUT);
            CHECK(strstr(ihi_last_error_message(), "ihi_sim_state_read: saved state: the bytes are truncated") != NULL);
            CHECK(ihi_sim_state_read(d, buf, n, &back) == IHI_OK);
            CHECK(ihi_sim_restore_state(d, back) == IHI_OK);
            CHECK(ihi_sim_step(d, 200) == IHI_OK);
            CHECK(ihi_sim_get_loads(d, &l3) == IHI_OK);
            CHECK(memcmp(&l1, &l3, sizeof l1) == 0);
            CHECK(ihi_sim_state_destroy(back) == IHI_OK);
            CHECK(ihi_sim_destroy(d) == IHI_OK);
            free(buf);
        }
        CHECK(ihi_sim_restore_state(b, saved) == IHI_ERR_INVALID_INPUT); /* another motion */
        CHECK(ihi_sim_state_destroy(saved) == IHI_OK);
        CHECK(ihi_sim_state_destroy(NULL) == IHI_OK);
        CHECK(ihi_sim_destroy(c) == IHI_OK);
    }

    /* Free manoeuvres: none on a model without dynamics; controls only on a free simulation. */
    {
        ihi_ship_state s0 = ihi_default_ship_state();
        ihi_controls c0 = ihi_default_controls();
        ihi_sim* f = NULL;
        CHECK(ihi_sim_create_free(model, &s0, &c0, &f) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "dynamics") != NULL);
        CHECK(f == NULL);
        CHECK(ihi_sim_set_controls(a, &c0) == IHI_ERR_ILLEGAL_STATE);
        CHECK(strstr(ihi_last_error_message(), "ihi_sim_set_controls: not a free manoeuvre") != NULL);
        CHECK(ihi_sim_get_actuators(a, &c0) == IHI_ERR_ILLEGAL_STATE); /* the same misuse, the same code */
        CHECK(strstr(ihi_last_error_message(), "ihi_sim_get_actuators: not a free manoeuvre") != NULL);
        ihi_controls raw_c;
        memset(&raw_c, 0, sizeof raw_c);
        CHECK(ihi_sim_set_controls(a, &raw_c) == IHI_ERR_INVALID_ARGUMENT);

        ihi_model* kv = NULL;
        CHECK(ihi_model_create_from_scenario(IHI_SOURCE_DIR "/validation/kvlcc2/zigzag_10_10_stbd.toml", &kv) == IHI_OK);
        /* the scenario's control law (zig-zag) through the prescribed entry point */
        ihi_sim* z = NULL;
        CHECK(ihi_sim_create_prescribed(kv, &z) == IHI_OK);
        CHECK(ihi_sim_step(z, 200) == IHI_OK); /* 10 s at dt 0.05 */
        ihi_controls act = ihi_default_controls();
        CHECK(ihi_sim_get_actuators(z, &act) == IHI_OK);
        CHECK(fabs(act.rudder - 10.0 * 3.14159265358979323846 / 180.0) < 1e-12); /* before the first reversal */
        CHECK(ihi_sim_set_controls(z, &act) == IHI_ERR_ILLEGAL_STATE);          /* it follows its law */
        /* host-driven: a 0.2 rad starboard order turns the ship to starboard */
        s0.u = 1.179;
        c0.propeller_rate = 11.85;
        CHECK(ihi_sim_create_free(kv, &s0, &c0, &f) == IHI_OK);
        c0.rudder = 0.2;
        CHECK(ihi_sim_set_controls(f, &c0) == IHI_OK);
        CHECK(ihi_sim_step(f, 400) == IHI_OK);
        ihi_ship_state sf = ihi_default_ship_state();
        CHECK(ihi_sim_get_ship_state(f, &sf) == IHI_OK);
        CHECK(sf.r > 0.0 && sf.psi > 0.1 && sf.y > 0.0);
        /* save / restore continue bit-identically in free mode too */
        ihi_sim_state* st = NULL;
        ihi_ship_state e1 = ihi_default_ship_state(), e2 = ihi_default_ship_state();
        CHECK(ihi_sim_save_state(f, &st) == IHI_OK);
        CHECK(ihi_sim_step(f, 100) == IHI_OK);
        CHECK(ihi_sim_get_ship_state(f, &e1) == IHI_OK);
        CHECK(ihi_sim_restore_state(f, st) == IHI_OK);
        CHECK(ihi_sim_step(f, 100) == IHI_OK);
        CHECK(ihi_sim_get_ship_state(f, &e2) == IHI_OK);
        CHECK(memcmp(&e1, &e2, sizeof e1) == 0);
        CHECK(ihi_sim_state_destroy(st) == IHI_OK);
        CHECK(ihi_sim_destroy(f) == IHI_OK);
        CHECK(ihi_sim_destroy(z) == IHI_OK);
        CHECK(ihi_model_destroy(kv) == IHI_OK);
    }

    /* a model without a scenario file: hull + ice + dt + options; the same loads as the
     * scenario's model for the same host states, bit for bit */
    {
        ihi_model* hm = NULL;
        ihi_ice ice = ihi_default_ice();
        CHECK(ice.thickness == 0.0 && ice.friction == -1.0 && ice.preset == IHI_ICE_PRESET_AUTOMATIC);
        ice.thickness = 0.040;
        ice.flexural_strength = 31.5e3;
        const char* hull = IHI_SOURCE_DIR "/hulls/terry_fox_model.toml";
        CHECK(ihi_model_create(hull, &ice, 0.01, "segments_per_side = 100000\n", NULL, &hm) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "ihi_model_create: options:1:") != NULL);
        CHECK(strstr(ihi_last_error_message(), "segments_per_side") != NULL);
        CHECK(ihi_model_create(hull, &ice, 0.01, "", NULL, &hm) == IHI_OK);
        ihi_sim* hp = NULL;
        CHECK(ihi_sim_create_prescribed(hm, &hp) == IHI_ERR_ILLEGAL_STATE);
        CHECK(strstr(ihi_last_error_message(), "no manoeuvre") != NULL);
        ihi_ship_state h0 = ihi_default_ship_state();
        h0.u = 0.3;
        ihi_sim *h1 = NULL, *h2 = NULL;
        CHECK(ihi_sim_create_host_driven(hm, &h0, &h1) == IHI_OK);
        CHECK(ihi_sim_create_host_driven(model, &h0, &h2) == IHI_OK);
        ihi_loads g1 = ihi_default_loads(), g2 = ihi_default_loads();
        for (int k = 1; k <= 1500; ++k) {
            h0.x = 0.3 * (k * 0.01);
            CHECK(ihi_sim_set_ship_state(h1, &h0) == IHI_OK);
            CHECK(ihi_sim_set_ship_state(h2, &h0) == IHI_OK);
            CHECK(ihi_sim_step(h1, 1) == IHI_OK);
            CHECK(ihi_sim_step(h2, 1) == IHI_OK);
        }
        CHECK(ihi_sim_get_loads(h1, &g1) == IHI_OK && ihi_sim_get_loads(h2, &g2) == IHI_OK);
        CHECK(memcmp(&g1, &g2, sizeof g1) == 0 && g1.X < 0.0);
        /* the ice in use, completed (model ice at 1:21.8), and changing it between steps */
        ihi_ice now = ihi_default_ice();
        CHECK(ihi_sim_get_ice(h1, &now) == IHI_OK);
        CHECK(now.preset == IHI_ICE_PRESET_MODEL_ICE && fabs(now.elastic_modulus - 2000.0 * 31.5e3) < 1e-6 && now.friction == 0.01);
        CHECK(ihi_sim_set_ice(h1, &now) == IHI_OK); /* the same ice: nothing changes */
        ihi_ice thick = now;
        thick.thickness = -1.0;
        CHECK(ihi_sim_set_ice(h1, &thick) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "ihi_sim_set_ice: ice: thickness") != NULL);
        thick.thickness = 0.060;
        CHECK(ihi_sim_set_ice(h2, &thick) == IHI_OK);
        h0.x += 0.003;
        CHECK(ihi_sim_set_ship_state(h1, &h0) == IHI_OK && ihi_sim_step(h1, 1) == IHI_OK);
        CHECK(ihi_sim_set_ship_state(h2, &h0) == IHI_OK && ihi_sim_step(h2, 1) == IHI_OK);
        CHECK(ihi_sim_get_loads(h1, &g1) == IHI_OK && ihi_sim_get_loads(h2, &g2) == IHI_OK);
        CHECK(g2.X_breaking < g1.X_breaking); /* thicker ice breaks harder at once */
        { /* the ice at a point (C API 8): uniform ice is the current ice everywhere */
            ihi_ice at;
            CHECK(ihi_sim_get_ice_at(h2, 5.0, -3.0, &at) == IHI_OK && at.thickness == 0.060);
            CHECK(ihi_sim_get_ice_at(h2, NAN, 0.0, &at) == IHI_ERR_INVALID_INPUT);
            CHECK(ihi_sim_get_ice_at(h2, 0.0, 0.0, NULL) == IHI_ERR_INVALID_ARGUMENT);
        }
        /* drifting ice (C API 6): the ice keeps its place and moves on at the set velocity */
        double dvx = 1.0, dvy = 1.0, ddx = 1.0, ddy = 1.0;
        CHECK(ihi_sim_get_ice_drift(h1, &dvx, &dvy, &ddx, &ddy) == IHI_OK && dvx == 0.0 && dvy == 0.0 && ddx == 0.0 && ddy == 0.0);
        CHECK(ihi_sim_set_ice_drift(h1, -0.1, 0.0) == IHI_OK);
        CHECK(ihi_sim_set_ship_state(h1, &h0) == IHI_OK && ihi_sim_step(h1, 10) == IHI_OK);
        CHECK(ihi_sim_get_ice_drift(h1, &dvx, NULL, &ddx, NULL) == IHI_OK && dvx == -0.1 && fabs(ddx - (-0.1 * 10 * 0.01)) < 1e-12);
        CHECK(ihi_sim_set_ice_drift(h1, HUGE_VAL, 0.0) == IHI_ERR_INVALID_INPUT);
        CHECK(strstr(ihi_last_error_message(), "ihi_sim_set_ice_drift") != NULL);
        /* the channel near the ship, for drawing */
        size_t np = 0, nr = 0;
        CHECK(ihi_sim_get_channel(h1, h0.x, h0.y, 3.0, NULL, 0, NULL, 0, &np, &nr) == IHI_OK);
        CHECK(np >= 4 && nr >= 1);
        double* xy = (double*)malloc(2 * np * sizeof(double));
        int32_t* lens = (int32_t*)malloc(nr * sizeof(int32_t));
        CHECK(ihi_sim_get_channel(h1, h0.x, h0.y, 3.0, xy, np - 1, lens, nr, &np, &nr) == IHI_ERR_INVALID_ARGUMENT);
        CHECK(ihi_sim_get_channel(h1, h0.x, h0.y, 3.0, xy, np, lens, nr, &np, &nr) == IHI_OK);
        {
            size_t total = 0, r;
            int inside = 0;
            for (r = 0; r < nr; ++r) total += (size_t)abs(lens[r]);
            CHECK(total == np && lens[0] > 0);
            /* the centre of mass (on the track) lies in a channel piece: crossing-number test */
            {
                size_t at = 0;
                for (r = 0; r < nr; ++r) {
                    const size_t n = (size_t)abs(lens[r]);
                    size_t i, j;
                    for (i = 0, j = n - 1; i < n; j = i++) {
                        const double xi = xy[2 * (at + i)], yi = xy[2 * (at + i) + 1], xj = xy[2 * (at + j)], yj = xy[2 * (at + j) + 1];
                        if ((yi > 0.0) != (yj > 0.0) && h0.x < (xj - xi) * (0.0 - yi) / (yj - yi) + xi) inside = !inside;
                    }
                    at += n;
                }
            }
            CHECK(inside);
        }
        free(xy);
        free(lens);
        /* the channel saved as a channel.json (C API 7): the file has the channel and the step */
        {
            char path[256];
            snprintf(path, sizeof path, "%s/ihi_c_api_channel-%ld.json", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp",
                     (long)getpid());
            CHECK(ihi_sim_save_channel(h1, path) == IHI_OK);
            FILE* f = fopen(path, "rb");
            CHECK(f != NULL);
            if (f) {
                static char buf[1 << 16];
                const size_t n = fread(buf, 1, sizeof buf - 1, f);
                buf[n] = '\0';
                fclose(f);
                CHECK(strstr(buf, "\"channel\"") != NULL && strstr(buf, "\"step\"") != NULL &&
                      strstr(buf, "\"t_s\"") != NULL);
            }
            remove(path);
            CHECK(ihi_sim_save_channel(h1, "/nonexistent-ihi-dir/channel.json") == IHI_ERR_IO);
            CHECK(strstr(ihi_last_error_message(), "ihi_sim_save_channel: /nonexistent-ihi-dir/channel.json") != NULL);
            CHECK(ihi_sim_save_channel(h1, NULL) == IHI_ERR_INVALID_ARGUMENT);
        }
        CHECK(ihi_sim_destroy(h1) == IHI_OK && ihi_sim_destroy(h2) == IHI_OK);
        CHECK(ihi_model_destroy(hm) == IHI_OK);
        /* a scenario file without [manoeuvre]: a host-driven model */
        CHECK(ihi_model_create_from_scenario(IHI_SOURCE_DIR "/tests/data/host_only.toml", &hm) == IHI_OK);
        CHECK(ihi_sim_create_host_driven(hm, &h0, &h1) == IHI_OK);
        CHECK(ihi_sim_destroy(h1) == IHI_OK && ihi_model_destroy(hm) == IHI_OK);
    }

    /* smoothed loads: a trailing moving mean over 0.05 s of 0.01 s steps = 5 steps. A step of X
     * from 0 to 10 N at push 2 gives 0, 0, 10/3, 20/4, 30/5, 40/5, 10, 10 (the mean of the pushes
     * there are until 5 are in); the raw loads stay as they were. */
    {
        ihi_smoother* sm = NULL;
        int64_t steps = 0;
        CHECK(ihi_smoother_create(0.05, 0.01, &sm) == IHI_OK && sm != NULL);
        CHECK(ihi_smoother_window_steps(sm, &steps) == IHI_OK && steps == 5);
        const double want[8] = {0.0, 0.0, 10.0 / 3.0, 5.0, 6.0, 8.0, 10.0, 10.0};
        for (int k = 0; k < 8; ++k) {
            ihi_loads raw = ihi_default_loads(), out = ihi_default_loads();
            raw.X = k >= 2 ? 10.0 : 0.0;
            raw.n_contact = 7;
            CHECK(ihi_smoother_push(sm, &raw, &out) == IHI_OK);
            CHECK(fabs(out.X - want[k]) <= 1e-12 && out.n_contact == 7 && raw.X == (k >= 2 ? 10.0 : 0.0));
        }
        CHECK(ihi_smoother_destroy(sm) == IHI_OK);
        /* on a running simulation: over 3 steps, the mean of the last three raw totals */
        CHECK(ihi_smoother_create(0.03, 0.01, &sm) == IHI_OK);
        double last[3] = {0, 0, 0};
        for (int k = 0; k < 6; ++k) {
            ihi_loads raw = ihi_default_loads(), out = ihi_default_loads();
            CHECK(ihi_sim_step(a, 1) == IHI_OK && ihi_sim_get_loads(a, &raw) == IHI_OK);
            last[k % 3] = raw.X;
            CHECK(ihi_smoother_push(sm, &raw, &out) == IHI_OK);
            if (k >= 2) CHECK(fabs(out.X - (last[0] + last[1] + last[2]) / 3.0) <= 1e-12 * fabs(raw.X));
        }
        CHECK(ihi_smoother_destroy(sm) == IHI_OK);
        sm = NULL;
        CHECK(ihi_smoother_create(-1.0, 0.01, &sm) == IHI_ERR_INVALID_INPUT && sm == NULL);
        CHECK(strstr(ihi_last_error_message(), "smoothing_s") != NULL);
        CHECK(ihi_smoother_push(NULL, NULL, NULL) == IHI_ERR_INVALID_ARGUMENT);
    }

    CHECK(ihi_sim_destroy(a) == IHI_OK);
    CHECK(ihi_sim_destroy(b) == IHI_OK);
    CHECK(ihi_model_destroy(model) == IHI_OK);
    CHECK(ihi_sim_destroy(NULL) == IHI_OK);

    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
