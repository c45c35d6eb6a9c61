"""The bindings: every public name exercised, results equal to the C++ API bit for bit, errors,
pickled states, the GIL released while stepping."""
import json
import math
import os
import pickle
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import ihi
from conftest import DATA, ROOT, tool

STRAIGHT = os.path.join(DATA, "straight_short.toml")
TURN = os.path.join(DATA, "turn_short.toml")
HULL = os.path.join(ROOT, "hulls", "terry_fox_model.toml")


def reference(scenario, steps):
    """The C++ API's numbers for `scenario`: per step (t, x, y, psi, u, v, r, X, Y, N) and the summary."""
    out = subprocess.run([tool("IHI_PY_REFERENCE"), scenario, str(steps)], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    rows = [[float(x) for x in line.split()] for line in lines[:-1]]
    summary = {k: float(v) for k, v in (item.split("=") for item in lines[-1].split()[1:])}
    return rows, summary


@pytest.mark.parametrize("path", [STRAIGHT, TURN])
def test_stepping_equals_the_cpp_api_bit_for_bit(path):
    rows, _ = reference(path, 300)
    sim = ihi.Simulation.from_scenario(ihi.load_scenario(path))
    for k, ref in enumerate(rows):
        sim.step()
        s, f = sim.state, sim.forces.total
        got = [sim.time, s.x, s.y, s.psi, s.u, s.v, s.r, f.X, f.Y, f.N]
        assert got == ref, f"step {k + 1}"
    assert sim.step_index == 300
    assert rows[-1][7] < 0.0  # breaking ice: a resistance, so the comparison is not of zeros


@pytest.mark.parametrize("path", [STRAIGHT, TURN])
def test_run_summary_equals_the_cpp_api_bit_for_bit(path):
    _, ref = reference(path, 0)
    r = ihi.run(path)
    for k, v in ref.items():
        assert r.summary[k] == v or (math.isnan(r.summary[k]) and math.isnan(v)), k  # NaN: no channel width sample
    assert r.summary["X_total_mean_N"] < 0.0


def test_model_built_in_python_equals_the_scenario():
    """ihi.Model(hull=..., ice=ihi.Ice(...), dt=...) + ihi.straight() steps exactly like the scenario file."""
    scn = ihi.load_scenario(STRAIGHT)
    model = ihi.Model(hull=ihi.load_hull(HULL), ice=ihi.Ice(thickness=0.04, flexural_strength=31.5e3), options={}, dt=0.01)
    a = ihi.Simulation(model, ihi.straight(0.3))
    b = ihi.Simulation.from_scenario(scn)
    a.step(250)
    b.step(250)
    assert a.state == b.state and a.forces.total == b.forces.total
    assert a.channel_area == b.channel_area and a.channel_updates == b.channel_updates > 0


def test_result_arrays_summary_and_channel():
    r = ihi.run(ihi.load_scenario(STRAIGHT))
    n = 801  # t = 0 and 800 steps
    assert isinstance(r["t_s"], np.ndarray) and r["t_s"].shape == (n,)
    assert r["t_s"][-1] == pytest.approx(8.0)
    np.testing.assert_array_equal(r["X_total_N"], r["X_breaking_N"] + r["X_clearing_N"] + r["X_buoyancy_N"])
    # the summary's mean is the mean of the series over the window [4 s, 8 s]
    w = r["t_s"] >= 4.0 - 1e-9
    assert r.summary["X_total_mean_N"] == pytest.approx(float(np.mean(r["X_total_N"][w])), rel=1e-12)
    assert r.summary["steps"] == 800 and r.summary["performance"]["wall_time_s"] > 0
    # x advances at 0.3 m/s
    assert r["x_m"][-1] == pytest.approx(2.4, rel=1e-12)
    # the channel: polygons of rings, each an (n, 2) array; its outer area exceeds the swept area
    assert len(r.channel) >= 1 and all(ring.shape[1] == 2 for poly in r.channel for ring in poly)
    outer = r.channel[0][0]
    area = 0.5 * abs(np.dot(outer[:, 0], np.roll(outer[:, 1], -1)) - np.dot(outer[:, 1], np.roll(outer[:, 0], -1)))
    assert area > 2.4 * 0.9 * ihi.load_hull(HULL).beam
    df = r.to_pandas()
    assert list(df.columns) == r.columns and len(df) == n
    assert "straight_short" in repr(r)


def test_pickled_state_restores_bit_identically():
    sim = ihi.Simulation.from_scenario(ihi.load_scenario(TURN))
    sim.step(200)
    saved = sim.save_state()
    assert saved.step_index == 200
    blob = pickle.dumps(saved)
    sim.step(200)
    ref_state, ref_forces, ref_area = sim.state, sim.forces.total, sim.channel_area
    # into a second simulation on the same scenario, from the pickle
    other = ihi.Simulation.from_scenario(ihi.load_scenario(TURN))
    other.restore_state(pickle.loads(blob))
    assert other.step_index == 200
    other.step(200)
    assert other.state == ref_state and other.forces.total == ref_forces and other.channel_area == ref_area
    # and in place, from the unpickled bytes
    sim.restore_state(ihi.State.from_bytes(saved.to_bytes()))
    sim.step(200)
    assert sim.state == ref_state
    # and in another process (a fresh interpreter, its own model built from the same file)
    code = ("import ihi, pickle, sys; s = ihi.Simulation.from_scenario(ihi.load_scenario(sys.argv[1])); "
            "s.restore_state(pickle.loads(sys.stdin.buffer.read())); s.step(200); "
            "print(repr((s.state.x, s.state.y, s.state.psi, s.forces.total.X, s.forces.total.N)))")
    out = subprocess.run([sys.executable, "-c", code, TURN], input=blob, capture_output=True, check=True).stdout
    assert out.decode().strip() == repr((ref_state.x, ref_state.y, ref_state.psi, ref_forces.X, ref_forces.N))


def test_state_of_another_model_is_refused():
    a = ihi.Simulation.from_scenario(ihi.load_scenario(STRAIGHT))
    a.step(10)
    blob = pickle.dumps(a.save_state())
    b = ihi.Simulation.from_scenario(ihi.load_scenario(STRAIGHT, {"ice.thickness": 0.05}))
    with pytest.raises(ihi.InputError):
        b.restore_state(pickle.loads(blob))


def test_host_driven_and_motion_objects():
    scn = ihi.load_scenario(STRAIGHT)
    model = scn.model()
    motion = scn.motion
    assert motion.type == "straight" and motion.nominal_speed == 0.3 and scn.type == "straight"
    a = ihi.Simulation(model, motion)
    b = ihi.Simulation.host_driven(model, motion.sample(0.0))
    for k in range(1, 301):
        a.step()
        b.set_ship_state(motion.sample(k * model.dt))
        b.step()
        assert a.forces.total == b.forces.total, k
    f = a.forces
    assert f.as_dict()["total"]["X"] == f.total.X and list(f.total) == [f.total.X, f.total.Y, f.total.N]
    assert f.total.X == pytest.approx(f.breaking.X + f.clearing.X + f.buoyancy.X, rel=1e-12)
    c = a.contact
    assert c["n_contact"] > 0 and c["contact_length"] > 0
    st = ihi.ShipState(x=1.0, psi=0.1, u=0.3, v=-0.03)
    assert st.drift == pytest.approx(math.atan2(0.03, 0.3)) and "ShipState(" in repr(st)
    for m in (ihi.backing(0.2), ihi.constant_radius(0.3, 10.0, math.radians(10), "port"), ihi.pure_sway(0.6, 0.5, 20.0),
              ihi.pure_yaw(0.6, 0.5, 20.0)):
        assert m.sample(1.0).u != 0.0 and m.parameters and repr(m).startswith("Motion(")
    with pytest.raises(ihi.InputError):
        ihi.constant_radius(0.3, 10.0, 0.0, "left")


def test_model_hull_ice_properties():
    hull = ihi.load_hull(HULL)
    assert hull.length > 0 and hull.beam > 0 and hull.mass > 0 and hull.starboard.shape[1] == 3
    ice = ihi.Ice(thickness=0.05)
    assert ice.flexural_strength == 0.0 and ice.preset == "automatic" and ice.characteristic_length > 0  # derived when built
    model = ihi.Model(hull=hull, ice=ice, options={"segments_per_side": 30, "breaking_model": "kashtelyan_cusp",
                                                   "clearing": False}, dt=0.005)
    # the Terry Fox model's tank ice: 31.5 kPa at 1:21.8, crushing 2.5 sigma_f, friction 0.01
    assert model.ice.thickness == 0.05 and model.ice.flexural_strength == pytest.approx(31.5e3, rel=1e-12)
    assert model.ice.crushing_strength == pytest.approx(2.5 * 31.5e3, rel=1e-12) and model.ice.friction == 0.01
    assert model.segment_count == 60 and model.dt == 0.005
    assert model.waterline.shape == (model.segment_count, 2) and model.max_beam > 0 and model.mean_segment_length > 0
    assert model.channel_update_distance == 0.5 * model.mean_segment_length  # 30 segments: above the floor of 0.002 L
    fine = ihi.Model(hull=hull, ice=ice, options={"segments_per_side": 480}, dt=0.005)
    assert fine.channel_update_distance == pytest.approx(0.002 * hull.length, rel=1e-15)  # the floor
    sim = ihi.Simulation(model, ihi.straight(0.3))
    sim.step(400)
    assert sim.forces.clearing.X == 0.0 and sim.forces.breaking.X < 0.0  # the module switch is honoured
    assert sim.model.segment_count == 60
    assert isinstance(sim.channel, list)
    with pytest.raises(ihi.InputError, match="preset"):
        ihi.Ice(preset="lake_ice")


def test_set_ice_between_steps_and_host_only_scenarios(out_dir):
    """set_ice() to the model's own ice continues bit for bit; thicker ice raises the resistance.
    A scenario without [manoeuvre] gives a host-driven simulation."""
    scn = ihi.load_scenario(STRAIGHT)
    a, b, c = (ihi.Simulation.from_scenario(scn) for _ in range(3))
    for s in (a, b, c):
        s.step(300)
    b.set_ice(b.ice)
    c.set_ice(ihi.Ice(thickness=0.06, flexural_strength=31.5e3))
    for s in (a, b, c):
        s.step(300)
    assert a.state == b.state and a.forces.total == b.forces.total
    assert c.ice.thickness == 0.06 and c.forces.total.X < a.forces.total.X < 0.0
    host_only = os.path.join(out_dir, "host_only.toml")
    with open(host_only, "w") as f:
        f.write(f'[ship]\nhull = "{HULL}"\n[simulation]\ndt = 0.01\n')
    h = ihi.load_scenario(host_only)
    assert h.is_host_only and h.motion is None and not h.is_free
    sim = ihi.Simulation.from_scenario(h)
    sim.set_ship_state(ihi.ShipState(x=0.003, u=0.3))
    sim.step()
    assert sim.step_index == 1 and sim.state.u == 0.3


def test_ice_drift_from_a_host():
    """set_ice_drift(): the ice keeps its place and moves on; offsets and velocity are readable."""
    sim = ihi.Simulation.from_scenario(ihi.load_scenario(STRAIGHT))
    assert sim.ice_drift == (0.0, 0.0) and sim.ice_drift_offset == (0.0, 0.0)
    sim.step(100)
    sim.set_ice_drift(-0.1, 0.05)
    sim.step(200)
    assert sim.ice_drift == (-0.1, 0.05)
    dx, dy = sim.ice_drift_offset
    assert dx == pytest.approx(-0.1 * 2.0, abs=1e-12) and dy == pytest.approx(0.05 * 2.0, abs=1e-12)
    with pytest.raises(ihi.InputError, match="20 m/s"):
        sim.set_ice_drift(30.0, 0.0)


def test_save_channel_is_read_back_by_a_scenario(out_dir):
    """save_channel(): the channel now, as a channel.json a scenario's [ice_field] channel_file reads."""
    sim = ihi.Simulation.from_scenario(ihi.load_scenario(STRAIGHT))
    sim.step(500)
    path = os.path.join(out_dir, "channel_k500.json")
    sim.save_channel(path)
    with open(path) as f:
        doc = json.load(f)
    assert doc["step"] == 500 and doc["t_s"] == pytest.approx(5.0) and doc["frame"].startswith("earth")
    assert len(doc["channel"]) >= 1 and not os.path.exists(path + ".incomplete")
    scn = ihi.load_scenario(STRAIGHT, {"ice_field.channel_file": path})
    assert scn.name
    with pytest.raises(ihi.FileError, match="no-such-dir"):
        sim.save_channel(os.path.join(out_dir, "no-such-dir", "c.json"))


def test_free_manoeuvre_from_a_scenario():
    scn = ihi.load_scenario(os.path.join(ROOT, "validation", "kvlcc2", "turning_35_stbd.toml"),
                            {"manoeuvre.duration": 4.0, "output.steady_from": 2.0})
    assert scn.is_free and scn.motion is None
    sim = ihi.Simulation.from_scenario(scn)
    sim.step(100)
    assert sim.is_free and sim.actuators.rudder > 0 and sim.hydro.thrust > 0 and sim.state.r > 0
    r = ihi.run(scn)
    assert "rudder_rad" in r.columns and r["propeller_rate_rps"][0] > 0


def test_free_simulation_steered_from_python():
    scn = ihi.load_scenario(os.path.join(ROOT, "validation", "kvlcc2", "turning_35_stbd.toml"))
    model = scn.model()
    sim = ihi.Simulation.free(model, ihi.ShipState(u=1.179), rudder=0.0, propeller_rate=10.0)
    sim.set_controls(rudder=math.radians(20), propeller_rate=10.0)
    sim.step(200)
    assert sim.actuators.rudder_order == pytest.approx(math.radians(20)) and sim.state.r > 0


def test_input_error_has_file_line_key_and_the_cli_message(out_dir):
    bad = os.path.join(out_dir, "bad.toml")
    with open(STRAIGHT) as f:
        text = f.read().replace("thickness = 0.040", "thickness = -0.040")
    with open(bad, "w") as f:
        f.write(text.replace("../../../hulls", os.path.join(ROOT, "hulls")))
    with pytest.raises(ihi.InputError) as e:
        ihi.load_scenario(bad)
    assert e.value.file == bad and e.value.line == 8 and e.value.key == "ice.thickness"
    assert "allowed: (0, 5]" in e.value.problem and e.value.column == 13 and e.value.step is None
    back = pickle.loads(pickle.dumps(e.value))  # the fields survive pickling (Dask workers)
    assert type(back) is ihi.InputError and str(back) == str(e.value)
    assert (back.file, back.line, back.column, back.key, back.problem) == (bad, 8, 13, "ice.thickness", e.value.problem)
    cli = subprocess.run([tool("IHI_CLI"), "run", bad, "-o", os.path.join(out_dir, "o")], capture_output=True, text=True)
    assert cli.returncode == 2 and cli.stderr.strip() == "ihi: " + str(e.value)
    assert isinstance(e.value, ValueError) and isinstance(e.value, ihi.Error)


def test_ice_edge_errors_have_file_line_and_key(out_dir):
    # The start (the origin) on the edge: found by the reader, at the edge's line (line 5).
    bad = os.path.join(out_dir, "bad_edge.toml")
    with open(bad, "w") as f:
        f.write('[ship]\nhull = "%s"\n[ice]\n[ice_field]\nice_edge_m = [[0.0, -5.0], [0.0, 5.0]]\n'
                '[manoeuvre]\ntype = "straight"\nspeed = 0.3\nduration = 10.0\n[simulation]\ndt = 0.01\n' % HULL)
    with pytest.raises(ihi.InputError) as e:
        ihi.load_scenario(bad)
    assert (e.value.file, e.value.line, e.value.column, e.value.key) == (bad, 5, 14, "ice_field.ice_edge_m")
    assert e.value.problem.startswith("the ship's start (0, 0) lies on segment 1 (allowed: ")


def test_override_errors_name_the_override():
    with pytest.raises(ihi.InputError) as e:
        ihi.load_scenario(STRAIGHT, {"ice.thickness": -1.0})
    assert e.value.key == "ice.thickness" and e.value.file == STRAIGHT and "(override ice.thickness = -1)" in str(e.value)
    with pytest.raises(ihi.InputError, match="unknown key"):
        ihi.load_scenario(STRAIGHT, {"ice.thicknes": 0.05})
    with pytest.raises(ihi.InputError, match="options.segments_per_side"):
        ihi.Model(hull=ihi.load_hull(HULL), options={"segments_per_side": 2})
    # a list is a TOML array (points, polygons): where a number is wanted it is bad input
    with pytest.raises(ihi.InputError, match="ice.thickness: expected a number"):
        ihi.load_scenario(STRAIGHT, {"ice.thickness": [1, 2]})
    with pytest.raises(TypeError):
        ihi.load_scenario(STRAIGHT, {"ice.thickness": {"a": 1}})
    with pytest.raises(ihi.FileError):
        ihi.load_hull("/nonexistent/hull.toml")


def test_simulation_error_and_poisoned_simulation():
    # a free ship far too fast for its segments: the library stops it at step 1 (kinematics)
    model = ihi.load_scenario(os.path.join(ROOT, "validation", "free", "terry_fox_self_propelled_40mm.toml")).model()
    sim = ihi.Simulation.free(model, ihi.ShipState(u=30.0), propeller_rate=5.0)
    with pytest.raises(ihi.SimulationError, match=r"^step 1 \(t = 0.01 s\): kinematics: the hull moves") as e:
        sim.step(10)
    # the parts of the message are the C++ error's fields
    assert e.value.step == 1 and e.value.time == pytest.approx(0.01) and e.value.stage == "kinematics"
    assert e.value.problem.startswith("the hull moves") and e.value.file is None and e.value.key is None
    with pytest.raises(ihi.StateError):
        sim.step()


def test_gil_released_while_stepping():
    """Two threads stepping two simulations: while one steps, Python code runs in the other (the
    GIL is released); the parallel and serial wall times are measured and printed."""
    scn = ihi.load_scenario(TURN)
    model = scn.model()
    motion = scn.motion
    steps = 2000

    def work():
        ihi.Simulation(model, motion).step(steps)

    t0 = time.perf_counter()
    work()
    work()
    serial = time.perf_counter() - t0
    ticks = []
    done = threading.Event()

    def stepping():
        work()
        done.set()

    t0 = time.perf_counter()
    threads = [threading.Thread(target=stepping), threading.Thread(target=work)]
    for t in threads:
        t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())  # runs only while the stepping threads do not hold the GIL
        time.sleep(0.001)
    for t in threads:
        t.join()
    parallel = time.perf_counter() - t0
    print(f"\n2 x {steps} steps: serial {serial:.3f} s, two threads {parallel:.3f} s (speed-up {serial / parallel:.2f})")
    assert len(ticks) > 10, "the main thread did not run while the simulations stepped: the GIL was held"
    assert parallel < 1.5 * serial  # loose: the machine is shared; the speed-up is reported above


