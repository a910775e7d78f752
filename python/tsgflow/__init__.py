"""tsgflow: nonlinear dynamics of tensegrity structures in fluids (Python bindings).

A thin layer over the C library (include/tsgflow.h) through the extension ``_tsgflow``.
SI units throughout; node, bar and string numbers in files and in ``Model.set`` paths
are counted from 1, array rows from 0 (row i is node i + 1). See docs/python.md.

    import tsgflow
    m = tsgflow.load("model.yaml")
    r = tsgflow.simulate(m, t_end=5.0, output_dt=0.01)
    r.positions[-1]          # (N, 3) at t_end
"""

import json
import os
import tempfile

import numpy as np

from . import _tsgflow
from ._tsgflow import Error, ModelError, SimulationError

__all__ = [
    "Error", "ModelError", "SimulationError", "Model", "Result", "Simulation",
    "load", "loads", "generate", "simulate", "equilibrium", "modes", "prestress",
    "version", "GENERATORS",
]

__version__ = _tsgflow.version()


def version():
    """The C library's version string."""
    return _tsgflow.version()


def _flow_text(value):
    """A Python value as YAML flow text for an override (str: taken as YAML text)."""
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        value = value.item()
    return json.dumps(value, allow_nan=False)


class Model:
    """A validated tsgflow model (immutable in C; ``set`` reloads it with an override).

    ``Model(dict)`` builds one from a mapping laid out as a tsgflow/1 file (the format
    key may be left out); ``tsgflow.load``/``loads``/``generate`` are the other ways.
    """

    def __init__(self, spec=None, *, _c=None, _path=None, _text=None, _name=None,
                 _overrides=()):
        if spec is not None:
            if not isinstance(spec, dict):
                raise TypeError("Model(spec): spec must be a dict laid out as a model file")
            spec = dict(spec)
            spec.setdefault("format", "tsgflow/1")
            _text = json.dumps(_plain(spec), allow_nan=False)
            _name = "<dict>"
        self._path, self._text, self._name = _path, _text, _name or _path
        self._overrides = list(_overrides)
        self._c = _c if _c is not None else self._reload(self._overrides)

    def _reload(self, overrides):
        return _tsgflow.load(self._path if self._text is None else self._name,
                             None if self._text is None else self._text.encode(),
                             list(overrides))

    def set(self, path, value):
        """Override one value (the --set path syntax, docs/model-format.md "Overrides"):
        ``m.set("fluid.velocity", [1, 0, 0])``, ``m.set("strings.*.stiffness", 1e5)``.
        The model is checked again; on error ModelError is raised and m is unchanged.
        Returns m."""
        spec = "%s=%s" % (path, _flow_text(value))
        c = self._reload(self._overrides + [spec])
        self._c, self._overrides = c, self._overrides + [spec]
        return self

    @property
    def overrides(self):
        """The overrides applied so far ("PATH=VALUE" strings)."""
        return list(self._overrides)

    def to_yaml(self):
        """The model as tsgflow/1 YAML text (loads back to the same model)."""
        fd, tmp = tempfile.mkstemp(suffix=".yaml", prefix="tsgflow-")
        os.close(fd)
        try:
            self._c.save(tmp)
            with open(tmp, encoding="utf-8") as f:
                return f.read()
        finally:
            os.unlink(tmp)

    def save(self, path):
        """Write the model to a YAML file."""
        self._c.save(os.fspath(path))

    @property
    def nodes(self):
        """Initial node positions, (N, 3) m."""
        return self._c.nodes()

    @property
    def rest_lengths(self):
        """String rest lengths as derived at finalisation, (S,) m."""
        return self._c.rest_lengths()

    @property
    def bars(self):
        """Bar end nodes, (B, 2), 1-based."""
        return self._c.topology()[0]

    @property
    def strings(self):
        """String end nodes, (S, 2), 1-based."""
        return self._c.topology()[1]

    @property
    def info(self):
        """Sizes: nodes, bars, strings, constraints, constraint_rows, dof, coordinates."""
        return self._c.info()

    @property
    def simulation(self):
        """The model's simulation block (t_end, output_dt, method, rtol, atol)."""
        return self._c.sim_options()

    def __repr__(self):
        i = self.info
        return "<tsgflow.Model %s: %d nodes, %d bars, %d strings>" % (
            self._name or "?", i["nodes"], i["bars"], i["strings"])


