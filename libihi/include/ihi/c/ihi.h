/* ihi C ABI (C99; includes only <stddef.h> and <stdint.h>).
 *
 * Opaque handles; every call returns an ihi_status; on failure ihi_last_error_message() gives a
 * one-line message (thread-local, valid until the next ihi call on the same thread). No C++
 * exception crosses this boundary. Units SI (m, s, kg, N, N m, rad); frames as in CONVENTIONS.md.
 * Structs must be initialised with their ihi_default_*() function (a hidden cookie is checked).
 */
#ifndef IHI_C_IHI_H
#define IHI_C_IHI_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define IHI_C_API __declspec(dllexport)
#else
#define IHI_C_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define IHI_C_API_VERSION 8

typedef enum ihi_status {
    IHI_OK = 0,
    IHI_ERR_INVALID_INPUT = 1,    /* bad file, field or argument */
    IHI_ERR_GEOMETRY = 2,         /* degenerate geometry, failed Boolean operation */
    IHI_ERR_SIMULATION = 3,       /* non-finite state or loads; the simulation refuses further steps */
    IHI_ERR_IO = 4,               /* a file could not be read or written */
    IHI_ERR_ILLEGAL_STATE = 5,    /* wrong call order, poisoned simulation */
    IHI_ERR_INTERRUPTED = 6,
    IHI_ERR_INVALID_ARGUMENT = 7, /* null pointer, uninitialised struct */
    IHI_ERR_INTERNAL = 99
} ihi_status;

typedef struct ihi_model ihi_model; /* validated, immutable; may be shared by simulations */
typedef struct ihi_sim ihi_sim;     /* one run; not thread-safe itself */
typedef struct ihi_sim_state ihi_sim_state; /* a saved simulation state (immutable) */

/* Pose of the centre of mass (earth frame) and body velocities. */
typedef struct ihi_ship_state {
    double x, y, psi;  /* [m], [m], heading [rad], bow to starboard positive */
    double u, v, r;    /* surge [m/s], sway [m/s] (starboard), yaw rate [rad/s] */
    uint32_t cookie_;  /* set by ihi_default_ship_state(); do not touch */
} ihi_ship_state;

/* Ice loads on the hull, body axes about the centre of mass. */
typedef struct ihi_loads {
    double X_breaking, Y_breaking, N_breaking;
    double X_clearing, Y_clearing, N_clearing;
    double X_buoyancy, Y_buoyancy, N_buoyancy;
    double X, Y, N;           /* totals [N], [N], [N m] */
    double contact_length;    /* [m] */
    int32_t n_contact;        /* segments in contact */
    uint32_t cookie_;
} ihi_loads;

/* Free manoeuvres: actuator orders, or (from ihi_sim_get_actuators) the actual rudder angle and
 * propeller rate. Applied to every rudder and every propeller of the dynamics file alike. */
typedef struct ihi_controls {
    double rudder;          /* rudder angle [rad], starboard positive (turns the ship to starboard) */
    double propeller_rate;  /* propeller revolutions [1/s] (rev/s), ahead positive */
    uint32_t cookie_;
} ihi_controls;

/* Level-ice properties (SI). From ihi_default_ice(): every value "derived" (0, or -1 for the
 * friction) and preset IHI_ICE_PRESET_AUTOMATIC, completed by the model as the scenario reader
 * does: automatic = model ice for a model-scale hull, sea ice for a full-scale one; thickness and
 * flexural strength default to the Terry Fox tank ice (40 mm, 31.5 kPa at 1:21.8) Froude-scaled
 * to the hull (docs/scenarios.md "Ice: presets and scale-aware defaults", docs/model.md §8). */
typedef enum ihi_ice_preset { IHI_ICE_PRESET_AUTOMATIC = 0, IHI_ICE_PRESET_MODEL_ICE = 1, IHI_ICE_PRESET_SEA_ICE = 2 } ihi_ice_preset;
typedef struct ihi_ice {
    double thickness;          /* h [m]; 0 = derived */
    double flexural_strength;  /* sigma_f [Pa]; 0 = derived */
    double crushing_strength;  /* sigma_c [Pa]; 0 = from the preset */
    double shear_strength;     /* tau_s [Pa]; 0 = from the preset */
    double elastic_modulus;    /* E [Pa]; 0 = from the preset */
    double poisson;            /* nu [-] */
    double density;            /* rho_i [kg/m^3] */
    double water_density;      /* rho_w [kg/m^3]; 0 = from the hull's scale: 1000 model, 1025 full scale */
    double friction;           /* hull-ice mu [-]; -1 = from the preset */
    int32_t preset;            /* ihi_ice_preset */
    uint32_t cookie_;
} ihi_ice;

