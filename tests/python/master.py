"""Our reference FMPy master: a Gauss-Seidel loop over `fmpy.fmi2.FMU2Slave` (or, for the FMI 3.0
FMUs, `fmpy.fmi3.FMU3Slave`: `Slave3`) with the admittance ports and the rod force law, the same sequence as the Rust master's Gauss-Seidel scheme (cosim/): at each macro step
t -> t + h the actuator gets the arm's outputs at t and the valve command, steps, and its rod.force
(now the force over the interval) goes to the arm, which steps.

Initialization (docs/contract.md, "The system"): in Initialization Mode the arm's rod.staticForce and
piston.position are read and set as the actuator's initial.force and piston.position, so the pair
starts at rest. The scenario is the valve schedule +1 for 1.5 s, 0 for 1.5 s, -1 for 1.5 s, 0 up to
6 s, with a 1 ms macro step.
"""
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

STEP = 1e-3
STOP = 6.0
PHASE = 1.5
SCHEDULE = (1.0, 0.0, -1.0, 0.0)
PISTON = ("piston.position", "piston.velocity", "piston.effectiveMass", "piston.freeAcceleration")
# rod.force and its law (docs/contract.md, extension 1), where both FMUs declare them.
FORCE = ("rod.force", "forceLaw.stiffness", "forceLaw.damping", "forceLaw.dampingBand", "forceLaw.farDamping",
         "forceLaw.rate", "forceLaw.time", "forceLaw.position", "forceLaw.velocity")


def command(t):
    """The valve schedule at time t (phases of PHASE seconds, the last held to STOP)."""
    return SCHEDULE[min(int(t / PHASE + 1e-9), len(SCHEDULE) - 1)]


class Slave:
    """An FMU2Slave with access by variable name."""

    SLAVE = FMU2Slave

    def __init__(self, path, name):
        md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = self.SLAVE(guid=md.guid, unzipDirectory=extract(path),
                              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.enter()

    def enter(self):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def set(self, names, values):
        self.fmu.setReal([self.vr[n] for n in names], list(values))

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


class Slave3(Slave):
    """The same through FMI 3.0: an FMU3Slave, Float64 access by name, Initialization Mode
    entered with the start time."""

    SLAVE = FMU3Slave

    def enter(self):
        self.fmu.enterInitializationMode(startTime=0.0)

    def get(self, *names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def set(self, names, values):
        self.fmu.setFloat64([self.vr[n] for n in names], list(values))


def initialize(act, arm, valve=command):
    """The actuator starts holding the arm's static force at the arm's piston position."""
    force, = arm.get("rod.staticForce")
    act.set(["initial.force", "valve.command"], [force, valve(0.0)])
    act.set(PISTON, arm.get(*PISTON))
    pass_force(act, arm, force_ports(act, arm))
    return force


def force_ports(act, arm):
    """rod.force and the part of its law that both FMUs declare."""
    return [n for n in FORCE if n in act.vr and n in arm.vr]


def pass_force(act, arm, names):
    """The actuator's `names` (force_ports) to the arm."""
    arm.set(names, act.get(*names))


def run(actuator_path, arm_path, stop=STOP, record=("arm.base.angle", "actuator.rod.force"), slave=Slave,
        valve=command, step=STEP):
    """Runs the scenario; returns {"time": ..., name: ...} sampled at every communication point.
    `slave` is `Slave` for FMI 2.0 FMUs, `Slave3` for FMI 3.0 ones; `valve(t)` is the command
    (default: the scenario's schedule); `step` the macro step (default: the scenario's 1 ms)."""
    act, arm = slave(actuator_path, "actuator"), slave(arm_path, "arm")
    slaves = {"actuator": act, "arm": arm}
    try:
        initialize(act, arm, valve)
        act.fmu.exitInitializationMode()
        arm.fmu.exitInitializationMode()
        steps = int(round(stop / step))
        ports = force_ports(act, arm)
        rows = np.empty((steps + 1, len(record)))

        def sample(k):
            for j, name in enumerate(record):
                who, var = name.split(".", 1)
                rows[k, j] = slaves[who].get(var)[0]

        sample(0)
        for k in range(steps):
            t = k * step
            act.set(PISTON, arm.get(*PISTON))
            act.set(["valve.command"], [valve(t)])
            act.fmu.doStep(t, step)
            pass_force(act, arm, ports)
            arm.fmu.doStep(t, step)
            sample(k + 1)
    finally:
        act.free()
        arm.free()
    out = {"time": np.arange(steps + 1) * step}
    out.update({name: rows[:, j] for j, name in enumerate(record)})
    return out
