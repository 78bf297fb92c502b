"""Loading the compiled generated C with ctypes: its structs mirrored from airframes.tricopter.tables and from the
header, its functions typed from the header's declarations."""
from __future__ import annotations

import ctypes
import re
import tempfile
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.tables import (
    COMMAND_FIELDS,
    GAIN_FIELDS,
    PARAM_FIELDS,
    REFERENCE_FIELDS,
    UPDATE_FIELDS,
)
from tririse.core.layout import STATE_FIELDS

from .build import compile_shared


def public_functions(source_dir: Path) -> list[str]:
    """Every function tricopter.h declares."""
    header = (Path(source_dir) / "tricopter.h").read_text(encoding="utf-8")
    return re.findall(r"^(?:int|void|tri_real) (tri_\w+)\(", header, flags=re.MULTILINE)


def _layout_struct(name: str, fields, extra=(), real=ctypes.c_double) -> type[ctypes.Structure]:
    """A ctypes mirror of the C struct the template renders from a layout, tri_real being ``real`` (double
    precision by default)."""
    members = [(f.name, real * f.size if f.size > 1 else real) for f in fields]
    return type(name, (ctypes.Structure,), {"_fields_": members + list(extra), "layout": fields})


TriParams = _layout_struct("TriParams", PARAM_FIELDS)
TriGains = _layout_struct("TriGains", GAIN_FIELDS)
TriMeasurement = _layout_struct("TriMeasurement", STATE_FIELDS)
TriReference = _layout_struct("TriReference", REFERENCE_FIELDS)
TriCommand = _layout_struct("TriCommand", COMMAND_FIELDS, [("status", ctypes.c_int), ("saturation", ctypes.c_int)])
TriUpdate = _layout_struct("TriUpdate", UPDATE_FIELDS)


#: The ctypes type of each C type the header uses (double precision).
_STRUCTS = {"tri_params": TriParams, "tri_gains": TriGains, "tri_measurement": TriMeasurement,
            "tri_reference": TriReference, "tri_command": TriCommand, "tri_update": TriUpdate}
_SCALARS = {"tri_real": ctypes.c_double, "int": ctypes.c_int}
#: The structs tri_controller holds, in a float build (TRI_SINGLE_PRECISION).
_FLOAT_STRUCTS = {"tri_params": _layout_struct("TriParamsFloat", PARAM_FIELDS, real=ctypes.c_float),
                  "tri_gains": _layout_struct("TriGainsFloat", GAIN_FIELDS, real=ctypes.c_float),
                  "tri_measurement": _layout_struct("TriMeasurementFloat", STATE_FIELDS, real=ctypes.c_float)}


def _c_type(name: str, structs: dict, real=ctypes.c_double):
    if name in structs:
        return structs[name]
    if name in _SCALARS:
        return real if name == "tri_real" else _SCALARS[name]
    raise RuntimeError(f"tricopter.h uses the type {name}, which the bindings do not know")


def header_struct(header: str, name: str, structs: dict, real=ctypes.c_double) -> type[ctypes.Structure]:
    """A ctypes mirror of ``typedef struct <name> {...} <name>;`` as the header declares it (one
    member per line: ``type member;`` or ``type member[N];``), tri_real being ``real``."""
    body = re.search(rf"typedef struct {name} {{(.*?)}} {name};", header, flags=re.DOTALL)
    if not body:
        raise RuntimeError(f"tricopter.h declares no struct {name}")
    fields = []
    for ctype, member, count in re.findall(r"^\s*(\w+) (\w+)(?:\[(\d+)\])?;", body.group(1), flags=re.MULTILINE):
        t = _c_type(ctype, structs, real)
        fields.append((member, t * int(count) if count else t))
    return type(name, (ctypes.Structure,), {"_fields_": fields})


def header_signatures(header: str, structs: dict) -> dict[str, tuple]:
    """(restype, argtypes) of every function the header declares, read from its declarations:
    ``T *x`` and ``T x[N]`` are pointers to T, ``T x`` is T by value."""
    out = {}
    for res, name, params in re.findall(r"^(int|void) (tri_\w+)\((.*?)\);", header, flags=re.MULTILINE | re.DOTALL):
        args = []
        for param in " ".join(params.split()).split(", "):
            m = re.fullmatch(r"(?:const )?(\w+) (\*)?(\w+)(\[\d+\])?", param)
            if not m:
                raise RuntimeError(f"{name}: cannot read the parameter {param!r}")
            t = _c_type(m.group(1), structs)
            args.append(ctypes.POINTER(t) if m.group(2) or m.group(4) else t)
        out[name] = (ctypes.c_int if res == "int" else None, args)
    return out