IHI_C_API ihi_ship_state ihi_default_ship_state(void);
IHI_C_API ihi_ice ihi_default_ice(void);
IHI_C_API ihi_controls ihi_default_controls(void);
IHI_C_API ihi_loads ihi_default_loads(void);

/* Library version, e.g. "0.1.0", and the C API version (IHI_C_API_VERSION of the library). */
IHI_C_API const char* ihi_version(void);
IHI_C_API int ihi_c_api_version(void);

/* The message of the last failed call on this thread ("" if none). */
IHI_C_API const char* ihi_last_error_message(void);

/* A model from a scenario file (its hull, ice, options and dt; the manoeuvre is kept for
 * ihi_sim_create_prescribed). */
IHI_C_API ihi_status ihi_model_create_from_scenario(const char* path, ihi_model** out);
/* A model without a scenario file, for host-driven (mode 2) or free (mode 3) use: a hull file,
 * the ice (NULL = ihi_default_ice()), the time step dt [s], options as the keys of a scenario's
 * [options] table in TOML text (NULL or "" = defaults; e.g. "segments_per_side = 90\n"), and a
 * dynamics file for free use (NULL = none). Bad values: IHI_ERR_INVALID_INPUT naming the file or
 * "options" with line, column and key. ihi_sim_create_prescribed refuses such a model. */
IHI_C_API ihi_status ihi_model_create(const char* hull_path, const ihi_ice* ice, double dt, const char* options_toml,
                                      const char* dynamics_path, ihi_model** out);
IHI_C_API ihi_status ihi_model_destroy(ihi_model* model);
IHI_C_API ihi_status ihi_model_dt(const ihi_model* model, double* dt);

/* Mode 1: ihi moves the ship along the scenario's prescribed manoeuvre, or, for a free manoeuvre
 * (turning_circle, zigzag, self_propelled, controls), integrates the ship under its control law.
 * IHI_ERR_ILLEGAL_STATE for a model without a manoeuvre (ihi_model_create, or a scenario file
 * without [manoeuvre]). */
IHI_C_API ihi_status ihi_sim_create_prescribed(const ihi_model* model, ihi_sim** out);
/* Mode 2: the host sets pose and velocities before each step (ihi_sim_set_ship_state);
 * `initial` is the state at t = 0 (the ice edge is placed at its bow). */
IHI_C_API ihi_status ihi_sim_create_host_driven(const ihi_model* model, const ihi_ship_state* initial, ihi_sim** out);
/* Mode 3: a free manoeuvre driven by the host's orders (ihi_sim_set_controls): ihi integrates
 * the 3-DOF dynamics of the scenario's [ship] dynamics file under the ice loads, starting from
 * `initial` with the rudder amidships and the propellers at `initial_controls->propeller_rate`. */
IHI_C_API ihi_status ihi_sim_create_free(const ihi_model* model, const ihi_ship_state* initial,
                                         const ihi_controls* initial_controls, ihi_sim** out);
IHI_C_API ihi_status ihi_sim_destroy(ihi_sim* sim);
/* Mode 3: orders for the next steps (rate-limited and clamped to the limits of the dynamics
 * file); the actual rudder angle and propeller rate. Both return IHI_ERR_ILLEGAL_STATE on a
 * simulation that is not a free manoeuvre (and set_controls on one that follows a control law). */
IHI_C_API ihi_status ihi_sim_set_controls(ihi_sim* sim, const ihi_controls* orders);
IHI_C_API ihi_status ihi_sim_get_actuators(const ihi_sim* sim, ihi_controls* actual);

