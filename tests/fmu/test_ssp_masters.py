"""closed_loop.ssp in SSP masters nobody here wrote: libcosim (DNV's Open Simulation Platform,
libcosimpy 0.0.6 = libcosim 0.11.2) and fmpy 0.3.32's simulate_ssp.

libcosim reads the SSD itself (components, connections, inline parameter bindings) and steps
with its fixed-step algorithm: every FMU steps over [t_k, t_k+1] on the inputs transferred at t_k,
then the outputs are transferred (Jacobi), each component stepped at the 1 ms given here.
It skips FMI 2.0 Enumeration variables ("FMI 2.0 Enumeration variable type not supported"), so
the binding `plant = 3` of MultiContactDcm's Enumeration `plant` is dropped with a warning.

- The shipped SSP, over the SSD's DefaultExperiment (8504 steps of 1 ms for step_over): the
  controller has no `plant` for libcosim and runs on its default, the internal rapier plant —
  `mcdcm run`'s loop, ignoring its `sensor.*` inputs — and ToroPlant, fed its `tau.*`, follows
  it: ToroPlant's base position `sensor.base.p.*` and CoM `com.*` equal trajectory.csv's `base_*`
  and `com_*` bit for bit at every tick. That checks the `tau.*` connections, the String and Real
  bindings (scenario, K_xi, step) and the stop time, not the `sensor.*` half of the loop.
- The same SSP with only the controller's `plant` declared `<Integer>` instead of
  `<Enumeration>` in its modelDescription (the binary, value reference and bindings unchanged;
  FMI 2.0 sets an Enumeration with fmi2SetInteger anyway): libcosim applies `plant = 3` and
  closes the joint-level loop, Jacobi. Its plant outputs equal `mcdcm cosim --order jacobi`'s
  results.csv bit for bit at every communication point t_0 .. t_N; the difference to `mcdcm run`
  (torques one step late) is printed.
- fmpy's simulate_ssp ignores the inline bindings (parameters go in `parameter_set`, names
  `component.variable`; its set_value cannot set a String) and starts every connector at 0.0,
  setting the inputs before each doStep without an initialization exchange. With the system's
  non-String parameters (`controller.plant` = 3, `controller.K_xi`, `plant.step`) the
  controller's first doStep gets sensor.base.q = (0, 0, 0, 0) and fails with fmi2Error (its
  log names the quaternion); without them it runs 50 ms on the internal plant (numbers not
  compared).

Real-time factors are printed, not asserted. The SSP comes from MCDCM_SSP (tests/run exports it)
or $CARGO_TARGET_DIR/fmu/, the CLI from MCDCM_CLI."""

import io
import subprocess
import time
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from conftest import REPO, cli_binary

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
H_NS = 1_000_000  # the communication step, 1 ms in libcosim's nanoseconds
H = 1e-3
AXES = ["x", "y", "z"]
# trajectory.csv column -> ToroPlant output.
OUTPUTS = {f"base_{a}": f"sensor.base.p.{a}" for a in AXES} | {f"com_{a}": f"com.{a}" for a in AXES}
PLANT_ENUM = '<Enumeration declaredType="PlantInterface" start="1"/>'


