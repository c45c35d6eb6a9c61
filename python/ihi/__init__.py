"""ihi: ship manoeuvring in level ice (the IHI model of ice-hull interaction).

Python bindings of the C++ library (module ``ihi._ihi``) and a thin layer of conveniences:

>>> import ihi
>>> s = ihi.load_scenario("validation/terry_fox/straight_v030.toml")
>>> r = ihi.run(s)                          # Result: numpy time series, summary dict, channel
>>> r.summary["X_total_mean_N"]
>>> model = ihi.Model(hull=ihi.load_hull("hulls/terry_fox_model.toml"),
...                   ice=ihi.Ice(thickness=0.04, flexural_strength=31.5e3), dt=0.01)
>>> sim = ihi.Simulation(model, ihi.straight(0.3))
>>> sim.step(100); sim.forces.total.X
>>> table = ihi.sweep("validation/terry_fox/straight_v030.toml", grid={"ice.thickness": [0.03, 0.04]})

Units are SI (m, s, N, N m, Pa, rad); frames and signs as in CONVENTIONS.md. Errors are
ihi.InputError (file, line, key), ihi.SimulationError and the other subclasses of ihi.Error.
"""
from ._errors import Error, FileError, GeometryError, InputError, Interrupted, SimulationError, StateError
from ._ihi import (Actuators, ControlLaw, Dynamics, Forces, Hull, HydroForces, Ice, Load, LoadSmoother, Model, Motion, Scenario,
                   ShipState, Simulation, State, __version__, backing, constant_radius, import_hull, load_dynamics, load_hull,
                   load_scenario, motion_table, pure_sway, pure_yaw, straight)
from ._result import Result, run
from ._sweep import Case, sweep, sweep_cases

__all__ = [
    "Actuators", "Case", "ControlLaw", "Dynamics", "Error", "FileError", "Forces", "GeometryError", "Hull", "HydroForces",
    "Ice", "InputError", "Interrupted", "Load", "LoadSmoother", "Model", "Motion", "Result", "Scenario", "ShipState", "SimulationError",
    "Simulation", "State", "StateError", "__version__", "backing", "constant_radius", "import_hull", "load_dynamics", "load_hull",
    "load_scenario", "motion_table", "pure_sway", "pure_yaw", "run", "straight", "sweep", "sweep_cases",
]
