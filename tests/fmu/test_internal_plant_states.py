"""FMU states with the internal plant: the rapier world has no cheap copy, so a state records the
tick count and restoring it rebuilds the closed loop and replays the ticks (deterministic, so
bit-identical). Saved mid-run and restored — in memory and serialized into a fresh instance — the
run continues bit-identically across a stance transition; the replay costs about one tick's
time per tick. Steps that are not multiples of controlPeriod hold the last tick, as with the
external plant."""

import time

import numpy as np
from fmpy.fmi2 import fmi2LastSuccessfulTime

from fmuhelp import output_names


def trace(s, steps, h=0.001):
    """Every Real, Integer and Boolean output after each of `steps` steps."""
    by_type = {t: [s.vr[n] for n in output_names(s.model) if s.var[n].type == t]
               for t in ["Real", "Integer", "Boolean"]}
    t = s.fmu.getRealStatus(fmi2LastSuccessfulTime)
    rows = []
    for _ in range(steps):
        s.fmu.doStep(t, h)
        t += h
        rows.append(list(s.fmu.getReal(by_type["Real"])) + list(s.fmu.getInteger(by_type["Integer"]))
                    + [float(b) for b in s.fmu.getBoolean(by_type["Boolean"])])
    return np.array(rows)


def test_internal_plant_state_restores_and_continues_bit_identically(make_slave):
    s = make_slave("a")
    s.init(stop=3.0)  # defaults: internal plant, step_over
    trace(s, 200)
    state = s.fmu.getFMUstate()
    t_saved = s.fmu.getRealStatus(fmi2LastSuccessfulTime)
    want = trace(s, 300)  # across the first transition (0.309 s)
    n_real = sum(1 for n in output_names(s.model) if s.var[n].type == "Real")
    ints = [n for n in output_names(s.model) if s.var[n].type == "Integer"]
    assert len(set(want[:, n_real + ints.index("stance")])) > 1, "the compared stretch crosses a stance transition"
    assert np.abs(want[:, :n_real]).sum() > 0
    t0 = time.perf_counter()
    s.fmu.setFMUstate(state)  # backwards: rebuild and replay 200 ticks
    replay = time.perf_counter() - t0
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == t_saved
    assert np.array_equal(trace(s, 300), want)
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)
    b = make_slave("b")  # fresh: no plan, no loop
    restored = b.fmu.deSerializeFMUstate(blob)
    t0 = time.perf_counter()
    b.fmu.setFMUstate(restored)
    fresh = time.perf_counter() - t0
    assert np.array_equal(trace(b, 300), want)
    b.fmu.freeFMUstate(restored)
    print(f"\ninternal plant state at tick 200: setFMUstate {replay * 1e3:.0f} ms (rebuild + replay, "
          f"{replay / 200 * 1e6:.0f} us per tick); into a fresh instance {fresh * 1e3:.0f} ms "
          f"(plan rebuilt from the state too); serialized size {len(blob)} bytes")
    # Terminate and Reset release the loop; the instance is usable again.
    assert b.status("terminate") == 0 and b.status("reset") == 0
    b.init(stop=0.01)
    assert trace(b, 10).shape[0] == 10


def test_internal_plant_steps_between_ticks_hold_the_last_tick(make_slave):
    fine = make_slave("fine")
    fine.init(stop=1.0)
    ref = trace(fine, 10)  # rows at t = 1, 2, ..., 10 ms
    s = make_slave("coarse")
    s.init(stop=1.0)
    got = trace(s, 4, h=0.0025)  # rows at t = 2.5, 5, 7.5, 10 ms: ticks 2, 5, 7, 10
    for row, tick in zip(got, [2, 5, 7, 10]):
        assert np.array_equal(row, ref[tick - 1])


def test_measured_inputs_are_ignored_with_the_internal_plant(make_slave):
    a, b = make_slave("a"), make_slave("b")
    a.init(stop=1.0)
    b.init(stop=1.0)
    b.set_inputs([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    assert np.array_equal(trace(a, 20), trace(b, 20))


def test_record_path_writes_an_mcap_file(make_slave, tmp_path):
    """recordPath (internal plant): the run is recorded to an MCAP file, finished at
    fmi2Terminate (magic bytes at both ends); with the external plant a recordPath is an error."""
    path = tmp_path / "run.mcap"
    s = make_slave("rec")
    s.init(stop=1.0, scenario="scenarios/wall_lean.yaml", recordPath=str(path))
    trace(s, 500)
    assert s.status("terminate") == 0
    data = path.read_bytes()
    magic = b"\x89MCAP0\r\n"
    assert data.startswith(magic) and data.endswith(magic), "a complete MCAP file"
    assert len(data) > 100_000
    e = make_slave("ext")
    e.fmu.setupExperiment(startTime=0.0, stopTime=1.0)
    e.set(plant="com", recordPath=str(tmp_path / "never.mcap"))
    assert e.status("enterInitializationMode") == 0
    assert e.status("exitInitializationMode") != 0
    assert "recordPath records the internal plant's run" in e.log.text()
    assert not (tmp_path / "never.mcap").exists()