def test_free_model_built_in_python_equals_the_scenario():
    """ihi.load_dynamics + ihi.Model(dynamics=...) + Simulation.free at the scenario's speed and shaft
    rate (600 rpm = 10 /s, rudders amidships, no control law) steps exactly like the scenario."""
    scn = ihi.load_scenario(os.path.join(ROOT, "validation", "free", "terry_fox_self_propelled_40mm.toml"))
    dyn = ihi.load_dynamics(os.path.join(ROOT, "hulls", "terry_fox_model.dynamics.toml"))
    assert isinstance(dyn, ihi.Dynamics)
    model = ihi.Model(hull=ihi.load_hull(HULL), ice=ihi.Ice(thickness=0.04, flexural_strength=31.5e3), dynamics=dyn, dt=0.01)
    a = ihi.Simulation.free(model, ihi.ShipState(u=0.3), rudder=0.0, propeller_rate=10.0)
    b = ihi.Simulation.from_scenario(scn)
    for k in range(1, 301):
        a.step()
        b.step()
        assert a.state == b.state and a.forces.total == b.forces.total and a.hydro.total == b.hydro.total, k
    h = a.hydro
    assert isinstance(h, ihi.HydroForces) and isinstance(a.actuators, ihi.Actuators)
    assert h.thrust > 0 and h.propeller.X > 0 > h.hull.X  # thrust ahead, hull resistance astern
    assert h.total.X == pytest.approx(h.hull.X + h.propeller.X + h.rudder.X, rel=1e-12)
    assert a.actuators.propeller_rate == a.actuators.propeller_order == 10.0 and a.actuators.rudder == 0.0
    assert a.state.u > 0.3  # it accelerates from 0.3 m/s (the speed it settles at is the validation's subject)
    assert ihi.Simulation.from_scenario(ihi.load_scenario(os.path.join(ROOT, "validation", "kvlcc2", "zigzag_10_10_stbd.toml")))\
        is not None
    law_scn = ihi.load_scenario(os.path.join(ROOT, "validation", "kvlcc2", "turning_35_stbd.toml"))
    assert law_scn.type == "turning_circle"


