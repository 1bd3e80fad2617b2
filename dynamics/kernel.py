"""The exported servo kernel: self-contained C for one arm's recurrence torques.

``source(arm, fmt)`` runs the paper's recurrence (:mod:`dynamics.recurrence`,
``sweep`` and ``forces``) on the C-writing backend :mod:`dynamics.emit` and
wraps the statements in one function, the same entry point for every format:

    int phaseplan_torques(const double *q, const double *qd, const double *qdd,
                          double *tau);

(arrays of the arm's dof, SI units: rad or m, /s, /s²; τ in N·m or N). It
returns 0, or non-zero when a fixed-point range overflowed (then τ must not be
used). The float formats convert
the double arguments to their type at the boundary and never fail. The file
needs only ``<math.h>``, ``<stdint.h>`` and libm; ``header(arm, fmt)`` is the
matching ``.h``.

Fixed point (``fmt="fixed"``; the rules are in :mod:`dynamics.emit`): each
quantity's format is chosen from the ranges it takes over :data:`SAMPLES`
seeded states of the arm's box: q uniform within the position limits, q̇ and
q̈ half uniform within ±max_velocity / ±max_acceleration, half at the corners
(every joint at ± its limit), times HEADROOM (4). The inputs' formats come
from the limits themselves (prismatic q: the larger |position limit|; q̇: the
velocity limit; q̈: the acceleration limit; ×4); a state beyond them, or an
intermediate beyond its range ×4, sets the return value. The generated file
lists the format of every input, output and variable.
"""

from __future__ import annotations

import ctypes
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from dynamics import emit, fast, recurrence
from dynamics.cache import arm_cache
from dynamics.emit import FORMATS, EmitOps, Sym
from dynamics.errors import InvalidRequest
from dynamics.model import Arm

SAMPLES = 4096
SEED = 16
KERNEL_VERSION = "kernel-1"

_FIXED_HELPERS = """\
typedef char pp_arithmetic_shift_required[((-1) >> 1) == -1 ? 1 : -1];

static inline int32_t pp_q(int64_t acc, int shift, int *ovf) {
  int64_t r;
  if (shift > 0) {
    r = (acc + ((int64_t)1 << (shift - 1))) >> shift;
  } else {
    int64_t lim = (int64_t)INT32_MAX >> -shift;
    if (acc > lim || acc < -lim) { *ovf = 1; return 0; }
    r = acc * ((int64_t)1 << -shift);
  }
  *ovf |= (uint64_t)(r + INT32_MAX) > (uint64_t)2 * INT32_MAX;  /* outside +-INT32_MAX */
  return (int32_t)r;
}

static inline int32_t pp_in(double x, double scale, int *ovf) {
  double y = x * scale;
  if (!(y <= 2147483647.0 && y >= -2147483647.0)) {
    *ovf = 1;
    return y > 0 ? INT32_MAX : -INT32_MAX;
  }
  return (int32_t)llrint(y);
}

static inline int32_t pp_trig(double x, int *ovf) {
  if (!(x >= -1.0 && x <= 1.0)) { *ovf = 1; return 0; }
  return (int32_t)llrint(x * 1073741824.0);
}
"""


def _check_format(fmt: str) -> str:
    if fmt not in FORMATS:
        raise InvalidRequest(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}",
                             pointer="/format", value=fmt, known=list(FORMATS))
    return fmt


