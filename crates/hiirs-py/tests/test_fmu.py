"""The FMUs of ``hiirs.fmu.export`` checked by a real FMI importer, FMPy: valid descriptions,
the half-car on a recorded road and the struts on recorded strut motions give back the records
of ``hiirs.simulate`` (the engine of ``hiirs simulate``), bad parameters and calls out of order
get fmi2Error without harming the host.

The FMU binary is ``HIIRS_FMU_BINARY`` (scripts/python-test.sh builds it and sets it)."""

import os

import numpy as np
import pytest

import hiirs
import hiirs.fmu

import fmpy
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions
from fmpy.fmi2 import fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE
from fmpy.fmi2 import fmi2CallbackFreeMemoryTYPE
from fmpy.validation import validate_fmu

#: Records at the road's own samples (road rate = output rate) from rest at t = 0, so that the
#: host can be given the very road ``hiirs.simulate`` drove over.
CONFIG = {"simulation.warmup": 0.0, "simulation.road_rate": 512.0}
DURATION = 2.0
#: Communication points per record interval: the FMU holds its inputs to first order between
#: points (positions move with their velocity input, velocities are held), an error that
#: falls as the points come closer (measured: 4 per interval ~3 % of a signal's RMS, 16 ~0.5 %).
SUB = 16


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    if not os.environ.get(hiirs.fmu.BINARY_VARIABLE):
        pytest.fail("HIIRS_FMU_BINARY is not set: run scripts/python-test.sh, which builds it")
    folder = tmp_path_factory.mktemp("fmu")
    return hiirs.fmu.export(folder, config=CONFIG)


@pytest.fixture(scope="module")
def recorded():
    return hiirs.simulate(duration=DURATION, config=CONFIG)


def catmull_rom(samples, dt, sub):
    """The periodic Catmull-Rom cubic through ``samples`` (the road synthesis's own
    interpolation, hiirs_spectra::synthesis) and its rate, ``sub`` points per interval."""
    s = np.arange(sub) / sub
    h = [2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2]
    d = [6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s]
    p0, p1 = samples, np.roll(samples, -1)
    m0 = 0.5 * (p1 - np.roll(samples, 1))
    m1 = 0.5 * (np.roll(samples, -2) - p0)
    parts = (p0, m0, p1, m1)
    pos = sum(np.outer(p, w) for p, w in zip(parts, h)).ravel()
    vel = sum(np.outer(p, w) for p, w in zip(parts, d)).ravel() / dt
    return pos, vel


def input_table(time, dt, tracks, names):
    """FMPy's input table: each of the two tracks and its rate, ``SUB`` points per interval."""
    fine = np.arange(len(time) * SUB) * dt / SUB
    table = np.zeros(len(fine), dtype=[("time", float)] + [(n, float) for n in names])
    table["time"] = fine
    for j in range(2):
        table[names[j]], table[names[2 + j]] = catmull_rom(tracks[j], dt, SUB)
    return table


def worst_relative(result, record, pairs):
    """The largest difference of each signal over the record, relative to the record's RMS."""
    n = len(record["time"])
    out = {}
    for name, reference in pairs.items():
        got = result[name][::SUB][:n]
        out[name] = np.max(np.abs(got - reference)) / np.sqrt(np.mean(reference**2))
    return out


def test_both_fmus_are_valid(fmus):
    assert sorted(fmus) == ["hiirs-halfcar", "hiirs-struts"]
    for path in fmus.values():
        assert validate_fmu(path) == [], path
        md = read_model_description(path)
        assert md.fmiVersion == "2.0" and md.coSimulation is not None
        names = {v.name for v in md.modelVariables}
        assert "hiirs.cylinder_bore" in names and "strut_force_left" in names
        start = {v.name: v.start for v in md.modelVariables}
        assert float(start["simulation.road_rate"]) == 512.0