def test_motion_table(out_dir):
    """A pose table x = 0.25 t (t = 0..10 s) read by ihi.motion_table: samples on the line by linear
    interpolation, u = 0.25 m/s, and a simulation on it follows the same straight path."""
    path = os.path.join(out_dir, "poses.csv")
    with open(path, "w") as f:
        f.write("t_s,x_m,y_m,psi_rad\n" + "".join(f"{t},{0.25 * t},0,0\n" for t in range(11)))
    m = ihi.motion_table(path)
    assert isinstance(m, ihi.Motion) and m.type == "pose_table"
    s = m.sample(2.5)
    assert s.x == 0.625 and s.y == 0.0 and s.psi == 0.0  # 0.5 + 0.25 * (2.5 - 2) / 1, exact in binary
    assert s.u == pytest.approx(0.25, rel=1e-12) and s.v == 0.0 and s.r == 0.0
    model = ihi.load_scenario(STRAIGHT).model()
    sim = ihi.Simulation(model, m)
    sim.step(200)
    assert sim.state.x == pytest.approx(0.5, rel=1e-12) and sim.forces.total.X < 0.0
    bad = os.path.join(out_dir, "bad.csv")
    with open(bad, "w") as f:
        f.write("t_s,x_m,y_m,psi_rad\n0,0,0,0\n1,oops,0,0\n")
    with pytest.raises(ihi.InputError) as e:
        ihi.motion_table(bad)
    assert e.value.file == bad and e.value.line == 3 and e.value.key is None and "'oops' is not a number" in e.value.problem