def sample_states(arm: Arm, count: int = SAMPLES, seed: int = SEED
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The seeded states (count, n) the fixed-point ranges are measured on."""
    rng = np.random.default_rng(seed)
    n, half = arm.dof, count // 2
    q = rng.uniform(arm.min_position, arm.max_position, (count, n))
    out = [q]
    for limit in (arm.max_velocity, arm.max_acceleration):
        inner = rng.uniform(-1.0, 1.0, (half, n))
        corner = rng.choice([-1.0, 1.0], (count - half, n))
        out.append(np.concatenate([inner, corner]) * limit)
    return out[0], out[1], out[2]


def _inputs(ops: EmitOps, arm: Arm, states: tuple[np.ndarray, ...]) -> list[list[Sym]]:
    """Declare the arguments' variables (converted at the boundary)."""
    out: list[list[Sym]] = []
    limits = (np.maximum(np.abs(arm.min_position), np.abs(arm.max_position)),
              arm.max_velocity, arm.max_acceleration)
    for arg, values, limit in zip(("q", "qd", "qdd"), states, limits, strict=True):
        syms = []
        for j in range(arm.dof):
            name, samples = f"{arg}{j}", values[:, j]
            ops.sources[name] = f"{arg}[{j}]"
            if ops.fmt == "fixed":
                if arg == "q" and arm.joints[j].revolute:
                    syms.append(Sym(name=name, samples=samples))  # used by sin/cos only
                    continue
                frac = emit.frac_for(float(limit[j]))
                syms.append(ops.variable(f"pp_in({arg}[{j}], {2.0 ** frac!r}, &ovf)", samples,
                                         frac, name=name))
            else:
                cast = "(float)" if ops.fmt == "float32" else ""
                syms.append(ops.variable(f"{cast}{arg}[{j}]", samples, name=name))
        out.append(syms)
    return out


def _outputs(ops: EmitOps, forces: list[Any]) -> tuple[list[str], list[Sym]]:
    """The assignments to tau and the variables they read."""
    lines, formats, used = [], [], []
    for i, value in enumerate(forces):
        f = Sym(const=0.0) if value is recurrence.O.ZERO else ops.wrap(value)
        sign = "-" if f.base is not None else ""
        f = f.base if f.base is not None else f
        if f.const is not None:
            lines.append(f"  tau[{i}] = {float(f.const)!r};")
            formats.append("constant")
            continue
        used.append(f)
        if ops.fmt == "fixed":
            lines.append(f"  tau[{i}] = {sign}(double){f.name} * {2.0 ** -f.frac!r};")
            formats.append(f"Q{31 - f.frac}.{f.frac}")
        else:
            lines.append(f"  tau[{i}] = {sign}(double){f.name};")
    if ops.fmt == "fixed":
        lines.insert(0, "  /* outputs: " + ", ".join(f"tau[{i}] {x}"
                                                   for i, x in enumerate(formats)) + " */")
    return lines, used


def _body(arm: Arm, fmt: str) -> tuple[list[str], int]:
    """The function body's lines and its number of variables."""
    ops = EmitOps(fmt)
    states = sample_states(arm) if fmt == "fixed" else tuple(
        x[:1] for x in sample_states(arm, 2))
    q, qd, qdd = _inputs(ops, arm, states)
    sw = recurrence.sweep(arm, q, qd, qdd, ops)
    m = [ops.add(sw.p[j], sw.lacc[j]) for j in range(arm.dof)]
    forces = recurrence.forces(arm, sw, m, ops, frozenset())
    out, used = _outputs(ops, forces)
    body = ops.lines(used)
    return body + out, len(body)


def _comment(arm: Arm, fmt: str) -> str:
    name = "".join(ch for ch in arm.name if ch.isalnum() or ch in "_.-")
    return (f"/* phaseplan servo kernel ({KERNEL_VERSION}): the joint forces of arm '{name}'\n"
            f"   (content hash {arm.content_hash}, {arm.dof} joints) by the recurrence of\n"
            f"   R. C. Waters, Mechanical Arm Control (1973), section IV; format {fmt}.\n"
            "   tau = F(q, qd, qdd), SI units (rad or m, /s, /s^2 -> N.m or N).\n"
            "   Returns 0, or non-zero when a fixed-point range overflowed. */\n")


@arm_cache(32)
def _source(arm: Arm, fmt: str) -> str:
    body, count = _body(arm, fmt)
    parts = [_comment(arm, fmt), "#include <math.h>\n#include <stdint.h>\n"]
    if fmt == "fixed":
        parts.append(_FIXED_HELPERS)
    parts.append("int phaseplan_torques(const double *q, const double *qd, "
                 "const double *qdd, double *tau);\n")
    parts.append("int phaseplan_torques(const double *q, const double *qd, "
                 "const double *qdd, double *tau) {")
    parts.append("  int ovf = 0;" if fmt == "fixed" else "  (void)qd; (void)qdd;")
    parts += body
    parts.append("  return ovf;" if fmt == "fixed" else "  return 0;")
    parts.append(f"}}  /* {count} variables */\n")
    return "\n".join(parts)


def source(arm: Arm, fmt: str = "float64") -> str:
    """The C source of the kernel for ``arm`` in ``fmt`` (cached per arm content)."""
    return _source(arm, _check_format(fmt))


def header(arm: Arm, fmt: str = "float64") -> str:
    """The matching header: the entry point and the dof."""
    _check_format(fmt)
    return (_comment(arm, fmt) + "#ifndef PHASEPLAN_KERNEL_H\n#define PHASEPLAN_KERNEL_H\n"
            f"#define PHASEPLAN_DOF {arm.dof}\n#define PHASEPLAN_FORMAT \"{fmt}\"\n"
            "int phaseplan_torques(const double *q, const double *qd, const double *qdd,\n"
            "                      double *tau);\n#endif\n")


def compile_library(arm: Arm, fmt: str, directory: Path, cc: str | None = None,
                    flags: tuple[str, ...] = ("-O2",)) -> Path:
    """Write the kernel to ``directory`` and build a shared library of it with the
    system C compiler; its path. Raises InvalidRequest when no compiler is found."""
    cc = cc or fast.compiler()
    if cc is None:
        raise InvalidRequest("no C compiler found (CC, cc, gcc)", pointer="/format")
    directory.mkdir(parents=True, exist_ok=True)
    src = directory / f"kernel_{fmt}.c"
    src.write_text(source(arm, fmt))
    (directory / f"kernel_{fmt}.h").write_text(header(arm, fmt))
    lib = directory / f"kernel_{fmt}.so"
    subprocess.run([cc, *flags, "-std=c99", "-Wall", "-Werror", "-shared", "-fPIC", "-o",
                    str(lib), str(src), "-lm"], check=True, capture_output=True, timeout=600)
    return lib


def load(path: Path) -> Any:
    """``phaseplan_torques`` of a built library, through ctypes (double pointers)."""
    fn = ctypes.CDLL(str(path)).phaseplan_torques
    ptr = ctypes.POINTER(ctypes.c_double)
    fn.argtypes = [ptr, ptr, ptr, ptr]
    fn.restype = ctypes.c_int
    return fn


def cached_library(arm: Arm, fmt: str) -> Path:
    """The kernel of ``arm`` in ``fmt`` built once into ``fast.cache_dir()``
    (keyed by the arm's content hash, the format and :data:`KERNEL_VERSION`;
    built in a temporary directory and renamed, so concurrent builders race
    harmlessly)."""
    target = fast.cache_dir() / f"kernel_{KERNEL_VERSION}_{arm.content_hash}_{fmt}.so"
    if not target.exists():
        with tempfile.TemporaryDirectory(dir=fast.cache_dir()) as tmp:
            os.replace(compile_library(arm, _check_format(fmt), Path(tmp)), target)
    return target


class Kernel:
    """The exported kernel of one arm and format, loaded through ctypes:
    ``torques(q, qd, qdd)`` for one state (n,) returns (return code, τ (n,))."""

    def __init__(self, arm: Arm, fmt: str) -> None:
        self.arm, self.fmt, self.n = arm, fmt, arm.dof
        self._fn = load(cached_library(arm, fmt))
        self._buf = np.zeros((4, self.n))
        self._ptr = [row.ctypes.data_as(ctypes.POINTER(ctypes.c_double)) for row in self._buf]

    def torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> tuple[int, np.ndarray]:
        b = self._buf
        b[0], b[1], b[2] = q, qd, qdd
        rc = int(self._fn(*self._ptr))
        return rc, b[3].copy()