def test_halfcar_on_the_recorded_road_gives_the_records(fmus, recorded):
    rec, dt = recorded["record"], recorded["dt"]
    names = ["road_left", "road_right", "road_velocity_left", "road_velocity_right"]
    table = input_table(rec["time"], dt, rec["road"], names)
    result = simulate_fmu(fmus["hiirs-halfcar"], start_time=0.0, stop_time=rec["time"][-1],
                          output_interval=dt / SUB, input=table,
                          output=["bounce", "roll", "tire_load_left", "tire_load_right",
                                  "strut_force_left", "p_hp", "motor_speed"])
    pairs = {"bounce": rec["bounce"], "roll": rec["roll"],
             "tire_load_left": rec["tire_load"][0], "tire_load_right": rec["tire_load"][1],
             "strut_force_left": rec["strut_force"][0], "p_hp": rec["manifold_pressure"][0],
             "motor_speed": rec["motor_speed"]}
    worst = worst_relative(result, rec, pairs)
    print("half-car, largest difference / RMS:", {k: f"{v:.2e}" for k, v in worst.items()})
    # Measured 0.13 % (bounce) to 0.6 % (tire loads), 2.2 % for the motor speed (whose RMS
    # is small over a record that starts from rest).
    assert max(worst.values()) < 0.03, worst
    # Not trivially: the signals move.
    assert np.std(rec["tire_load"][0]) > 100.0


def test_struts_on_the_recorded_motions_give_the_strut_forces(fmus, recorded):
    rec, dt = recorded["record"], recorded["dt"]
    names = ["compression_left", "compression_right",
             "compression_velocity_left", "compression_velocity_right"]
    table = input_table(rec["time"], dt, rec["compression"], names)
    result = simulate_fmu(fmus["hiirs-struts"], start_time=0.0, stop_time=rec["time"][-1],
                          output_interval=dt / SUB, input=table,
                          output=["strut_force_left", "strut_force_right", "p_hp"])
    pairs = {"strut_force_left": rec["strut_force"][0],
             "strut_force_right": rec["strut_force"][1],
             "p_hp": rec["manifold_pressure"][0]}
    worst = worst_relative(result, rec, pairs)
    print("struts, largest difference / RMS:", {k: f"{v:.2e}" for k, v in worst.items()})
    # The strokes between records are a cubic through the recorded ones (not the car's own
    # motion, which is what limits this: a stiff fluid turns stroke errors into force).
    # Measured 3.0 % (left force), 2.3 % (right), 0.8 % (HP pressure).
    assert max(worst.values()) < 0.06, worst


class Host:
    """An FMPy slave with a logger that keeps the FMU's messages."""

    def __init__(self, path):
        self.md = read_model_description(path)
        self.messages = []
        self.dir = extract(path)
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName="host")
        callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        callbacks.logger = self._logger
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        self.slave.instantiate(callbacks=callbacks)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def _log(self, env, name, status, category, message):
        self.messages.append((status, message.decode()))


def test_bad_parameter_is_fmi2error_naming_it_and_the_host_survives(fmus):
    host = Host(fmus["hiirs-struts"])
    s = host.slave
    s.setupExperiment(startTime=0.0)
    with pytest.raises(FMICallException) as raised:
        s.setReal([host.vr["hiirs.cylinder_bore"]], [-0.04])
    assert raised.value.status == 3  # fmi2Error
    assert any("hiirs.cylinder_bore" in m for _, m in host.messages), host.messages
    # The host goes on: the value was refused, the instance initialises and steps.
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.setReal([host.vr["compression_velocity_left"]], [0.1])
    for k in range(10):
        s.doStep(currentCommunicationPoint=k * 1e-3, communicationStepSize=1e-3)
    assert s.getReal([host.vr["strut_force_left"]])[0] > 0.0
    s.terminate()
    s.freeInstance()


def test_out_of_order_calls_get_fmi2error(fmus):
    host = Host(fmus["hiirs-halfcar"])
    s = host.slave
    with pytest.raises(FMICallException) as raised:
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert raised.value.status == 3
    assert any("fmi2DoStep is not allowed" in m for _, m in host.messages), host.messages
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.setReal([host.vr["vehicle.sprung_mass"]], [1500.0])  # fixed after initialisation
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    s.terminate()
    s.freeInstance()


def test_export_refuses_bad_input(tmp_path):
    with pytest.raises(ValueError, match="hiirs.cylinder_bore"):
        hiirs.fmu.export(tmp_path / "a.fmu", model="struts",
                         design={"hiirs.cylinder_bore": -1.0},
                         binary=os.environ.get(hiirs.fmu.BINARY_VARIABLE, "x"))
    with pytest.raises(FileNotFoundError):
        hiirs.fmu.export(tmp_path / "a.fmu", model="struts", binary=tmp_path / "missing.so")
    with pytest.raises(ValueError, match="struts"):
        hiirs.fmu.export(tmp_path / "a.fmu", model="fullcar", binary=tmp_path / "missing.so")