def test_load_values_and_types():
    f = ihi.Load(X=-1.5, Y=2.0, N=0.25)
    assert list(f) == [-1.5, 2.0, 0.25] and f == ihi.Load(-1.5, 2.0, 0.25) and not f == ihi.Load()
    assert repr(f) == "Load(X=-1.5, Y=2.0, N=0.25)"
    f.X = 3.0
    assert f.X == 3.0
    sim = ihi.Simulation.from_scenario(ihi.load_scenario(STRAIGHT))
    sim.step(5)
    assert isinstance(sim.forces, ihi.Forces) and isinstance(sim.forces.total, ihi.Load)
    assert isinstance(sim.model, ihi.Model) and isinstance(sim.model.hull, ihi.Hull) and isinstance(sim.ice, ihi.Ice)
    assert "Forces(total=Load(" in repr(sim.forces) and "Model(hull=" in repr(sim.model)
    scn = ihi.load_scenario(STRAIGHT)
    assert isinstance(scn, ihi.Scenario) and scn.name == "straight_short" and scn.path == STRAIGHT
    assert scn.duration == 8.0 and scn.dt == 0.01 and scn.steady_from == 4.0 and scn.nominal_speed == 0.3
    assert scn.ice.thickness == 0.04 and scn.hull.name == ihi.load_hull(HULL).name
    assert isinstance(ihi.run(scn), ihi.Result)
    cases = ihi.sweep_cases(STRAIGHT, {"ice.thickness": [0.03]})
    assert isinstance(cases[0], ihi.Case) and cases[0].overrides == [("ice.thickness", "0.03")]
    cli = subprocess.run([tool("IHI_CLI"), "--version"], capture_output=True, text=True, check=True).stdout
    assert ihi.__version__ and ihi.__version__ in cli