def header_enum(source_dir: Path, enum: str) -> dict[str, int]:
    """The members of ``enum <enum>`` of the generated header, without their TRI_ prefix."""
    header = (Path(source_dir) / "tricopter.h").read_text(encoding="utf-8")
    body = re.search(rf"enum {enum} {{(.*?)}};", header, flags=re.DOTALL)
    if not body:
        raise RuntimeError(f"tricopter.h has no enum {enum}")
    return {name: int(value) for name, value in re.findall(r"TRI_(\w+) = (\d+)", body.group(1))}


def to_struct(cls: type[ctypes.Structure], vector):
    """A layout struct filled from its flat vector (layout order)."""
    out, i = cls(), 0
    for f in cls.layout:
        if f.size == 1:
            setattr(out, f.name, float(vector[i]))
        else:
            getattr(out, f.name)[:] = [float(v) for v in vector[i:i + f.size]]
        i += f.size
    return out


def from_struct(value: ctypes.Structure) -> dict[str, np.ndarray]:
    """Each layout field of a struct as an array."""
    return {f.name: np.array(getattr(value, f.name)[:] if f.size > 1 else [getattr(value, f.name)])
            for f in type(value).layout}


def params_struct(vector) -> TriParams:
    """struct tri_params from the flat parameter vector (derive.symbols.PARAMS order)."""
    return to_struct(TriParams, vector)


_D = ctypes.POINTER(ctypes.c_double)


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(_D)


def _float_library(source_dir: Path, compiler: str) -> tuple[tempfile.TemporaryDirectory, ctypes.CDLL]:
    """The generated C compiled in float (TRI_SINGLE_PRECISION) into a temporary folder, and loaded."""
    tmp = tempfile.TemporaryDirectory(prefix="tririse-clib-float-")
    so = compile_shared(source_dir, Path(tmp.name) / "libtricopter_float.so", compiler,
                        extra=("-DTRI_SINGLE_PRECISION",))
    return tmp, ctypes.CDLL(str(so))


class FloatAllocate:
    """tri_allocate of the generated C built in float (TRI_SINGLE_PRECISION), called on a flat parameter
    vector (airframes.tricopter.tables.PARAM_FIELDS) and rounded inputs: (status, f, delta, saturation bits)."""

    def __init__(self, source_dir: Path, compiler: str = "gcc"):
        self._tmp, lib = _float_library(source_dir, compiler)
        self.fn = lib.tri_allocate
        self.fn.restype = ctypes.c_int

    def __call__(self, p, w, delta_lo: float, delta_hi: float) -> tuple[int, np.ndarray, float, int]:
        F = ctypes.c_float
        params, wrench = (F * len(p))(*map(float, p)), (F * 4)(*map(float, w))
        f, delta, flags = (F * 3)(), F(), ctypes.c_int(0)
        status = self.fn(params, wrench, F(delta_lo), F(delta_hi), f, ctypes.byref(delta), ctypes.byref(flags))
        return status, np.array(f[:], float), float(delta.value), flags.value


class FloatControllerInit:
    """tri_controller_init of the generated C built in float (TRI_SINGLE_PRECISION), called on flat parameter and
    gain vectors (their layouts' order): (status, the struct tri_controller it set up, mirrored in float from the
    header)."""

    def __init__(self, source_dir: Path, compiler: str = "gcc"):
        self._tmp, lib = _float_library(source_dir, compiler)
        self.fn = lib.tri_controller_init
        self.fn.restype = ctypes.c_int
        header = (Path(source_dir) / "tricopter.h").read_text(encoding="utf-8")
        self.TriController = header_struct(header, "tri_controller", _FLOAT_STRUCTS, ctypes.c_float)

    def __call__(self, p, gains, law: int) -> tuple[int, ctypes.Structure]:
        c = self.TriController()
        status = self.fn(ctypes.byref(c), ctypes.byref(to_struct(_FLOAT_STRUCTS["tri_params"], p)),
                         ctypes.byref(to_struct(_FLOAT_STRUCTS["tri_gains"], gains)), ctypes.c_int(law))
        return status, c


