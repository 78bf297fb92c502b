"""Compile generated/ into a shared library and call it from Python through ctypes."""
from __future__ import annotations

import ctypes
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from tririse.derive.symbols import (COMMAND_FIELDS, GAIN_FIELDS, PARAM_FIELDS, REFERENCE_FIELDS, STATE_FIELDS,
                                    UPDATE_FIELDS)

STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
#: With TRIRISE_SANITIZE=1 every host build is instrumented; verify/test_sanitizers.py runs the C
#: tests that way in a child process with the sanitizer runtimes preloaded into Python.
SANITIZE_FLAGS = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer", "-g")


def _sanitize() -> tuple[str, ...]:
    return SANITIZE_FLAGS if os.environ.get("TRIRISE_SANITIZE") == "1" else ()


class CompilerMissing(RuntimeError):
    """The C compiler a check needs is not installed."""


#: Debian packages of the tools whose package is not named like the tool.
PACKAGES = {"arm-none-eabi-gcc": "gcc-arm-none-eabi libnewlib-arm-none-eabi",
            "arm-none-eabi-nm": "binutils-arm-none-eabi", "arm-none-eabi-size": "binutils-arm-none-eabi",
            "nm": "binutils"}


def find_compiler(name: str) -> str:
    """The path of a tool the checks need; CompilerMissing names it and its Debian package."""
    path = shutil.which(name)
    if path is None:
        raise CompilerMissing(f"'{name}' is not installed; the checks need it "
                              f"(Debian: apt-get install {PACKAGES.get(name, name)})")
    return path


def _compile(compiler: str, source_dir: Path, out: Path, flags, libs=(), sources=None) -> Path:
    """Compile ``sources`` (default: generated tricopter.c) with generated/ on the include path
    and the strict flags; raise with the compiler's output."""
    sources = [Path(source_dir) / "tricopter.c"] if sources is None else sources
    cmd = [find_compiler(compiler), *STRICT_FLAGS, *flags, *_sanitize(), f"-I{source_dir}", *map(str, sources),
           "-o", str(out), *libs]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr}")
    return out


def compile_object(source_dir: Path, out: Path, compiler: str = "gcc", extra=(), source: Path | None = None) -> Path:
    """An object file of ``source`` (default tricopter.c), with ``extra`` flags after the strict ones."""
    return _compile(compiler, source_dir, out, (*extra, "-c"), sources=None if source is None else [source])


def compile_shared(source_dir: Path, out: Path, compiler: str = "gcc", opt: str = "-O2", sources=()) -> Path:
    """A shared library of tricopter.c and ``sources``, for ctypes."""
    return _compile(compiler, source_dir, out, (opt, "-fPIC", "-shared"), libs=("-lm",),
                    sources=[Path(source_dir) / "tricopter.c", *sources])


def public_functions(source_dir: Path) -> list[str]:
    """Every function tricopter.h declares."""
    header = (Path(source_dir) / "tricopter.h").read_text(encoding="utf-8")
    return re.findall(r"^(?:int|void) (tri_\w+)\(", header, flags=re.MULTILINE)


def _layout_struct(name: str, fields, extra=()) -> type[ctypes.Structure]:
    """A ctypes mirror of the C struct the template renders from a layout (double precision)."""
    members = [(f.name, ctypes.c_double * f.size if f.size > 1 else ctypes.c_double) for f in fields]
    return type(name, (ctypes.Structure,), {"_fields_": members + list(extra), "layout": fields})


TriParams = _layout_struct("TriParams", PARAM_FIELDS)
TriGains = _layout_struct("TriGains", GAIN_FIELDS)
TriMeasurement = _layout_struct("TriMeasurement", STATE_FIELDS)
TriReference = _layout_struct("TriReference", REFERENCE_FIELDS)
TriCommand = _layout_struct("TriCommand", COMMAND_FIELDS, [("status", ctypes.c_int), ("saturation", ctypes.c_int)])
TriUpdate = _layout_struct("TriUpdate", UPDATE_FIELDS)