@pytest.mark.parametrize("code,cls", [("invalid_input", ihi.InputError), ("geometry_error", ihi.GeometryError),
                                      ("simulation_error", ihi.SimulationError), ("io_error", ihi.FileError),
                                      ("illegal_state", ihi.StateError), ("interrupted", ihi.Interrupted)])
def test_every_library_error_code_becomes_its_exception(code, cls):
    with pytest.raises(cls) as e:
        ihi._ihi._raise_library_error(code, "a message: unchanged")
    assert type(e.value) is cls and str(e.value) == "a message: unchanged" and isinstance(e.value, ihi.Error)


def _public_members(cls):
    return {a: v for a, v in vars(cls).items() if not a.startswith("_")}


def test_every_public_name_has_a_docstring_and_a_stub():
    """help() is useful: every public name of ihi, and every public method and property of its
    classes, has a docstring; the type stubs (ihi/_ihi.pyi) declare every name of the extension."""
    import ast
    import inspect

    stub_path = os.path.join(os.path.dirname(ihi._ihi.__file__), "_ihi.pyi")
    with open(stub_path) as f:
        stub = ast.parse(f.read())
    stubbed = {}
    for node in stub.body:
        if isinstance(node, ast.ClassDef):
            stubbed[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | \
                                 {n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            stubbed[node.name] = None
    missing = []
    for name in ihi.__all__:
        obj = getattr(ihi, name)
        if callable(obj) and not (obj.__doc__ or "").strip():
            missing.append(name)
    for name in dir(ihi._ihi):
        if name.startswith("__"):
            continue
        obj = getattr(ihi._ihi, name)
        if name not in stubbed:
            missing.append(f"{name} (stub)")
        if inspect.isclass(obj):
            for attr, v in _public_members(obj).items():
                doc = v.__doc__ if isinstance(v, property) else getattr(v, "__doc__", "")
                # pybind11 puts the signature on the first line of a function's docstring: a text follows it
                text = doc if isinstance(v, property) else "\n".join((doc or "").splitlines()[1:])
                if not (text or "").strip():
                    missing.append(f"{name}.{attr}")
                if attr not in stubbed.get(name, set()):
                    missing.append(f"{name}.{attr} (stub)")
        elif callable(obj) and len((obj.__doc__ or "").strip().splitlines()) < 2:
            missing.append(name)
    assert not missing, missing


def test_import_hull_from_python_equals_the_cli(out_dir, root):
    """ihi.import_hull: the parametric Terry Fox hull exported as a mesh (in mm), imported back
    with units="mm", gives the same hull file as `ihi hull import --units mm`."""
    import subprocess
    from conftest import tool
    stl = os.path.join(out_dir, "tf.stl")
    r = subprocess.run([tool("IHI_CLI"), "hull", "export-mesh", os.path.join(root, "hulls", "terry_fox.params.toml"), "-o", stl],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    # the mesh in millimetres (binary STL: 80-byte header, uint32 count, 50 bytes a triangle: normal
    # and three vertices as float32, then a uint16)
    raw = bytearray(open(stl, "rb").read())
    n = int(np.frombuffer(raw, dtype="<u4", count=1, offset=80)[0])
    tri = np.frombuffer(bytes(raw[84:84 + 50 * n]), dtype=np.dtype([("f", "<f4", (12,)), ("a", "<u2")]))
    tri = tri.copy()
    tri["f"][:, 3:] *= 1000.0
    mm = os.path.join(out_dir, "tf_mm.stl")
    with open(mm, "wb") as g:
        g.write(bytes(raw[:84]) + tri.tobytes())
    cli_out = os.path.join(out_dir, "cli.toml")
    r = subprocess.run([tool("IHI_CLI"), "hull", "import", mm, "--units", "mm", "--draught-m", "8.0", "-o", cli_out],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    py_out = os.path.join(out_dir, "py.toml")
    res = ihi.import_hull(mm, 8.0, output=py_out, units="mm")
    a, b = ihi.load_hull(cli_out), ihi.load_hull(py_out)
    assert a.length == b.length and a.beam == b.beam and a.mass == b.mass
    assert (a.starboard == b.starboard).all()
    assert abs(res["hull"].length - a.length) < 1e-8 * a.length and res["volume_m3"] > 0  # the file has 9 digits
    # read in metres by mistake: the millimetre mesh is refused with the length read and --units
    with pytest.raises(ihi.InputError, match="units"):
        ihi.import_hull(mm, 8.0)