class Library:
    """The generated model compiled at -O2 (double precision) and loaded with ctypes."""

    def __init__(self, source_dir: Path, compiler: str = "gcc", opt: str = "-O2", sources=(),
                 prebuilt: Path | None = None, include=()):
        """``prebuilt``: a shared library compiled from exactly these sources (``path`` of another Library),
        loaded instead of compiling; ``include``: more folders on the include path of ``sources``."""
        self._tmp = None if prebuilt else tempfile.TemporaryDirectory(prefix="tririse-clib-")
        so = prebuilt or compile_shared(source_dir, Path(self._tmp.name) / "libtricopter.so", compiler, opt, sources,
                                        include)
        #: the shared library loaded
        self.path = Path(so)
        self.lib = ctypes.CDLL(str(so))
        #: enum tri_status and enum tri_saturation, by name without the TRI_ prefix.
        self.status = header_enum(source_dir, "tri_status")
        self.saturation = header_enum(source_dir, "tri_saturation")
        header = (Path(source_dir) / "tricopter.h").read_text(encoding="utf-8")
        structs = dict(_STRUCTS)
        #: struct tri_controller as this header declares it
        self.TriController = structs["tri_controller"] = header_struct(header, "tri_controller", structs)
        sig = header_signatures(header, structs)
        for name, (res, args) in sig.items():
            fn = getattr(self.lib, name)
            fn.restype, fn.argtypes = res, args

    def params_default(self) -> TriParams:
        p = TriParams()
        self.lib.tri_params_default(ctypes.byref(p))
        return p

    def gains_default(self) -> TriGains:
        g = TriGains()
        self.lib.tri_gains_default(ctypes.byref(g))
        return g

    def _call(self, name, p, *args, out_sizes):
        outs = [np.zeros(n) for n in out_sizes]
        keep = [a if isinstance(a, float) else np.ascontiguousarray(a, dtype=float) for a in args]
        c_args = [ctypes.byref(p), *(a if isinstance(a, float) else _ptr(a) for a in keep)]
        status = getattr(self.lib, name)(*c_args, *(_ptr(o) for o in outs))
        if status != 0:
            raise RuntimeError(f"{name} returned status {status}")
        return outs

    def rotation(self, p, eta):
        return self._call("tri_rotation", p, eta, out_sizes=[9])[0].reshape(3, 3)

    def mass_matrix(self, p, eta):
        return self._call("tri_mass_matrix", p, eta, out_sizes=[9])[0].reshape(3, 3)

    def coriolis(self, p, eta, eta_dot):
        return self._call("tri_coriolis", p, eta, eta_dot, out_sizes=[9])[0].reshape(3, 3)

    def wrench(self, p, f, delta):
        return self._call("tri_wrench", p, f, float(delta), out_sizes=[4])[0]

    def wrench_inverse(self, p, w):
        f, delta = self._call("tri_wrench_inverse", p, w, out_sizes=[3, 1])
        return f, float(delta[0])

    def dynamics(self, p, x, f, delta, tau_d):
        return self._call("tri_dynamics", p, x, f, float(delta), tau_d, out_sizes=[12])[0]

    def rotor_forces(self, p, f, delta):
        return np.concatenate(self._call("tri_rotor_forces", p, f, float(delta), out_sizes=[3, 3]))

    def rigid_body(self, p, x, force, torque):
        return self._call("tri_rigid_body", p, x, force, torque, out_sizes=[12])[0]

    def allocate(self, p, w, delta_lo: float, delta_hi: float) -> tuple[int, np.ndarray, float, int]:
        """tri_allocate: status, f, delta, saturation bits."""
        f, delta, flags = np.zeros(3), np.zeros(1), ctypes.c_int(0)
        status = self.lib.tri_allocate(ctypes.byref(p), _ptr(np.ascontiguousarray(w, dtype=float)), delta_lo, delta_hi,
                                       _ptr(f), _ptr(delta), ctypes.byref(flags))
        return status, f, float(delta[0]), flags.value

    def controller_init(self, p: TriParams, gains: TriGains, law: int) -> tuple[int, ctypes.Structure]:
        c = self.TriController()
        status = self.lib.tri_controller_init(ctypes.byref(c), ctypes.byref(p), ctypes.byref(gains), law)
        return status, c

    def controller_update(self, c: ctypes.Structure, y, r, dt: float, rise_start: float,
                          observer_start: float | None = None) -> tuple[int, TriCommand, TriUpdate]:
        """tri_controller_update on the parameters, gains and state of a controller: status, the
        command before saturation (its status and saturation left 0) and the rest of the update.
        ``observer_start`` (the observer's first step) defaults to ``rise_start``."""
        cmd, upd = TriCommand(), TriUpdate()
        status = self.lib.tri_controller_update(
            ctypes.byref(c.params), ctypes.byref(c.gains), ctypes.byref(to_struct(TriMeasurement, y)),
            ctypes.byref(to_struct(TriReference, r)), c.A_inv, c.limits, ctypes.c_double(c.side_force),
            ctypes.c_double(c.thrust_last), c.w, c.z, c.d, c.est, ctypes.c_double(rise_start),
            ctypes.c_double(rise_start if observer_start is None else observer_start), ctypes.c_double(dt),
            ctypes.byref(cmd), ctypes.byref(upd))
        return status, cmd, upd

    def controller_step(self, c: ctypes.Structure, y, r, dt: float) -> TriCommand:
        """One step from flat measurement and reference vectors; the command carries the status."""
        cmd = TriCommand()
        self.lib.tri_controller_step(ctypes.byref(c), ctypes.byref(to_struct(TriMeasurement, y)),
                                     ctypes.byref(to_struct(TriReference, r)), float(dt), ctypes.byref(cmd))
        return cmd
