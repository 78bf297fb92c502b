"""Compile generated/ into a shared library and call it from Python through ctypes."""
from __future__ import annotations

import ctypes
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from tririse.derive.symbols import PARAM_FIELDS

STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")


class CompilerMissing(RuntimeError):
    """The C compiler a check needs is not installed."""


def find_compiler(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise CompilerMissing(f"'{name}' is not installed; the checks need it (Debian: apt-get install {name})")
    return path


def _compile(compiler: str, source_dir: Path, out: Path, flags, libs=()) -> Path:
    """Compile generated tricopter.c with the strict flags; raise with the compiler's output."""
    cmd = [find_compiler(compiler), *STRICT_FLAGS, *flags, str(Path(source_dir) / "tricopter.c"),
           "-o", str(out), *libs]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stderr}")
    return out


def compile_object(source_dir: Path, out: Path, compiler: str = "gcc", extra=()) -> Path:
    """An object file of tricopter.c, with ``extra`` flags after the strict ones."""
    return _compile(compiler, source_dir, out, (*extra, "-c"))


class TriParams(ctypes.Structure):
    _fields_ = [(f.name, ctypes.c_double * f.size if f.size > 1 else ctypes.c_double)
                for f in PARAM_FIELDS]


def params_struct(vector) -> TriParams:
    """struct tri_params from the flat parameter vector (derive.symbols.PARAMS order)."""
    p, i = TriParams(), 0
    for f in PARAM_FIELDS:
        if f.size == 1:
            setattr(p, f.name, float(vector[i]))
        else:
            getattr(p, f.name)[:] = [float(v) for v in vector[i:i + f.size]]
        i += f.size
    return p


_D = ctypes.POINTER(ctypes.c_double)


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(_D)


class Library:
    """The generated model compiled at -O2 (double precision) and loaded with ctypes."""

    def __init__(self, source_dir: Path, compiler: str = "gcc", opt: str = "-O2"):
        self._tmp = tempfile.TemporaryDirectory(prefix="tririse-clib-")
        so = _compile(compiler, source_dir, Path(self._tmp.name) / "libtricopter.so",
                      (opt, "-fPIC", "-shared"), libs=("-lm",))
        self.lib = ctypes.CDLL(str(so))
        P = ctypes.POINTER(TriParams)
        sig = {
            "tri_params_default": (None, [P]),
            "tri_rotation": (ctypes.c_int, [P, _D, _D]),
            "tri_mass_matrix": (ctypes.c_int, [P, _D, _D]),
            "tri_coriolis": (ctypes.c_int, [P, _D, _D, _D]),
            "tri_wrench": (ctypes.c_int, [P, _D, ctypes.c_double, _D]),
            "tri_wrench_inverse": (ctypes.c_int, [P, _D, _D, _D]),
            "tri_dynamics": (ctypes.c_int, [P, _D, _D, ctypes.c_double, _D, _D]),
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
