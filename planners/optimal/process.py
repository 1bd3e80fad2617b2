"""The IPOPT baseline in a separate process, with a hard kill at the time limit.

IPOPT is stopped between iterations at the deadline, but building a torque-limited
NLP (seconds) cannot be interrupted in-process, and IPOPT (MUMPS) is not
thread-safe; ``plan_in_subprocess`` runs ``planners.optimal.plan`` in a fresh
'forkserver' process and kills it ``grace`` s after the time limit. Units: s.
"""

from __future__ import annotations

import time
from typing import Any

from planners.motion import Plan
from planners.problem import Problem

METHOD = "optimal"


def _child(conn: Any, problem: Problem, kwargs: dict[str, Any]) -> None:
    from planners.optimal.planner import plan

    conn.send("started")
    try:
        conn.send(plan(problem, **kwargs))
    except Exception as exc:  # reported to the parent, which maps it to a status
        conn.send(exc)
    finally:
        conn.close()


def plan_in_subprocess(problem: Problem, *, warm_start: Plan | None = None,
                       time_limit: float = 10.0, extra_starts: int = 0,
                       segments: int | None = None, graph: str = "sx",
                       grace: float = 1.0) -> Plan:
    """``plan`` in a fresh 'forkserver' process, killed ``grace`` s after
    ``time_limit`` if it has not answered (status "timeout"). The child's own
    start-up (importing casadi) is not counted; the solver cache is the child's.
    Exceptions raised in the child (e.g. InvalidRequest) are re-raised here."""
    import multiprocessing as mp

    from planners.optimal.planner import check_time_limit

    time_limit = check_time_limit(time_limit)
    t0 = time.perf_counter()
    ctx = mp.get_context("forkserver")
    parent, child = ctx.Pipe(duplex=False)
    kwargs = {"warm_start": warm_start, "time_limit": time_limit,
              "extra_starts": extra_starts, "segments": segments, "graph": graph}
    proc = ctx.Process(target=_child, args=(child, problem, kwargs), daemon=True)
    proc.start()
    child.close()
    try:
        if not parent.poll(60.0) or parent.recv() != "started":
            raise TimeoutError("worker did not start")
        if not parent.poll(time_limit + grace):
            raise TimeoutError("killed at the time limit")
        answer = parent.recv()
    except (TimeoutError, EOFError) as exc:
        proc.kill()
        proc.join()
        timed_out = isinstance(exc, TimeoutError)
        reason = (f"worker process {exc} ({time_limit} s)" if timed_out else
                  f"worker process exited without an answer (exit code {proc.exitcode})")
        return Plan.failed(METHOD, "timeout" if timed_out else "failed", reason,
                           time.perf_counter() - t0,
                           solver_status="killed" if timed_out else "worker_died")
    finally:
        parent.close()
    proc.join(5.0)
    if isinstance(answer, Exception):
        raise answer
    return answer
