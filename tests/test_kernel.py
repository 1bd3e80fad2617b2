"""The exported servo kernel (``dynamics.kernel``): each format compiled with the
system C compiler, called through ctypes on seeded states, compared with
Pinocchio's RNEA (built independently by ``dynamics.oracle``).

Relative error of one state: max_i |τ_i − τ_pin,i| / max_i |τ_pin,i|.
Bounds (documented in docs/servo.md): float64 1e-12, float32 1e-5, fixed 1e-6.
"""

from __future__ import annotations

import ctypes
import re
import subprocess
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from dynamics import fast, kernel, oracle, robots
from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from tests.conftest import BUILTIN

pytestmark = pytest.mark.skipif(fast.compiler() is None, reason="needs a C compiler")

BOUND = {"float64": 1e-12, "float32": 1e-5, "fixed": 1e-6}
STATES = 300
P = ctypes.POINTER(ctypes.c_double)
Kernel = Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[int, np.ndarray]]


@pytest.fixture(scope="module")
def build(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str, str], Kernel]:
    cache: dict[tuple[str, str], Kernel] = {}

    def get(name: str, fmt: str) -> Kernel:
        if (name, fmt) not in cache:
            arm = robots.get(name)
            lib = kernel.compile_library(arm, fmt, tmp_path_factory.mktemp(f"{name}-{fmt}"))
            fn = kernel.load(lib)

            def call(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                     fn: ctypes._CFuncPtr = fn, n: int = arm.dof) -> tuple[int, np.ndarray]:
                out = np.zeros(n)
                args = [np.ascontiguousarray(x, dtype=float) for x in (q, qd, qdd)]
                rc = fn(*(a.ctypes.data_as(P) for a in args), out.ctypes.data_as(P))
                return int(rc), out

            cache[name, fmt] = call
        return cache[name, fmt]

    return get


def _states(arm: Arm, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seeded states within the arm's limits (a different seed from the one the
    fixed-point ranges were measured on)."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(arm.min_position, arm.max_position, (STATES, arm.dof))
    qd = rng.uniform(-1, 1, (STATES, arm.dof)) * arm.max_velocity
    qdd = rng.uniform(-1, 1, (STATES, arm.dof)) * arm.max_acceleration
    return q, qd, qdd


@pytest.mark.parametrize("fmt", kernel.FORMATS)
@pytest.mark.parametrize("name", BUILTIN)
def test_kernel_matches_pinocchio(build: Callable[[str, str], Kernel], name: str,
                                  fmt: str) -> None:
    arm = robots.get(name)
    pin = oracle.for_arm(arm)
    call = build(name, fmt)
    q, qd, qdd = _states(arm, 7)
    worst = 0.0
    for k in range(STATES):
        rc, tau = call(q[k], qd[k], qdd[k])
        ref = pin.rnea(q[k], qd[k], qdd[k])
        rel = float(np.max(np.abs(tau - ref)) / np.max(np.abs(ref)))
        assert rc == 0, f"{name} {fmt}: overflow at q={q[k]!r}, qd={qd[k]!r}, qdd={qdd[k]!r}"
        assert rel <= BOUND[fmt], (f"{name} {fmt}: relative error {rel:.3g} at "
                                   f"q={q[k]!r}, qd={qd[k]!r}, qdd={qdd[k]!r}")
        worst = max(worst, rel)
    if fmt != "float64":  # the reduced formats really are reduced
        assert worst > 1e-12, f"{name} {fmt}: {worst:.3g} looks like float64"


def test_fixed_point_flags_overflow_and_floats_do_not(
        build: Callable[[str, str], Kernel]) -> None:
    arm = robots.get("puma560")
    q, zero = np.full(6, 0.3), np.zeros(6)
    fixed = build("puma560", "fixed")
    assert fixed(q, arm.max_velocity, arm.max_acceleration)[0] == 0  # a corner of the box
    assert fixed(q, 10 * arm.max_velocity, zero)[0] != 0  # beyond the input format
    assert fixed(q, 3 * arm.max_velocity, zero)[0] != 0  # q̇² beyond its intermediate range
    assert fixed(q, zero, np.full(6, np.nan))[0] != 0
    assert fixed(np.full(6, np.nan), zero, zero)[0] != 0
    for fmt in ("float64", "float32"):
        rc, tau = build("puma560", fmt)(q, 10 * arm.max_velocity, zero)
        assert rc == 0 and np.all(np.isfinite(tau))


def test_source_is_self_contained_and_fixed_is_integer() -> None:
    arm = robots.get("stanford")  # a prismatic joint too
    for fmt in kernel.FORMATS:
        src = kernel.source(arm, fmt)
        assert set(re.findall(r"#include <([^>]+)>", src)) == {"math.h", "stdint.h"}
        assert src.count("int phaseplan_torques(const double *q, const double *qd, "
                         "const double *qdd, double *tau)") == 2  # prototype + definition
    fixed = kernel.source(arm, "fixed")
    decls = re.findall(r"^  const (\w+) v\d+ =", fixed, flags=re.M)
    assert decls and set(decls) == {"int32_t"}
    assert "double" not in "\n".join(line for line in fixed.splitlines()
                                     if line.startswith("  const int32_t v"))
    assert re.search(r"tau\[2\] .*Q-?\d+\.\d+", fixed)  # the outputs' formats are listed


def test_header_compiles_with_a_caller(tmp_path: Path) -> None:
    arm = robots.get("ur5")
    (tmp_path / "phaseplan_kernel.h").write_text(kernel.header(arm, "float32"))
    (tmp_path / "k.c").write_text(kernel.source(arm, "float32"))
    (tmp_path / "main.c").write_text(
        '#include <stdio.h>\n#include "phaseplan_kernel.h"\n'
        "int main(void) { double z[PHASEPLAN_DOF] = {0}, t[PHASEPLAN_DOF];\n"
        '  int rc = phaseplan_torques(z, z, z, t); printf("%d %.6f\\n", rc, t[1]);\n'
        "  return rc; }\n")
    cc = fast.compiler()
    assert cc is not None
    subprocess.run([cc, "-std=c99", "-Wall", "-Werror", "-o", str(tmp_path / "a"),
                    str(tmp_path / "main.c"), str(tmp_path / "k.c"), "-lm"], check=True)
    out = subprocess.run([str(tmp_path / "a")], capture_output=True, text=True, check=True)
    rc, t1 = out.stdout.split()
    ref = oracle.for_arm(arm).rnea(np.zeros(6), np.zeros(6), np.zeros(6))[1]
    assert rc == "0" and float(t1) == pytest.approx(ref, rel=1e-5, abs=1e-5)


def test_bad_format_names_the_field() -> None:
    with pytest.raises(InvalidRequest) as exc:
        kernel.source(robots.get("puma560"), "float16")
    assert exc.value.pointer == "/format"