def table(path):
    header = path.read_text().split("\n", 1)[0].split(",")
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {c: rows[:, i] for i, c in enumerate(header)}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """trajectory.csv of `mcdcm run scenarios/step_over.yaml` (the SSP's scenario, K_xi 0.3)."""
    out = tmp_path_factory.mktemp("run")
    r = subprocess.run([str(cli_binary()), "run", "scenarios/step_over.yaml", "--out", str(out),
                        "--no-mcap", "-q"], cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return table(out / "trajectory.csv")


def steps_to_stop(ssp):
    """The communication steps to the SSD's DefaultExperiment stopTime (mcdcm-cosim's rule:
    whole steps, 1e-9 against rounding)."""
    root = ET.fromstring(zipfile.ZipFile(ssp).read("SystemStructure.ssd"))
    (de,) = root.findall("ssd:DefaultExperiment", NS)
    start, stop = float(de.get("startTime")), float(de.get("stopTime"))
    assert start == 0.0
    return int(np.floor((stop - start) / H + 1e-9))


def libcosim_run(ssp, n):
    """Steps `ssp` n times with libcosim at 1 ms; returns ToroPlant's OUTPUTS at steps 0 .. n
    (step 0: after initialization), the controller's variable names and the wall time of
    the n steps."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    # Warnings up (the skipped Enumeration among them), not the FMI Library's debug trace.
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=H_NS)
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    assert set(index) == {"controller", "plant"}, index
    plant = index["plant"]
    vr = {v.name.decode(): v.reference for v in execution.slave_variables(plant)
          if v.type == CosimVariableType.REAL.value}
    controller = {v.name.decode(): v for v in execution.slave_variables(index["controller"])}
    observer = CosimObserver.create_time_series()
    assert execution.add_observer(observer)
    for name in OUTPUTS.values():
        assert observer.start_time_series(plant, vr[name], CosimVariableType.REAL), name
    t0 = time.perf_counter()
    assert execution.step(n), "libcosim stepped to stopTime"
    wall = time.perf_counter() - t0
    assert execution.status().current_time == n * H_NS
    got = {}
    for name in OUTPUTS.values():
        # The wrapper drops as many trailing slots as the step numbers it returns hold zeros:
        # step 0 alone from 2 slots, then steps 1 .. n from n slots; the numbers are checked.
        t_a, s_a, v_a = observer.time_series_real_samples(plant, vr[name], 0, 2)
        t_b, s_b, v_b = observer.time_series_real_samples(plant, vr[name], 1, n)
        assert list(s_a) + list(s_b) == list(range(n + 1)), name
        assert list(t_a) + list(t_b) == [k * H_NS for k in range(n + 1)], name
        got[name] = np.array(list(v_a) + list(v_b))
    return got, controller, wall


def largest_difference(got, want, rows):
    """(difference, column, row) of the largest |got - want| over OUTPUTS and rows."""
    worst = (-1.0, "", -1)
    for col, name in OUTPUTS.items():
        d = np.abs(got[name][:rows] - want(col, name)[:rows])
        assert not np.isnan(d).any(), col
        k = int(np.argmax(d))
        if d[k] > worst[0]:
            worst = (float(d[k]), col, k)
    return worst


def test_libcosim_runs_the_shipped_ssp_as_mcdcm_run(ssp_path, run):
    n = steps_to_stop(ssp_path)
    # trajectory.csv: one row per tick t_0 .. t_{n-1}; row k is libcosim's sample after k steps.
    assert len(run["t"]) == n, (len(run["t"]), n)
    assert np.array_equal(run["t"], np.arange(n) * H)
    got, controller, wall = libcosim_run(ssp_path, n)
    # libcosim skips the Enumeration `plant` (and with it the binding plant = 3); the other
    # bound parameters are there.
    assert "plant" not in controller and {"scenario", "K_xi"} <= set(controller)
    d, col, k = largest_difference(got, lambda col, _: run[col], n)
    print(f"\nlibcosim, shipped SSP: {n} steps of 1 ms in {wall:.2f} s, real-time factor "
          f"{n * H / wall:.2f}; largest difference to mcdcm run {d!r} ({col}, tick {k})")
    assert d == 0.0, f"largest difference {d} in {col} at tick {k}"


def integer_plant_copy(ssp, out):
    """`ssp` with the controller's `plant` declared <Integer> instead of <Enumeration>."""
    zin = zipfile.ZipFile(ssp)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "resources/MultiContactDcm.fmu":
                fmu, buf = zipfile.ZipFile(io.BytesIO(data)), io.BytesIO()
                with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as f:
                    for entry in fmu.infolist():
                        body = fmu.read(entry)
                        if entry.filename == "modelDescription.xml":
                            text = body.decode()
                            assert text.count(PLANT_ENUM) == 1
                            body = text.replace(PLANT_ENUM, '<Integer start="1"/>').encode()
                        f.writestr(entry, body)
                data = buf.getvalue()
            zout.writestr(item, data)
    return out


def test_libcosim_closes_the_joint_loop_as_mcdcm_cosim_jacobi(ssp_path, run, tmp_path):
    from libcosimpy.CosimEnums import CosimVariableType

    ssp = integer_plant_copy(ssp_path, tmp_path / "integer_plant.ssp")
    n = steps_to_stop(ssp)
    out = tmp_path / "jacobi"
    r = subprocess.run([str(cli_binary()), "cosim", str(ssp_path), "--out", str(out), "--order",
                        "jacobi", "--record", "plant.com.*", "-q"],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    jacobi = table(out / "results.csv")
    assert np.array_equal(jacobi["time"], np.arange(n + 1) * H), "rows t_0 .. t_N"
    got, controller, wall = libcosim_run(ssp, n)
    assert controller["plant"].type == CosimVariableType.INTEGER.value
    d, col, k = largest_difference(got, lambda _, name: jacobi[f"plant.{name}"], n + 1)
    lag, lag_col, lag_k = largest_difference(got, lambda col, _: run[col], n)
    print(f"\nlibcosim, plant = 3 (Integer copy): {n} steps of 1 ms in {wall:.2f} s, real-time "
          f"factor {n * H / wall:.2f}; largest difference to mcdcm cosim --order jacobi {d!r} "
          f"({col}, t_{k}); to mcdcm run {lag:.3g} m ({lag_col}, tick {lag_k}: Jacobi, the "
          f"torques one step late)")
    assert d == 0.0, f"largest difference {d} in {col} at t_{k}"
    # The joint-level loop, not the internal one: Jacobi moves the trajectory off mcdcm run's.
    assert lag > 1e-5, lag


def bound_parameters(ssp):
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(str(ssp))
    return [(c.name, p) for c in ssd.system.elements for b in c.parameterBindings
            for s in b.parameterValues for p in s.parameters]


def test_fmpy_simulate_ssp_reads_the_ssp_but_feeds_zeros(ssp_path, monkeypatch, tmp_path, make_slave):
    import tempfile

    from fmpy.fmi1 import FMICallException
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    bound = bound_parameters(ssp_path)
    assert {(c, p.name, p.type) for c, p in bound} == {
        ("controller", "plant", "Integer"), ("controller", "scenario", "String"),
        ("controller", "K_xi", "Real"), ("plant", "scenario", "String"),
        ("plant", "step", "Real")}
    # fmpy cannot set a String: the scenario stays the FMUs' default, step_over, the bound one.
    assert all(p.value == "scenarios/step_over.yaml" for _, p in bound if p.type == "String")
    params = ParameterSet(parameters=[Parameter(name=f"{c}.{p.name}", type=p.type, value=p.value)
                                      for c, p in bound if p.type != "String"])
    # simulate_ssp unpacks into tempfile.mkdtemp() and, when a call raises, leaves it there.
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))

    # Without parameters: the controller runs its internal plant and ignores the zeros.
    result = simulate_ssp(str(ssp_path), stop_time=0.05, step_size=H)
    assert len(result) == 50 and "controller.tau.foot_r.alpha" in result.dtype.names
    assert np.isfinite(result["plant.sensor.base.p.z"]).all()

    # With them (plant = 3) the first doStep sees the connectors' initial 0.0 and fails.
    with pytest.raises(FMICallException, match="fmi2DoStep failed"):
        simulate_ssp(str(ssp_path), stop_time=0.05, step_size=H, parameter_set=params)
    # Why, shown on the controller alone with a logger of our own (fmpy's log messages of the
    # run above go through a process-wide proxy that the other FMU tests' loggers take over):
    # in joint mode, sensor.base.q = (0, 0, 0, 0) as fmpy sets it is refused, naming it.
    s = make_slave("zeros")
    s.init(stop=0.05, plant="joints")
    s.set(**{f"sensor.base.q.{c}": 0.0 for c in "wxyz"})
    assert s.status("doStep", 0.0, H) != 0
    assert "sensor.base.q.{w,x,y,z} = (0, 0, 0, 0) has norm 0" in s.log.text(), s.log.text()[-2000:]
