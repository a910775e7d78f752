"""Tests of the Python module tsgflow (run by ctest as python_pytest, with Debian's
python3-pytest): the module's trajectories equal the CLI's on the paper's models, a
Python controller moves a model as the same controller in C does, errors raise with the
library's message, no memory grows over 1,000 simulate calls, and the rest of the API."""

import csv
import math
import os
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import tsgflow

SRC = os.environ.get("TSG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("TSGFLOW_BIN", "tsgflow")
PRISM = os.path.join(SRC, "examples", "basic", "prism.yaml")
PAPER = os.path.join(SRC, "examples", "paper")


def read_trajectory(path):
    """trajectory.csv as (t, positions (T, N, 3), velocities (T, N, 3))."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    n = sum(1 for h in head if h.endswith("_x") and not h.endswith("_vx"))
    pos = np.stack([np.stack([data[:, head.index("n%d_%s" % (i + 1, a))] for a in "xyz"], -1)
                    for i in range(n)], 1)
    vel = np.stack([np.stack([data[:, head.index("n%d_v%s" % (i + 1, a))] for a in "xyz"], -1)
                    for i in range(n)], 1)
    return data[:, head.index("t")], pos, vel


def run_cli(model, out, *args):
    subprocess.run([BIN, "run", model, "-o", str(out), "--quiet", "--no-progress", *args],
                   check=True)
    return read_trajectory(os.path.join(out, "trajectory.csv"))


# ---- the paper's models: the module's trajectories are the CLI's ---------------------

@pytest.mark.parametrize("name,t_end", [("ex1_free_water", 0.5), ("ex2_water_3ms", 0.5),
                                        ("ex3_landing_water", 0.3), ("ex1_free_vacuum", 0.5)])
def test_trajectories_equal_the_cli(tmp_path, name, t_end):
    model = os.path.join(PAPER, name + ".yaml")
    t, pos, vel = run_cli(model, tmp_path / "run", "--t-end", str(t_end), "--output-dt", "0.01")
    r = tsgflow.simulate(tsgflow.load(model), t_end=t_end, output_dt=0.01)
    assert r.time.shape == t.shape and r.positions.shape == pos.shape
    np.testing.assert_allclose(r.time, t, rtol=0, atol=1e-12)
    assert np.max(np.abs(r.positions - pos)) <= 1e-12
    assert np.max(np.abs(r.velocities - vel)) <= 1e-12
    assert r.summary["status"] == "ok" and r.summary["rows"] == len(t)


def test_overrides_equal_cli_set(tmp_path):
    t, pos, _ = run_cli(PRISM, tmp_path / "run", "--t-end", "0.2", "--set",
                        "fluid.velocity=[1, 0, 0]", "--set", "strings.*.stiffness=5000")
    m = tsgflow.load(PRISM).set("fluid.velocity", [1, 0, 0]).set("strings.*.stiffness", 5000)
    r = tsgflow.simulate(m, t_end=0.2)
    assert np.max(np.abs(r.positions - pos)) <= 1e-12
    assert r.summary["overrides"] == ["fluid.velocity=[1, 0, 0]", "strings.*.stiffness=5000"]


# ---- a controller in Python moves the model as the same controller in C --------------

def test_python_controller_equals_c_controller():
    ref = os.environ.get("TSG_PYCTL_REF")
    assert ref and os.path.exists(ref), "the C reference (pyctl_reference) is built with the tests"
    out = subprocess.run([ref, PRISM, "1.0", "0.05"], check=True, capture_output=True, text=True)
    c = np.array([[float(x) for x in line.split()] for line in out.stdout.splitlines()])
    m = tsgflow.load(PRISM)
    l0 = m.rest_lengths
    calls = [0]

    def gait(t, x, v):
        calls[0] += 1
        r = l0.copy()
        r[6:9] = l0[6:9] * (1.0 - 0.004 * (1.0 - math.cos(2.0 * 3.141592653589793 * t)))
        return r

    r = tsgflow.simulate(m, t_end=1.0, output_dt=0.05, controller=gait)
    n = m.info["nodes"]
    np.testing.assert_array_equal(r.time, c[:, 0])
    py = np.concatenate([r.positions.reshape(len(r.time), -1),
                         r.velocities.reshape(len(r.time), -1)], 1)
    assert np.max(np.abs(py - c[:, 1:])) <= 1e-12
    free = tsgflow.simulate(m, t_end=1.0, output_dt=0.05)
    moved = np.max(np.abs(free.positions - r.positions))
    assert moved > 1e-4, "the controller must change the motion (moved %g m)" % moved
    assert calls[0] >= r.summary["rhs_evals"]
    assert r.positions.shape == (len(r.time), n, 3)


def test_controller_errors_raise():
    m = tsgflow.load(PRISM)

    def bad(t, x, v):
        if t > 0.05:
            raise KeyError("from the controller")
        return m.rest_lengths

    with pytest.raises(KeyError, match="from the controller"):
        tsgflow.simulate(m, t_end=0.2, controller=bad)
    with pytest.raises(ValueError, match="expected 9 numbers"):
        tsgflow.simulate(m, t_end=0.2, controller=lambda t, x, v: [1.0, 2.0])


# ---- errors ---------------------------------------------------------------------------

def test_model_errors_carry_the_library_message():
    bad = os.path.join(SRC, "tests", "bad-input")
    cases = sorted(f for f in os.listdir(bad) if f.endswith(".err"))
    assert len(cases) > 20
    cwd = os.getcwd()
    os.chdir(bad)
    try:
        for err in cases:
            stem = err[:-4]
            model = stem + ".yaml" if os.path.exists(stem + ".yaml") else stem + ".json"
            want = open(err, encoding="utf-8").read().strip()
            with pytest.raises(tsgflow.ModelError) as e:
                tsgflow.load(model)
            if want.endswith(": ..."):  # libfyaml's own wording follows (README.md there)
                assert str(e.value).startswith(want[:-3]), model
            else:
                assert str(e.value) == want, model
            assert e.value.status in (2, 4, 10)
    finally:
        os.chdir(cwd)


def test_override_errors_and_model_unchanged():
    m = tsgflow.load(PRISM)
    with pytest.raises(tsgflow.ModelError, match=r"^--set fluid\.velocity=\[1, 0\]: error: fluid: "
                                                 r"velocity must be a list of 3 numbers"):
        m.set("fluid.velocity", [1, 0])
    assert m.overrides == []
    with pytest.raises(tsgflow.ModelError, match="did you mean 'stiffness'"):
        m.set("strings.*.stifness", 1)
    with pytest.raises(tsgflow.ModelError, match=r"^<string>:1:1: error: "):
        tsgflow.loads("[1, 2]")


def test_simulation_failure_raises_with_partial_result():
    m = tsgflow.load(PRISM).set("simulation.max_steps", 20)
    with pytest.raises(tsgflow.SimulationError) as e:
        tsgflow.simulate(m, t_end=1.0)
    r = e.value.result
    assert r.summary["status"] == "failed" and r.summary["reason"]
    assert 1 <= len(r.time) < 101 and r.positions.shape[0] == len(r.time)


# ---- memory --------------------------------------------------------------------------

def rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def test_no_leak_over_1000_simulate_calls():
    m = tsgflow.load(os.path.join(SRC, "examples", "basic", "single-bar.yaml"))
    l0 = m.rest_lengths
    for _ in range(100):  # warm up the allocators
        tsgflow.simulate(m, t_end=0.05, output_dt=0.01, controller=lambda t, x, v: l0)
    before = rss_kib()
    for _ in range(1000):
        r = tsgflow.simulate(m, t_end=0.05, output_dt=0.01, controller=lambda t, x, v: l0)
    grown = rss_kib() - before
    print("measure: RSS growth over 1000 simulate calls = %d KiB" % grown)
    assert r.summary["status"] == "ok"
    assert grown < 2048, "RSS grew by %d KiB over 1000 calls" % grown


# ---- the rest of the API -------------------------------------------------------------

def test_simulation_stepping_equals_simulate():
    m = tsgflow.load(PRISM)
    r = tsgflow.simulate(m, t_end=0.3, output_dt=0.1)
    s = tsgflow.Simulation(m, t_end=0.3)  # the integrator's first step depends on t_end
    for k, t in enumerate(r.time):
        s.advance(t)
        pos, vel = s.state
        np.testing.assert_array_equal(pos, r.positions[k])
        np.testing.assert_array_equal(vel, r.velocities[k])
        np.testing.assert_array_equal(s.tensions, r.tensions[k])
    assert s.time == pytest.approx(0.3)
    s.set_rest_lengths(m.rest_lengths * 0.9)
    np.testing.assert_allclose(s.rest_lengths, m.rest_lengths * 0.9)
    s.advance(0.4)
    assert s.energy["total"] != 0
    with pytest.raises(tsgflow.ModelError):
        s.set_rest_lengths(-m.rest_lengths)


def test_gil_is_released_while_integrating():
    m = tsgflow.load(os.path.join(PAPER, "ex1_free_water.yaml"))
    done, ticks = [], [0]

    def work():
        tsgflow.simulate(m, t_end=2.0, output_dt=1.0)
        done.append(1)

    th = threading.Thread(target=work)
    t0 = time.perf_counter()
    th.start()
    while th.is_alive():
        ticks[0] += 1
        time.sleep(0.001)
    th.join()
    wall = time.perf_counter() - t0
    assert done and (wall < 0.05 or ticks[0] > 10), (wall, ticks)


def test_model_from_dict_text_and_yaml_round_trip():
    spec = {"nodes": [[0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 0, 1]],
            "bars": [{"nodes": [1, 2], "mass": 1, "diameter": 0.01},
                     {"nodes": [3, 4], "mass": 1, "diameter": 0.01}],
            "strings": [{"nodes": [2, 4], "stiffness": np.float64(100.0), "prestrain": 0.01}],
            "gravity": np.array([0, 0, -9.81])}
    m = tsgflow.Model(spec)
    assert m.info["bars"] == 2 and m.info["strings"] == 1
    np.testing.assert_array_equal(m.nodes, np.array(spec["nodes"], float))
    back = tsgflow.loads(m.to_yaml())
    np.testing.assert_array_equal(back.nodes, m.nodes)
    np.testing.assert_array_equal(back.rest_lengths, m.rest_lengths)
    a = tsgflow.simulate(m, t_end=0.1)
    b = tsgflow.simulate(back, t_end=0.1)
    np.testing.assert_array_equal(a.positions, b.positions)
    m.set("strings.1.stiffness", 200)
    assert m.overrides == ["strings.1.stiffness=200"]
    assert m.bars.tolist() == [[1, 2], [3, 4]] and m.strings.tolist() == [[2, 4]]


def test_energy_books_and_summary():
    r = tsgflow.simulate(tsgflow.load(os.path.join(PAPER, "ex1_free_vacuum.yaml")), t_end=0.5)
    e = r.energy
    for k in ("kinetic", "strings", "total", "work_damping"):
        assert e[k].shape == r.time.shape
    # the books balance: total − works is constant (conservative up to the tolerances)
    works = e["work_damping"] + e["work_fluid"] + e["work_ground"] + e["work_friction"]
    assert np.max(np.abs(e["total"] - works - (e["total"][0] - works[0]))) < 1e-6
    s = r.summary
    assert s["format"] == "tsgflow-summary/1" and s["steps"] > 0
    assert s["t_end"] == 0.5 and s["max_bar_length_error"] < 1e-9


def test_statics():
    m = tsgflow.load(os.path.join(PAPER, "ex1_free_vacuum.yaml"))
    eq = tsgflow.equilibrium(m)
    assert eq["residual"] <= 1e-6 * max(eq["force_scale"], 1.0)
    assert eq["positions"].shape == (6, 3)
    md = tsgflow.modes(m)
    f = md["modes"]["frequency_hz"]
    assert len(f) > 0 and np.all(np.diff(f) >= 0) and np.all(f > 0)
    assert md["modes"]["shapes"].shape == (len(f), 6, 3)
    ps = tsgflow.prestress(m)
    assert ps["members"] == 12 and ps["basis"].shape == (12, ps["self_stress_states"])
    assert ps["self_stress_states"] == ps["members"] - ps["rank"]


def cli_generate(tmp_path, kind, *args):
    out = tmp_path / (kind + ".yaml")
    subprocess.run([BIN, "generate", kind, *args, "-o", str(out)], check=True)
    return tsgflow.load(str(out))


def test_generated_prism_equals_the_cli(tmp_path):
    # tsgflow.generate("prism", fluid="water") is `tsgflow generate prism --fluid water`:
    # the same nodes, members, rest lengths and trajectory (1e-12 over 0.3 s)
    m = tsgflow.generate("prism", fluid="water")
    c = cli_generate(tmp_path, "prism", "--fluid", "water")
    assert np.array_equal(m.nodes, c.nodes)
    assert np.array_equal(m.bars, c.bars) and np.array_equal(m.strings, c.strings)
    assert np.max(np.abs(m.rest_lengths - c.rest_lengths)) <= 1e-12
    assert m.simulation == c.simulation
    rm, rc = tsgflow.simulate(m, t_end=0.3), tsgflow.simulate(c, t_end=0.3)
    assert rm.time.shape == rc.time.shape and len(rm.time) > 10
    assert np.max(np.abs(rm.positions - rc.positions)) <= 1e-12
    assert np.max(np.abs(rm.velocities - rc.velocities)) <= 1e-12
    # and the module's run of it equals the CLI's run of the CLI's file
    t, pos, _ = run_cli(str(tmp_path / "prism.yaml"), tmp_path / "run", "--t-end", "0.3")
    assert np.max(np.abs(rm.positions - pos)) <= 1e-12


@pytest.mark.parametrize("kind,py,cli", [
    ("prism", dict(bars=4, twist=130, fix_bottom=True, gravity=9.81),
     ["--bars", "4", "--twist", "130", "--fix-bottom", "--gravity", "9.81"]),
    ("tower", dict(stages=2, klass=None, bar_mass=0.3, ground=True, lift=0.1),
     ["--stages", "2", "--bar-mass", "0.3", "--ground", "--lift", "0.1"]),
    ("icosahedron", dict(radius=0.7, fluid="water", flow_velocity=[0.5, 0, 0], buoyancy=True),
     ["--radius", "0.7", "--fluid", "water", "--flow-velocity", "0.5,0,0", "--buoyancy"]),
    ("tbar", dict(q=1, angle=20, method="bdf", rtol=1e-6), ["--q", "1", "--angle", "20",
                                                              "--method", "bdf", "--rtol", "1e-6"]),
    ("dbar", dict(q=2, length=2.0), ["--q", "2", "--length", "2"]),
    ("grid", dict(nx=2, ny=1, gamma_link=1.5, t_end=0.7), ["--nx", "2", "--ny", "1",
                                                            "--gamma-link", "1.5", "--t-end", "0.7"]),
])
def test_every_generator_equals_the_cli(tmp_path, kind, py, cli):
    py = {k: v for k, v in py.items() if v is not None}
    m, c = tsgflow.generate(kind, **py), cli_generate(tmp_path, kind, *cli)
    assert np.array_equal(m.nodes, c.nodes) and np.array_equal(m.strings, c.strings)
    assert np.array_equal(m.bars, c.bars) and m.info == c.info
    assert np.max(np.abs(m.rest_lengths - c.rest_lengths)) <= 1e-12
    assert m.simulation == c.simulation
    assert tsgflow.loads(m.to_yaml()).nodes.tolist() == m.nodes.tolist()


@pytest.mark.parametrize("kind", ["prism", "tower", "icosahedron", "tbar", "dbar", "grid"])
def test_generator_options_are_the_clis(kind):
    # every option of `tsgflow generate KIND --help` (but -o/--help) and no other
    out = subprocess.run([BIN, "generate", kind, "--help"], check=True, capture_output=True,
                         text=True).stdout
    cli = {w[2:] for w in re.findall(r"^\s+(--[a-z][a-z0-9-]*)", out, re.M)}
    cli -= {"output", "help", "name"}
    assert set(tsgflow._generate.options(kind)) == cli
    assert kind in tsgflow.GENERATORS


def test_generate_errors_raise():
    with pytest.raises(ValueError, match="unknown kind"):
        tsgflow.generate("cube")
    with pytest.raises(ValueError, match="unknown option 'bogus'"):
        tsgflow.generate("prism", bogus=1)
    with pytest.raises(ValueError, match="bars must be in 3"):
        tsgflow.generate("prism", bars=2)
    with pytest.raises(ValueError, match="height must be > 0"):
        tsgflow.generate("prism", height=-1)
    with pytest.raises(ValueError, match="fluid must be water or none"):
        tsgflow.generate("prism", fluid="oil")


def test_method_names_are_the_librarys():
    # the one table of src/core/names.c: fehlberg78 left the menu (refused with the
    # reason), rk4 and verlet are fixed-step methods
    assert tsgflow._tsgflow.methods() == ["dp45", "verner65", "fehlberg78", "bdf", "rk4",
                                          "verlet", "auto"]
    m = tsgflow.load(os.path.join(PAPER, "ex1_free_vacuum.yaml"))
    for method in ("rk4", "verlet"):
        r = tsgflow.simulate(m, t_end=0.05, method=method)
        assert r.summary["status"] == "ok" and r.time[-1] == 0.05
    with pytest.raises(tsgflow.Error, match="fehlberg78"):
        tsgflow.simulate(m, t_end=0.05, method="fehlberg78")
    with pytest.raises(ValueError, match="unknown method"):
        tsgflow.simulate(m, t_end=0.05, method="euler")


def test_energy_has_every_field_of_tsg_energy():
    # every double of include/tsgflow.h's tsg_energy is a key of r.energy (and no other)
    with open(os.path.join(SRC, "include", "tsgflow.h")) as f:
        h = f.read()
    body = h[:h.index("} tsg_energy;")]
    body = body[body.rindex("typedef struct {"):]
    fields = re.findall(r"^\s*double\s+(\w+);", body, re.M)
    assert "fluid_kinetic" in fields and "work_fluid_exchange" in fields
    r = tsgflow.simulate(tsgflow.load(os.path.join(PAPER, "ex1_free_water.yaml")), t_end=0.2)
    assert set(r.energy) == set(fields)
    e = r.energy
    # the fluid books: work_fluid = dissipation + exchange, dissipation <= 0
    assert np.max(np.abs(e["work_fluid"] - e["work_fluid_dissipation"]
                         - e["work_fluid_exchange"])) <= 1e-9
    assert np.all(e["work_fluid_dissipation"] <= 1e-12)
