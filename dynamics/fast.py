"""The speed route: the recurrence compiled to C.

The recurrence is built once on casadi SX symbols (``recurrence.casadi_function``
and ``casadi_terms_function``), ``casadi.CodeGenerator`` writes C source for it,
a small driver loops it over a batch of states, and the system C compiler
(``$CC``, else ``cc`` or ``gcc``) builds a shared library at first use. The
library is cached under ``$PHASEPLAN_CACHE`` (else ``$XDG_CACHE_HOME/phaseplan``,
else ``~/.cache/phaseplan``), keyed by a hash of the arm's constants, the casadi
version and this module's code version, so later processes load it in ~1 ms.
The last link's pseudo-inertia is an *input* of the compiled functions (its 10
entries), not a constant: an arm with a payload (``Arm.with_payload``) runs the
same library as the bare arm, so a request's payload never waits for a compiler.
Calls go through ctypes with preallocated buffers for single states.

If no compiler is found or compilation fails, :class:`Compiled` falls back to the
numpy recurrence, says so in ``backend`` (``"numpy"``) and ``reason``, and warns
once. Locked joints are not supported here (use ``recurrence.torques``).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from dynamics import recurrence
from dynamics.cache import arm_cache
from dynamics.config import CONFIG
from dynamics.model import Arm

CODE_VERSION = "fast-2"

_DRIVER = """
#include <string.h>
extern int pp_tau(const double** arg, double** res, long long int* iw, double* w, int mem);
extern int pp_terms(const double** arg, double** res, long long int* iw, double* w, int mem);

int pp_tau_batch(long long count, const double* q, const double* qd, const double* qdd,
                 const double* hand, double* tau) {
  const double* arg[%(tau_arg)d]; double* res[%(tau_res)d];
  long long int iw[%(tau_iw)d + 1]; double w[%(tau_w)d + 1];
  for (long long k = 0; k < count; ++k) {
    arg[0] = q + k * %(n)d; arg[1] = qd + k * %(n)d; arg[2] = qdd + k * %(n)d;
    arg[3] = hand; res[0] = tau + k * %(n)d;
    if (pp_tau(arg, res, iw, w, 0)) return 1;
  }
  return 0;
}

int pp_terms_batch(long long count, const double* q, const double* qd, const double* hand,
                   double* d, double* e) {
  const double* arg[%(terms_arg)d]; double* res[%(terms_res)d];
  long long int iw[%(terms_iw)d + 1]; double w[%(terms_w)d + 1];
  for (long long k = 0; k < count; ++k) {
    arg[0] = q + k * %(n)d; arg[1] = qd + k * %(n)d; arg[2] = hand;
    res[0] = d + k * %(n)d * %(n)d; res[1] = e + k * %(n)d;
    if (pp_terms(arg, res, iw, w, 0)) return 1;
  }
  return 0;
}
"""


#: The entries of the last link's pseudo-inertia J passed to the compiled code.
HAND = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2), (0, 3), (1, 3), (2, 3), (3, 3))


def hand_parameters(arm: Arm) -> np.ndarray:
    """The last link's pseudo-inertia J_n as the compiled functions take it (10,)."""
    j = arm.pseudo_inertias()[-1]
    return np.array([j[a, b] for a, b in HAND])


def arm_key(arm: Arm) -> str:
    """A hash of everything the compiled code depends on (the last link's inertia
    is an input, not part of it)."""
    import casadi

    version = getattr(casadi, "__version__", "?")
    h = hashlib.sha256(f"{CODE_VERSION}/{version}/{arm.dof}".encode())
    for j in arm.joints:
        h.update(j.kind.encode())
        for m in (j.C0, j.Cs, j.Cc, j.Q):
            h.update(np.ascontiguousarray(m, dtype=float).tobytes())
    for m in (arm.pseudo_inertias()[:-1], arm.gravity, arm.base):
        h.update(np.ascontiguousarray(m, dtype=float).tobytes())
    return h.hexdigest()[:24]


def cache_dir() -> Path:
    """Where compiled libraries are kept (created if needed; ``dynamics.config``)."""
    return CONFIG.cache()


