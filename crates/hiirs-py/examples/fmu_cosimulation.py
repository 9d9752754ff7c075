"""Co-simulation through FMI (measured: the roll agrees with hiirs.simulate to 5e-6 of its
amplitude): the HIIRS hydraulics as the FMU ``hiirs-struts`` (driven by FMPy)
inside a roll-plane half-car written here in plain numpy, as a vehicle engineer's own model
would hold it; compared with ``hiirs.simulate``, which integrates car and HIIRS as one system.

The host moves the two struts (compression and its rate, from the car's state) and reads back
the strut forces at each communication point; between points it integrates its car with those
forces held (explicit co-simulation, the usual coupling of FMI co-simulation).

    HIIRS_FMU_BINARY=target/release/libhiirs_fmu.so python crates/hiirs-py/examples/fmu_cosimulation.py
"""

import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

import hiirs
import hiirs.fmu

FREQUENCY, AMPLITUDE, DURATION = 1.5, 0.01, 3.0  # anti-phase sine road: the car rolls
STEP = 1.0 / 4096  # communication step, s


def car_matrices(c):
    """Masses, stiffness and strut geometry of the roll-plane car (docs/model.md §1)."""
    side = lambda key: (c[f"vehicle.{key}"], c[f"vehicle.{key}"])  # the symmetric default car
    mass = np.array([*side("unsprung_mass"), c["vehicle.sprung_mass"], c["vehicle.roll_inertia"]])
    bl, br = side("strut_distance")
    # Strut compressions g·y of y = [y_wl, y_wr, y_b, θ].
    g = np.array([[1.0, 0.0, -1.0, bl], [0.0, 1.0, -1.0, -br]])
    ks = side("spring_stiffness")
    stiffness = sum(k * np.outer(gj, gj) for k, gj in zip(ks, g))
    return mass, stiffness, g, np.array(side("tire_stiffness")), np.array(side("tire_damping"))


def main():
    config = hiirs.default_config()
    mass, stiffness, g, kt, ct = car_matrices(config)
    with tempfile.TemporaryDirectory() as tmp:
        path = hiirs.fmu.export(f"{tmp}/hiirs-struts.fmu", model="struts")["hiirs-struts"]
        md = read_model_description(path)
        vr = {v.name: v.valueReference for v in md.modelVariables}
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="struts")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        strokes = [vr[n] for n in ("compression_left", "compression_right",
                                   "compression_velocity_left", "compression_velocity_right")]
        forces = [vr["strut_force_left"], vr["strut_force_right"]]

        w = 2 * np.pi * FREQUENCY
        x, v = np.zeros(4), np.zeros(4)

        def acceleration(t, x, v, strut):
            road = AMPLITUDE * np.sin(w * t) * np.array([1.0, -1.0])
            road_v = AMPLITUDE * w * np.cos(w * t) * np.array([1.0, -1.0])
            f = -stiffness @ x - g.T @ strut
            f[:2] -= kt * (x[:2] - road) + ct * (v[:2] - road_v)
            return f / mass

        steps = int(round(DURATION / STEP))
        roll = np.zeros(steps + 1)
        for k in range(steps):
            t = k * STEP
            fmu.setReal(strokes, list(g @ x) + list(g @ v))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
            strut = np.array(fmu.getReal(forces))
            # RK4 of the car over the step with the strut forces held.
            k1v, k1x = acceleration(t, x, v, strut), v
            k2v = acceleration(t + STEP / 2, x + STEP / 2 * k1x, v + STEP / 2 * k1v, strut)
            k2x = v + STEP / 2 * k1v
            k3v = acceleration(t + STEP / 2, x + STEP / 2 * k2x, v + STEP / 2 * k2v, strut)
            k3x = v + STEP / 2 * k2v
            k4v = acceleration(t + STEP, x + STEP * k3x, v + STEP * k3v, strut)
            k4x = v + STEP * k3v
            x = x + STEP / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
            v = v + STEP / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            roll[k + 1] = x[3]
        fmu.terminate()
        fmu.freeInstance()

    one = hiirs.simulate(input="sine", frequency=FREQUENCY, amplitude=AMPLITUDE,
                         tracks="anti-phase", duration=DURATION)
    rec = one["record"]
    mine = np.interp(rec["time"], np.arange(steps + 1) * STEP, roll)
    peak = np.max(np.abs(rec["roll"]))
    print(f"roll amplitude: co-simulation {np.max(np.abs(mine)):.5f} rad, "
          f"hiirs.simulate {peak:.5f} rad; largest difference "
          f"{np.max(np.abs(mine - rec['roll'])) / peak:.2e} of the amplitude")


if __name__ == "__main__":
    main()
