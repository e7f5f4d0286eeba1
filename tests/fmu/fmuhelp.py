"""A thin layer over fmpy's FMU2Slave: variables by name, a logger that keeps the messages, and
raw calls that return the fmi2Status instead of raising."""

from ctypes import byref
from pathlib import Path

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy
from fmpy import calloc, free

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
LIMBS = ["foot_r", "foot_l", "hand_r", "hand_l"]
AXES = ["x", "y", "z"]


class Log:
    def __init__(self):
        self.messages = []  # (status, category, message)

    def __call__(self, env, name, status, category, message):
        self.messages.append((status, (category or b"").decode(), (message or b"").decode()))

    def text(self):
        return "\n".join(f"[{s}] {c}: {m}" for s, c, m in self.messages)

    def clear(self):
        self.messages.clear()


# fmpy's native logger proxy (it formats the variadic message in C) forwards to one Python
# function held in a process-wide slot, so every instance logs through this one dispatcher, which
# lives as long as the process and finds each instance's Log by the componentEnvironment that the
# FMU must pass back to its logger.
_LOGS = {}


def _dispatch(env, name, status, category, message):
    log = _LOGS.get(env or 0)
    if log is not None:
        log(env, name, status, category, message)


_DISPATCH = fmi2CallbackLoggerTYPE(_dispatch)


def make_callbacks(log):
    key = len(_LOGS) + 1
    _LOGS[key] = log
    cb = fmi2CallbackFunctions()
    cb.logger = _DISPATCH
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.componentEnvironment = key
    addLoggerProxy(byref(cb))
    return cb


class Slave:
    def __init__(self, unzipped, model, name="inst", logging=True, instantiate=True):
        self.model = model
        self.vr = {v.name: v.valueReference for v in model.modelVariables}
        self.var = {v.name: v for v in model.modelVariables}
        self.log = Log()
        self.callbacks = make_callbacks(self.log)
        self.fmu = FMU2Slave(guid=model.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=model.coSimulation.modelIdentifier,
                             instanceName=name)
        self.freed = False
        if instantiate:
            self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging)

    def status(self, fn, *args):
        """Calls fmu.fn(*args) and returns the fmi2Status (0 when it did not raise)."""
        try:
            getattr(self.fmu, fn)(*args)
            return OK
        except FMICallException as e:
            return e.status

    def init(self, start=0.0, stop=None, **params):
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.set(**params)
        self.fmu.exitInitializationMode()

    def set(self, **params):
        for name, value in params.items():
            vr = [self.vr[name]]
            t = self.var[name].type
            if t == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif t == "Integer":
                self.fmu.setInteger(vr, [int(value)])
            elif t == "Enumeration":
                # An item name ("internal", "com", "joints") or its value (1, 2, 3).
                if isinstance(value, str):
                    value = self.item_value(name, value)
                self.fmu.setInteger(vr, [int(value)])
            elif t == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                self.fmu.setString(vr, [value])

    def item_value(self, name, item):
        """The value of the item `item` of the Enumeration variable `name`."""
        items = self.var[name].declaredType.items
        return int(next(i.value for i in items if i.name == item))

    def reals(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def real(self, name):
        return self.reals([name])[0]

    def integer(self, name):
        return self.fmu.getInteger([self.vr[name]])[0]

    def boolean(self, name):
        return self.fmu.getBoolean([self.vr[name]])[0]

    def set_inputs(self, x, xdot):
        self.fmu.setReal([self.vr[f"x.{a}"] for a in AXES] + [self.vr[f"xdot.{a}"] for a in AXES],
                         list(x) + list(xdot))

    def free(self):
        if not self.freed:
            self.freed = True
            try:
                self.fmu.freeInstance()
            except Exception:
                pass


def output_names(model):
    return [v.name for v in model.modelVariables if v.causality == "output"]