def compiler() -> str | None:
    """The C compiler to use, or None."""
    for cand in (CONFIG.compiler, "cc", "gcc"):
        if cand and shutil.which(cand):
            return cand
    return None


def _functions(arm: Arm) -> tuple[Any, Any]:
    """(q, qd, qdd, hand) -> tau and (q, qd, hand) -> (D, E) on casadi symbols, the
    last link's J (and so G) built from the 10 ``hand`` inputs."""
    import casadi as ca

    from dynamics import ops as O

    cops = O.casadi_ops()
    n = arm.dof
    q, qd, qdd = (ca.SX.sym(s, n) for s in ("q", "qd", "qdd"))
    hand = ca.SX.sym("hand", len(HAND))
    j = ca.SX.zeros(4, 4)
    for i, (a, b) in enumerate(HAND):
        j[a, b] = j[b, a] = hand[i]
    g = ca.mtimes(ca.DM(arm.gravity_h()).reshape((4, 1)), j[:, 3].T)
    last = (j, g)
    tau = recurrence.torques(arm, q, qd, qdd, ops=cops, last=last)
    d, e = recurrence.terms(arm, q, qd, ops=cops, last=last)
    return (ca.Function("pp_tau", [q, qd, qdd, hand], [ca.densify(tau)]),
            ca.Function("pp_terms", [q, qd, hand], [ca.densify(d), ca.densify(e)]))


def build_library(arm: Arm, cc: str, directory: Path) -> Path:
    """Generate, compile and cache the shared library for ``arm``; its path."""
    import casadi as ca

    target = directory / f"pp_{arm_key(arm)}.so"
    if target.exists():
        return target
    tau, terms = _functions(arm)
    sizes = {"n": arm.dof}
    for tag, fn in (("tau", tau), ("terms", terms)):
        sizes.update({f"{tag}_arg": fn.sz_arg(), f"{tag}_res": fn.sz_res(),
                      f"{tag}_iw": fn.sz_iw(), f"{tag}_w": fn.sz_w()})
    with tempfile.TemporaryDirectory(dir=directory) as tmp:
        gen = ca.CodeGenerator("pp_gen.c", {"with_header": False, "casadi_int": "long long int"})
        gen.add(tau)
        gen.add(terms)
        gen.generate(tmp + os.sep)
        driver = Path(tmp) / "pp_driver.c"
        driver.write_text(_DRIVER % sizes)
        out = Path(tmp) / "lib.so"
        cmd = [cc, "-O2", "-shared", "-fPIC", "-o", str(out), str(Path(tmp) / "pp_gen.c"),
               str(driver), "-lm"]
        subprocess.run(cmd, check=True, capture_output=True, timeout=300)
        os.replace(out, target)  # atomic: concurrent builders race harmlessly
    return target