def _plain(v):
    """numpy values inside a spec dict as plain Python."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    return v


def _cmodel(m):
    if isinstance(m, Model):
        return m._c
    if isinstance(m, _tsgflow.CModel):
        return m
    raise TypeError("expected a tsgflow.Model, got %s" % type(m).__name__)


def load(path, overrides=()):
    """Load a model file (YAML or JSON, format tsgflow/1), with optional overrides
    ["PATH=VALUE", ...]. Errors raise ModelError("FILE:LINE:COL: error: ...")."""
    path = os.fspath(path)
    return Model(_path=path, _overrides=overrides)


def loads(text, name="<string>", overrides=()):
    """Load a model from YAML (or JSON) text; ``name`` stands for the file in messages."""
    if isinstance(text, bytes):
        text = text.decode("utf-8")
    return Model(_text=text, _name=name, _overrides=overrides)


# ---- simulation ---------------------------------------------------------------------

class Result:
    """The outcome of simulate(): time (T,), positions and velocities (T, N, 3) in file
    node order, tensions (T, S), energy (dict of (T,) arrays, the energy books), summary
    (dict with the fields of summary.json)."""

    def __init__(self, raw, model, options):
        self.time = raw["time"]
        self.positions = raw["positions"]
        self.velocities = raw["velocities"]
        self.tensions = raw["tensions"]
        names = _tsgflow.energy_terms()
        self.energy = {n: raw["energy"][:, i].copy() for i, n in enumerate(names)}
        self.stats = raw["stats"]
        self.summary = _summary(raw, model, options, self.tensions)

    def __repr__(self):
        return "<tsgflow.Result %s: %d rows to t = %g s>" % (
            self.summary["status"], len(self.time), self.summary["t_reached"])


def _summary(raw, model, options, tensions):
    e0, e1, st = raw["energy_initial"], raw["energy_final"], raw["stats"]
    works = e1["work_damping"] + e1["work_fluid"] + e1["work_ground"] + e1["work_friction"]
    info = model.info
    slack_end = [] if len(tensions) == 0 else [int(s) + 1 for s in np.flatnonzero(tensions[-1] == 0)]
    ever = [int(s) + 1 for s in np.flatnonzero((tensions == 0).any(axis=0))] if len(tensions) else []
    return {
        "format": "tsgflow-summary/1", "status": raw["status"],
        "reason": raw["reason"] or None, "model": model._name,
        "overrides": model.overrides, "version": version(),
        "method": options["method"], "rtol": options["rtol"], "atol": options["atol"],
        "output_dt": options["output_dt"], "t_end": options["t_end"],
        "t_reached": raw["t_reached"], "rows": int(len(raw["time"])),
        "nodes": info["nodes"], "bars": info["bars"], "strings": info["strings"],
        "dof": info["dof"], "steps": st["steps"], "rhs_evals": st["rhs_evals"],
        "failed_steps": st["failed_steps"], "events": st["events"],
        "storm_steps": st["storm_steps"], "wall_seconds": raw["wall_seconds"],
        "max_bar_length_error": st["max_bar_length_error"],
        "max_constraint_error": st["max_constraint_error"],
        "first_ground_contact": st["first_ground_contact"],
        "initial_energy": e0["total"], "final_energy": e1["total"],
        "energy_balance_error": e1["total"] - e0["total"] - works,
        "slack_strings_at_end": slack_end, "strings_ever_slack": ever,
        "energy_initial": e0, "energy_final": e1,
        "units": {"time": "s", "length": "m", "energy": "J"},
    }


def simulate(model, t_end=None, output_dt=None, method=None, rtol=None, atol=None,
             controller=None, solver=None):
    """Simulate ``model`` from its initial state; None takes the model's own simulation
    block (as ``tsgflow run``). Output rows at k·output_dt up to t_end, as the CLI writes
    them. ``controller(t, positions, velocities) -> rest lengths`` (arrays (N, 3), result
    (S,)) is called at every right-hand-side evaluation and must be smooth and stateless.
    A failing run raises SimulationError whose ``result`` holds the rows computed."""
    c = _cmodel(model)
    if not isinstance(model, Model):
        model = Model(_c=c, _name="<model>")
    raw = _tsgflow.simulate(c, t_end=t_end, output_dt=output_dt, method=method, rtol=rtol,
                            atol=atol, solver=solver, controller=controller)
    opts = dict(c.sim_options())
    for k, v in (("t_end", t_end), ("output_dt", output_dt), ("method", method),
                 ("rtol", rtol), ("atol", atol)):
        if v is not None:
            opts[k] = v
    r = Result(raw, model, opts)
    if raw["status"] != "ok":
        e = SimulationError("simulation %s at t = %g s: %s" % (
            raw["status"], raw["t_reached"], raw["reason"]))
        e.result = r
        raise e
    return r


class Simulation(_tsgflow.Simulation):
    """A simulation to step: ``s = Simulation(m)``, ``s.advance(t)``, ``s.state`` (positions,
    velocities), ``s.set_rest_lengths(l0)``, ``s.set_controller(fn)``, ``s.tensions``,
    ``s.energy``, ``s.time``. The model's simulation block gives the method, tolerances and
    t_end unless given here; t_end does not stop advance(), but the integrator's first
    step depends on it, so give the same t_end to reproduce simulate() bit for bit."""

    def __init__(self, model, method=None, rtol=None, atol=None, solver=None,
                 controller=None, t_end=None):
        self.model = model
        super().__init__(_cmodel(model), method=method, rtol=rtol, atol=atol, solver=solver,
                         controller=controller, t_end=t_end)

    @property
    def positions(self):
        return self.state[0]

    @property
    def velocities(self):
        return self.state[1]


# ---- statics ------------------------------------------------------------------------

def equilibrium(model, max_iterations=100, tolerance=1e-10, update_rest_lengths=False):
    """Static equilibrium (docs/statics.md): dict with positions (N, 3), rest_lengths,
    tensions, bar_forces, residual, force_scale, max_move, iterations, slack."""
    return _tsgflow.equilibrium(_cmodel(model), max_iterations=max_iterations,
                                tolerance=tolerance, update_rest_lengths=update_rest_lengths)


def modes(model, at_given_state=False, vacuum=False, zero_tol=1e-8):
    """Modal analysis about the equilibrium: dict with modes, zero_modes, unstable (each a
    dict of frequency_hz, damped_frequency_hz, damping_ratio, effective_mass (M, 3),
    shapes (M, N, 3)), positions, residual, in_fluid."""
    return _tsgflow.modes(_cmodel(model), at_given_state=at_given_state, vacuum=vacuum,
                          zero_tol=zero_tol)


def prestress(model, positions=None, target_force=0.0, rank_tol=1e-9):
    """Self-stress analysis: dict with members, dof, rank, rigid_body_modes,
    self_stress_states, mechanisms, maxwell_ok, feasible, margin, force_densities
    (strings then bars, N/m), basis (members, s), singular_values."""
    return _tsgflow.prestress(_cmodel(model), positions=positions, target_force=target_force,
                              rank_tol=rank_tol)


# ---- generators ---------------------------------------------------------------------

from ._generate import GENERATORS, generate  # noqa: E402