/* Advances n_steps model steps of dt each; a failed step poisons the simulation (IHI_ERR_SIMULATION
 * for non-finite values, IHI_ERR_GEOMETRY for a failed channel operation or any failure of the
 * geometry libraries or of memory; the message names the step, its time and the stage) and every
 * further step returns IHI_ERR_ILLEGAL_STATE. Mode 2: the first step takes the state set with
 * ihi_sim_set_ship_state as the ship's state at its end; every further step without a new
 * state (n_steps > 1, or steps without a call in between) advances the last state over dt at
 * its body velocities, held constant (dead reckoning: exact for a straight line or a steady
 * turn). A host at 50 Hz on a dt = 0.01 s model sets its state, then steps 2. */
IHI_C_API ihi_status ihi_sim_step(ihi_sim* sim, int64_t n_steps);
/* Mode 2: the state for the next step. Refused with IHI_ERR_INVALID_INPUT (the simulation stays
 * usable, the state is not taken): non-finite values; |psi| > 1e4 rad; a state that moves any
 * waterline point more than one mean segment length from the current state, or velocities that
 * would move it that far in one dt (ice would be skipped; a jump means a host bug; create a new
 * simulation to place the ship elsewhere). psi may be wrapped: it is unwrapped to the branch
 * nearest the current heading. IHI_ERR_ILLEGAL_STATE in modes 1 and 3. */
IHI_C_API ihi_status ihi_sim_set_ship_state(ihi_sim* sim, const ihi_ship_state* state);
IHI_C_API ihi_status ihi_sim_get_ship_state(const ihi_sim* sim, ihi_ship_state* state);
IHI_C_API ihi_status ihi_sim_get_loads(const ihi_sim* sim, ihi_loads* loads);
IHI_C_API ihi_status ihi_sim_time(const ihi_sim* sim, double* t);
/* Warnings: conditions a simulation counts instead of failing, each a numerical cap, floor or
 * fallback (e.g. "crossings_truncated": a waterline segment crossed the channel boundary more than
 * 64 times; the list and their meaning: ihi::warning in ihi/simulation.hpp). Kinds are numbered
 * 0 .. ihi_warning_kinds() - 1 (IHI_WARNING_KINDS in this header; a newer library may have more).
 * ihi_sim_get_warning gives kind `index`'s name (a static string, the key of summary.json's
 * "warnings") and how often the simulation raised it since it was created (saved and restored
 * with its state); either output may be NULL. IHI_ERR_INVALID_ARGUMENT for an index out of range. */
#define IHI_WARNING_KINDS 5
IHI_C_API int ihi_warning_kinds(void);
IHI_C_API ihi_status ihi_sim_get_warning(const ihi_sim* sim, int index, const char** name, int64_t* count);
/* The channel (open water + broken ice) near (x, y), for drawing: the stored pieces of the channel
 * tiles overlapping the square of half-side `radius` [m] around the point, earth frame. Rings:
 * ring_lengths[i] > 0 points for an outer boundary (CCW in (x, y) numbers), < 0 for a hole (CW);
 * their points follow one another in xy as x0, y0, x1, y1, ... Pieces of neighbouring tiles meet
 * along tile borders (fill them; those edges are not ice edges). Call first with xy = NULL and
 * ring_lengths = NULL to get the counts; then with buffers of at least those sizes (else
 * IHI_ERR_INVALID_ARGUMENT). n_points counts points (xy holds 2 n_points doubles). */
IHI_C_API ihi_status ihi_sim_get_channel(const ihi_sim* sim, double x, double y, double radius, double* xy, size_t xy_points_capacity,
                                         int32_t* ring_lengths, size_t rings_capacity, size_t* n_points, size_t* n_rings);
/* The ice of the next steps, in any mode (ice that changes along the run: thinner, weaker, wetter).
 * The channel already cut stays; the loads change by the physics only (setting the model's own
 * ice changes nothing, bit for bit). IHI_ERR_INVALID_INPUT for out-of-range values,
 * IHI_ERR_ILLEGAL_STATE on an open-water model. get: the ice in use, completed. */
IHI_C_API ihi_status ihi_sim_set_ice(ihi_sim* sim, const ihi_ice* ice);
IHI_C_API ihi_status ihi_sim_get_ice(const ihi_sim* sim, ihi_ice* ice);
/* The level ice at earth point (x, y) [m] at the current time (API version 8; docs/model.md
 * §2.7): the ice region there, else the ice grid or random field, else the current ice; complete.
 * IHI_ERR_INVALID_INPUT for a non-finite point. */