class Compiled:
    """Compiled torques and D/E for one arm (see module doc).

    ``torques(q, qd, qdd)`` and ``terms(q, qd)`` accept one state (n,) or a
    batch (B, n) and return arrays like ``recurrence.torques`` / ``terms``.
    ``backend`` is ``"c"`` or ``"numpy"`` (fallback, with ``reason``).
    Not thread-safe for single states (shared buffers); batches are."""

    def __init__(self, arm: Arm, *, cc: str | None = None, cache: Path | None = None) -> None:
        """``cc``: the C compiler (default: ``compiler()``); ``cache``: the folder of
        compiled libraries (default: ``cache_dir()``)."""
        self.arm, self.n = arm, arm.dof
        self.backend, self.reason = "numpy", ""
        self._lib: Any = None
        cc = cc or compiler()
        if cc is None:
            self.reason = "no C compiler found (CC, cc, gcc)"
        else:
            try:
                self.path = build_library(arm, cc, cache or cache_dir())
                self._lib = ctypes.CDLL(str(self.path))
                self.backend = "c"
            except (OSError, subprocess.SubprocessError) as exc:
                self.reason = f"compilation failed: {exc}"
        if self._lib is None:
            warnings.warn(f"dynamics.fast: using the numpy recurrence ({self.reason})",
                          RuntimeWarning, stacklevel=2)
            return
        p = ctypes.c_void_p
        self._hand = np.ascontiguousarray(hand_parameters(arm))
        self._hand_ptr = self._hand.ctypes.data
        self._tau_fn = self._lib.pp_tau_batch
        self._tau_fn.argtypes = [ctypes.c_longlong, p, p, p, p, p]
        self._terms_fn = self._lib.pp_terms_batch
        self._terms_fn.argtypes = [ctypes.c_longlong, p, p, p, p, p]
        self._buf = np.zeros((6, self.n))
        self._dbuf = np.zeros((self.n, self.n))
        self._ptr = [self._buf[i].ctypes.data for i in range(6)]
        self._dptr = self._dbuf.ctypes.data

    def torques(self, q: Any, qd: Any, qdd: Any) -> np.ndarray:
        """τ (..., n) in N·m / N for states (..., n)."""
        if self._lib is None:
            return np.asarray(recurrence.torques(self.arm, q, qd, qdd))
        if _batch(q, qd, qdd, self.n):  # the planner's hot path: no copies, no checks
            out = np.empty(q.shape)
            self._tau_fn(q.shape[0], q.ctypes.data, qd.ctypes.data, qdd.ctypes.data,
                         self._hand.ctypes.data, out.ctypes.data)
            return out
        q = np.asarray(q, dtype=float)
        if q.shape == (self.n,):
            b = self._buf
            b[0], b[1], b[2] = q, qd, qdd
            self._tau_fn(1, self._ptr[0], self._ptr[1], self._ptr[2], self._hand.ctypes.data,
                         self._ptr[3])
            return b[3].copy()
        shape = np.broadcast_shapes(q.shape, np.shape(qd), np.shape(qdd))
        args = [np.ascontiguousarray(np.broadcast_to(x, shape), dtype=float)
                for x in (q, qd, qdd)]
        self.arm.check_q(args[0], "q")
        out = np.empty(shape)
        count = int(np.prod(shape[:-1]))
        self._tau_fn(count, *(a.ctypes.data for a in args), self._hand.ctypes.data,
                     out.ctypes.data)
        return out

    def torques_at(self, count: int, address: int) -> bool:
        """τ for ``count`` states packed at ``address``: a C-contiguous float64 block
        (4, count, n) of q, qd, qdd and room for τ (written into its last quarter),
        for callers that hold the block (one C call, no checks). False (nothing
        written) without the C backend: then use :meth:`torques`."""
        if self._lib is None:
            return False
        step = count * self.n * 8
        return not self._tau_fn(count, address, address + step, address + 2 * step,
                                self._hand_ptr, address + 3 * step)

    def terms(self, q: Any, qd: Any) -> tuple[np.ndarray, np.ndarray]:
        """(D (..., n, n), E (..., n)) for states (..., n)."""
        if self._lib is None:
            d, e = recurrence.terms(self.arm, q, qd)
            return np.asarray(d), np.asarray(e)
        shape = np.broadcast_shapes(np.shape(q), np.shape(qd))
        args = [np.ascontiguousarray(np.broadcast_to(x, shape), dtype=float) for x in (q, qd)]
        self.arm.check_q(args[0], "q")
        d = np.empty((*shape, self.n))
        e = np.empty(shape)
        count = int(np.prod(shape[:-1]))
        self._terms_fn(count, args[0].ctypes.data, args[1].ctypes.data,
                       self._hand.ctypes.data, d.ctypes.data, e.ctypes.data)
        return d, e


def _batch(q: Any, qd: Any, qdd: Any, n: int) -> bool:
    """Whether q, qd, qdd are already one C-contiguous float64 batch (m, n) of finite
    numbers, to be passed as they are."""
    return (type(q) is np.ndarray and type(qd) is np.ndarray and type(qdd) is np.ndarray
            and q.ndim == 2 and q.shape[1] == n and q.shape == qd.shape == qdd.shape
            and all(a.dtype == np.float64 and a.flags.c_contiguous for a in (q, qd, qdd))
            and bool(np.isfinite(q).all()))


@arm_cache(64)
def compiled(arm: Arm) -> Compiled:
    """A cached :class:`Compiled` per arm (by its content)."""
    return Compiled(arm)
