"""The compiled path's cache key and backend (planners.jit)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from planners import jit


def _copy_planners(tmp_path: Path) -> Path:
    folder = tmp_path / "planners"
    shutil.copytree(Path(jit.__file__).parent, folder,
                    ignore=shutil.ignore_patterns("__pycache__"))
    return folder


def test_cache_key_follows_every_planner_module(tmp_path: Path) -> None:
    """Editing any planner module, in a subpackage too, changes the key: numba's own
    check would miss an edit to a callee in another file, and a kernel freezes the
    constants it imports when it compiles."""
    folder = _copy_planners(tmp_path)
    key = jit.source_key(folder)
    assert key == jit.source_key(Path(jit.__file__).parent)
    modules = sorted(folder.rglob("*.py"))
    names = {p.relative_to(folder).as_posix() for p in modules}
    assert {"switching/profile.py", "switching/synchronize.py",
            "switching/freevia/descend.py", "checks/deviation.py"} <= names
    for path in modules:
        text = path.read_bytes()
        path.write_bytes(text + b"\n# edited\n")
        assert jit.source_key(folder) != key, path.name
        path.write_bytes(text)
    assert jit.source_key(folder) == key


def test_cache_directory_carries_the_key_and_explicit_dir_is_respected(tmp_path: Path) -> None:
    code = "import os, planners.jit as j; print(os.environ['NUMBA_CACHE_DIR'])"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["PHASEPLAN_CACHE"] = str(tmp_path)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == str(tmp_path / f"numba-{jit.source_key()}")
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == str(tmp_path / "mine")


def test_backend_is_numba_unless_switched_off() -> None:
    """numba is a dependency: the planner runs compiled unless PHASEPLAN_NO_JIT asks
    for the interpreted reference."""
    off = os.environ.get("PHASEPLAN_NO_JIT", "") not in ("", "0")
    assert jit.ENABLED is not off and jit.BACKEND.startswith("numba") is not off, jit.BACKEND