class TriController(ctypes.Structure):
    _fields_ = [("params", TriParams), ("gains", TriGains), ("law", ctypes.c_int), ("status", ctypes.c_int),
                ("started", ctypes.c_int), ("w", ctypes.c_double * 3), ("side_force", ctypes.c_double),
                ("A_inv", ctypes.c_double * 16), ("f_last", ctypes.c_double * 3), ("delta_last", ctypes.c_double)]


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


class Library:
    """The generated model compiled at -O2 (double precision) and loaded with ctypes."""

    def __init__(self, source_dir: Path, compiler: str = "gcc", opt: str = "-O2", sources=()):
        self._tmp = tempfile.TemporaryDirectory(prefix="tririse-clib-")
        so = compile_shared(source_dir, Path(self._tmp.name) / "libtricopter.so", compiler, opt, sources)
        self.lib = ctypes.CDLL(str(so))
        #: enum tri_status and enum tri_saturation, by name without the TRI_ prefix.
        self.status = header_enum(source_dir, "tri_status")
        self.saturation = header_enum(source_dir, "tri_saturation")
        P = ctypes.POINTER(TriParams)
        sig = {
            "tri_params_default": (None, [P]),
            "tri_rotation": (ctypes.c_int, [P, _D, _D]),
            "tri_mass_matrix": (ctypes.c_int, [P, _D, _D]),
            "tri_coriolis": (ctypes.c_int, [P, _D, _D, _D]),
            "tri_wrench": (ctypes.c_int, [P, _D, ctypes.c_double, _D]),
            "tri_wrench_inverse": (ctypes.c_int, [P, _D, _D, _D]),
            "tri_dynamics": (ctypes.c_int, [P, _D, _D, ctypes.c_double, _D, _D]),
            "tri_rotor_forces": (ctypes.c_int, [P, _D, ctypes.c_double, _D, _D]),
            "tri_rigid_body": (ctypes.c_int, [P, _D, _D, _D, _D]),
            "tri_allocation_fixed_servo": (ctypes.c_int, [P, ctypes.c_double, _D]),
            "tri_allocate": (ctypes.c_int, [P, _D, ctypes.c_double, ctypes.c_double, _D, _D,
                                            ctypes.POINTER(ctypes.c_int)]),
            "tri_controller_init": (ctypes.c_int, [ctypes.POINTER(TriController), P,
                                                   ctypes.POINTER(TriGains), ctypes.c_int]),
            "tri_controller_step": (ctypes.c_int, [ctypes.POINTER(TriController),
                                                   ctypes.POINTER(TriMeasurement),
                                                   ctypes.POINTER(TriReference), ctypes.c_double,
                                                   ctypes.POINTER(TriCommand)]),
        }
        for name, (res, args) in sig.items():
            fn = getattr(self.lib, name)
            fn.restype, fn.argtypes = res, args

    def params_default(self) -> TriParams:
        p = TriParams()
        self.lib.tri_params_default(ctypes.byref(p))
        return p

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

    def controller_init(self, p: TriParams, gains: TriGains, law: int) -> tuple[int, TriController]:
        c = TriController()
        status = self.lib.tri_controller_init(ctypes.byref(c), ctypes.byref(p), ctypes.byref(gains), law)
        return status, c

    def controller_update(self, c: TriController, y, r, dt: float, first: float) -> tuple[int, TriCommand, TriUpdate]:
        """tri_controller_update on the parameters, gains and state of a controller: status, the
        command before saturation (its status and saturation left 0) and the rest of the update."""
        cmd, upd = TriCommand(), TriUpdate()
        status = self.lib.tri_controller_update(
            ctypes.byref(c.params), ctypes.byref(c.gains), ctypes.byref(to_struct(TriMeasurement, y)),
            ctypes.byref(to_struct(TriReference, r)), c.A_inv, ctypes.c_double(c.side_force), c.w,
            ctypes.c_double(first), ctypes.c_double(dt), ctypes.byref(cmd), ctypes.byref(upd))
        return status, cmd, upd

    def controller_step(self, c: TriController, y, r, dt: float) -> TriCommand:
        """One step from flat measurement and reference vectors; the command carries the status."""
        cmd = TriCommand()
        self.lib.tri_controller_step(ctypes.byref(c), ctypes.byref(to_struct(TriMeasurement, y)),
                                     ctypes.byref(to_struct(TriReference, r)), float(dt), ctypes.byref(cmd))
        return cmd