IHI_C_API ihi_status ihi_sim_get_ice_at(const ihi_sim* sim, double x, double y, ihi_ice* ice);
/* Drifting ice (API version 6): from the next step on the ice moves at (vx, vy) m/s in the earth
 * frame, replacing the model's drift; the channel moves with it and the loads come from the hull's
 * motion relative to the ice. IHI_ERR_INVALID_INPUT for non-finite values or speeds above 20 m/s,
 * IHI_ERR_ILLEGAL_STATE on an open-water model. get: the drift velocity [m/s] and how far the ice
 * has moved since t = 0 [m], earth frame (any pointer may be NULL). */
IHI_C_API ihi_status ihi_sim_set_ice_drift(ihi_sim* sim, double vx, double vy);
IHI_C_API ihi_status ihi_sim_get_ice_drift(const ihi_sim* sim, double* vx, double* vy, double* dx, double* dy);
/* The channel now as a channel.json (API version 7; ihi::save_channel_file): earth frame, with the
 * time and step it belongs to; a scenario's [ice_field] channel_file reads it back as an existing
 * channel (runs chain from any step). Written to PATH.incomplete and renamed onto `path`, so the
 * file is never partial. IHI_ERR_IO naming the path if it cannot be written. */
IHI_C_API ihi_status ihi_sim_save_channel(const ihi_sim* sim, const char* path);

/* Save / restore the whole state (channel, pose, step index, loads): continuing from a restored
 * state is bit-identical. A state restores into the simulation it came from or into another one
 * created from the same ihi_model. Destroy states with ihi_sim_state_destroy. */
IHI_C_API ihi_status ihi_sim_save_state(const ihi_sim* sim, ihi_sim_state** out);
IHI_C_API ihi_status ihi_sim_restore_state(ihi_sim* sim, const ihi_sim_state* state);
IHI_C_API ihi_status ihi_sim_state_destroy(ihi_sim_state* state);
/* A saved state as bytes (FMU state serialisation, pickling, checkpoints): its size, then the
 * bytes into a buffer of at least that size (IHI_ERR_INVALID_ARGUMENT if smaller). The bytes
 * belong to this library version and model: ihi_sim_state_read checks them against `sim` (its
 * model and mode) and returns IHI_ERR_INVALID_INPUT naming what does not match; the state it
 * creates restores with ihi_sim_restore_state and is destroyed with ihi_sim_state_destroy. */
IHI_C_API ihi_status ihi_sim_state_size(const ihi_sim_state* state, size_t* size);
IHI_C_API ihi_status ihi_sim_state_write(const ihi_sim_state* state, void* buffer, size_t size);
IHI_C_API ihi_status ihi_sim_state_read(const ihi_sim* sim, const void* buffer, size_t size, ihi_sim_state** out);

/* Smoothed loads ([output] smoothing_s of a scenario; ihi::load_smoother in C++): a trailing
 * moving mean of every load of ihi_loads over window_s seconds of steps of dt, i.e.
 * max(1, round(window_s / dt)) steps, the current one included (before that many steps, the mean
 * of those there are); window_s = 0 is off (smoothed = raw). Push the raw loads of every step
 * (ihi_sim_get_loads after each ihi_sim_step of one step) and read the smoothed ones; raw loads
 * stay what ihi_sim_get_loads returns. contact_length and n_contact are copied from raw.
 * IHI_ERR_INVALID_INPUT for window_s < 0 or not finite, dt <= 0. */
typedef struct ihi_smoother ihi_smoother;
IHI_C_API ihi_status ihi_smoother_create(double window_s, double dt, ihi_smoother** out);
IHI_C_API ihi_status ihi_smoother_destroy(ihi_smoother* smoother);
IHI_C_API ihi_status ihi_smoother_push(ihi_smoother* smoother, const ihi_loads* raw, ihi_loads* smoothed);
/* Steps in the window (1 when off). */
IHI_C_API ihi_status ihi_smoother_window_steps(const ihi_smoother* smoother, int64_t* steps);

#ifdef __cplusplus
}
#endif
#endif /* IHI_C_IHI_H */
