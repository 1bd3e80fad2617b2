"""The ``phaseplan`` command.

    phaseplan serve [--host 127.0.0.1] [--port 8000] [--workers N]
    phaseplan plan REQUEST.json [--methods switching,optimal,topp] [--plot OUT.png]
                    [ROBOT OPTIONS] [--url URL]
    phaseplan batch IN.jsonl -o OUT.jsonl [--workers N] [--executor process|dask]
                    [--address ADDR] [--timeout S] [ROBOT OPTIONS] [--url URL]
    phaseplan servo --url URL [--robot NAME] [--controller NAME] [REQUEST.json]
                    [--compare] [--typical-plan ID] [--json] [--plot OUT.png] [ROBOT OPTIONS]
    phaseplan kernel ROBOT [--format float64|float32|fixed] [--header] [-o OUT.c]
                    [ROBOT OPTIONS] [--url URL]

ROBOT OPTIONS (``service.robotfile``): --robot-file FILE.urdf|FILE.json
[--robot-name NAME] [--base-link LINK] [--tool-link LINK] [--lock JOINT=VALUE]...
[--max-acceleration JOINT=VALUE]...; ``--url``: robots stored in that service.
    phaseplan opcount [--robot NAME] [--locked 4,5]

Errors are one line on stderr (``phaseplan: <code>: <message>``) and a
non-zero exit: 2 for usage and bad input, 1 for everything else. No tracebacks.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

from dynamics.errors import PhaseplanError
from planners import methods as plan_methods


class CliError(Exception):
    def __init__(self, code: str, message: str, exit_code: int = 2) -> None:
        super().__init__(message)
        self.code, self.exit_code = code, exit_code


def _read_json(path: str) -> Any:
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text()
    except OSError as exc:
        raise CliError("io_error", f"cannot read {path}: {exc.strerror}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise CliError("malformed_json", f"{path}: {exc}") from None


def _validated(data: Any, methods: str | None) -> dict[str, Any]:
    from pydantic import ValidationError

    from service.schemas import PlanRequest

    if methods and isinstance(data, dict):
        data = {**data, "methods": [m.strip() for m in methods.split(",") if m.strip()]}
    try:
        return PlanRequest.model_validate(data).model_dump(mode="json", exclude_none=True)
    except ValidationError as exc:
        from service.errors import validation_errors

        e = exc.errors()[0]  # the same JSON pointer as the service's 422 answer
        item = validation_errors([{**e, "loc": ("body", *e["loc"])}])[0]
        raise CliError("validation_error", f"{item['pointer'] or '/'}: {e['msg']}") from None


def cmd_plan(args: argparse.Namespace) -> int:
    from planners import pipeline
    from service import robotfile
    from service.worker import run_request

    req = _validated(_read_json(args.request), args.methods)
    rows = robotfile.file_rows(args)
    if rows and req["robot"] not in rows:
        raise CliError("invalid_request", f"the request names robot {req['robot']!r} but "
                       f"--robot-file defines {next(iter(rows))!r} (use --robot-name)")
    arm = robotfile.arm(req["robot"], rows, args.url)
    pipeline.warm_up()  # load the compiled kernels first: compute times are the planners' own
    out = run_request(req, arm=arm)
    if out["status"] != "ok":
        err = out["error"]
        ptr = (err.get("errors") or [{}])[0].get("pointer", "")
        raise CliError(err["code"], f"{err['detail']}" + (f" (at {ptr})" if ptr else ""))
    if args.plot:
        from service import plots

        fmt = "svg" if args.plot.endswith(".svg") else "png"
        Path(args.plot).write_bytes(plots.render(out["response"], args.kind, fmt, arm))
    if args.table:
        print(_table(out["response"]["comparison"]))
        return 0
    json.dump(out["response"], sys.stdout)
    sys.stdout.write("\n")
    return 0


def _table(comparison: dict[str, Any]) -> str:
    """The comparison of a plan response as the library's fixed-width table."""
    from planners.checks.compare import Comparison, ComparisonRow, format_table

    rows = tuple(ComparisonRow(**{**r, "violations": tuple(r.get("violations", ()))})
                 for r in comparison["rows"])
    return format_table(Comparison(rows, comparison["best"], comparison["best_duration"]))


def cmd_batch(args: argparse.Namespace) -> int:
    from service import batch, robotfile

    try:
        lines = Path(args.input).read_text().splitlines()
    except OSError as exc:
        raise CliError("io_error", f"cannot read {args.input}: {exc.strerror}") from None
    rows = robotfile.rows_for_lines(lines, robotfile.file_rows(args), args.url)
    try:
        summary = batch.run(lines, args.output, workers=args.workers, executor=args.executor,
                            address=args.address, timeout=args.timeout, robots=rows)
    except batch.SchedulerUnreachable as exc:
        raise CliError("dask_unreachable", str(exc), exit_code=1) from None
    print(json.dumps(summary), file=sys.stderr)
    if not summary["error"]:
        return 0
    bad = summary["error_lines"]
    shown = ", ".join(map(str, bad[:20])) + (f" and {len(bad) - 20} more" if len(bad) > 20
                                               else "")
    print(f"phaseplan: batch: {len(bad)} of {summary['total']} lines failed: {shown} "
          f"(their errors are in {args.output})", file=sys.stderr)
    return 2 if summary["bad_input"] else 1


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn
    from pydantic import ValidationError

    from service.settings import Settings

    try:
        settings = Settings()
    except ValidationError as exc:
        e = exc.errors()[0]
        var = "PHASEPLAN_" + "_".join(str(p) for p in e["loc"]).upper()
        raise CliError("invalid_setting",
                       f"{var}={e.get('input')!r}: {e['msg']}".replace("\n", " ")) from None
    host = args.host or settings.host
    port = settings.port if args.port is None else args.port
    workers = args.workers or settings.workers or os.cpu_count() or 1
    from service import metrics

    # one metrics folder for every process of this service, emptied: counters start at 0
    folder = metrics.folder(settings.db_path, settings.metrics_dir)
    metrics.clear(folder)
    os.environ[metrics.ENV] = str(folder)
    # uvicorn's "auto" picks httptools and uvloop (dependencies): its fastest parser/loop
    uvicorn.run("service.app:app", host=host, port=port, workers=workers, log_level="info")
    return 0


def cmd_servo(args: argparse.Namespace) -> int:
    from service import robotfile
    from servo import client
    from servo import report as servo_report

    request = _read_json(args.request) if args.request else None
    robot = args.robot or (request.get("robot") if isinstance(request, dict) else None)
    if not robot:
        raise CliError("invalid_request", "--robot is required when the request names no robot")
    rows = robotfile.file_rows(args, name=robot)
    for row in rows.values():  # the service plans with the file's robot: upload it
        robotfile.upload(args.url, row)
    arm = robotfile.arm(robot, rows, args.url)
    if args.compare:
        report = client.compare(args.url, robot, request, plot=args.plot,
                                typical_plan=args.typical_plan, arm=arm)
    else:
        report = client.run(args.url, robot, args.controller, request, plot=args.plot,
                            typical_plan=args.typical_plan, arm=arm)
    if args.json or (not args.table and not sys.stdout.isatty()):
        json.dump(report, sys.stdout, default=float)
        sys.stdout.write("\n")
        return 0
    plan = report["plan"]
    print(f"{robot}: plan {plan['id']} ({plan['method']}, {plan['duration']:.3f} s, "
          f"{plan['segments']} segments), 1 kHz servo on the Pinocchio plant")
    if "typical" in report:
        t = report["typical"]
        print(f"typical trajectory: plan {t['plan_id']}, {t['knots']} knots {t['spacing']} s "
              f"apart, nearby = within {t['radius_q']} rad and {t['radius_qd']} rad/s")
    print(servo_report.text_table(report.get("controllers") or [report["report"]]))
    if args.plot:
        print(f"plot: {report['plot']}")
    return 0


def cmd_kernel(args: argparse.Namespace) -> int:
    from dynamics import kernel
    from service import robotfile

    arm = robotfile.arm(args.robot, robotfile.file_rows(args, name=args.robot), args.url)
    text = kernel.header(arm, args.format) if args.header else kernel.source(arm, args.format)
    if args.output is None:
        sys.stdout.write(text)
        return 0
    out = Path(args.output)
    try:
        out.write_text(kernel.source(arm, args.format))
        out.with_suffix(".h").write_text(kernel.header(arm, args.format))
    except OSError as exc:
        raise CliError("io_error", f"cannot write {out}: {exc.strerror}") from None
    print(f"wrote {out} and {out.with_suffix('.h')}", file=sys.stderr)
    return 0


def cmd_opcount(args: argparse.Namespace) -> int:
    from dynamics import opcount, robots

    try:
        locked = [int(x) for x in args.locked.split(",") if x.strip()] if args.locked else []
    except ValueError:
        raise CliError("invalid_request", f"--locked must be comma-separated joint indices, "
                       f"got {args.locked!r}") from None
    print(opcount.format_table(opcount.counts(robots.get(args.robot), locked=locked)))
    return 0


def _servo_parser(sub: Any) -> None:
    from service import robotfile
    from servo import catalog

    epilog = (f"controllers (--controller):\n{catalog.describe()}\n\n"
              f"default motion (no REQUEST.json): {catalog.DEFAULT_MOTION}.\n"
              "Output: a table (worst joint per column) on a terminal, the JSON report "
              "when piped (the contract's); --table or --json to choose.")
    s = sub.add_parser("servo", help="simulate a servo tracking a plan from a server",
                       epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("--url", required=True)
    s.add_argument("--robot", default=None,
                   help="the robot (must match the request's; default: the request's)")
    s.add_argument("--controller", default="exact", help="see the list below (default: exact)")
    s.add_argument("--compare", action="store_true", help="every controller side by side")
    s.add_argument("--typical-plan", default=None, metavar="ID",
                   help="the typical controller uses plan ID's stored typical trajectory "
                        "(default: the followed plan, stored with options.typical)")
    s.add_argument("--json", action="store_true", help="print the JSON report")
    s.add_argument("--table", action="store_true", help="print the table, also when piped")
    s.add_argument("--plot", default=None)
    s.add_argument("request", nargs="?", default=None)
    robotfile.add_arguments(s, name_option=False, url_option=False)  # the name: --robot
    s.set_defaults(func=cmd_servo)


def parser() -> argparse.ArgumentParser:
    from service import robotfile

    p = argparse.ArgumentParser(prog="phaseplan", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("serve", help="run the HTTP service")
    s.add_argument("--host", default=None)
    s.add_argument("--port", type=int, default=None)
    s.add_argument("--workers", type=int, default=None,
                   help="uvicorn processes (default: PHASEPLAN_WORKERS, else one per core)")
    s.set_defaults(func=cmd_serve)
    s = sub.add_parser("plan", help="plan one request, JSON to stdout")
    s.add_argument("request", help="REQUEST.json, or - for stdin")
    s.add_argument("--methods", default=None,
                   help=f"comma-separated, any of: {','.join(plan_methods.NAMES)}")
    s.add_argument("--plot", default=None, help="write a plot (.png or .svg)")
    s.add_argument("--kind", default="time", choices=["time", "phase"])
    s.add_argument("--table", action="store_true",
                   help="print the methods' comparison table instead of the JSON")
    robotfile.add_arguments(s)
    s.set_defaults(func=cmd_plan)
    s = sub.add_parser("batch", help="plan every line of a JSONL file")
    s.add_argument("input")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    s.add_argument("--executor", choices=["process", "dask"], default="process")
    s.add_argument("--address", default=None, help="dask scheduler address")
    s.add_argument("--timeout", type=float, default=300.0, help="s per item")
    robotfile.add_arguments(s)
    s.set_defaults(func=cmd_batch)
    _servo_parser(sub)
    s = sub.add_parser("kernel", help="the exported servo kernel: C for the arm's torques")
    s.add_argument("robot", help="a robot name (built-in, --robot-file's or --url's)")
    s.add_argument("--format", choices=["float64", "float32", "fixed"], default="float64")
    s.add_argument("--header", action="store_true", help="print the header instead")
    s.add_argument("-o", "--output", default=None,
                   help="write OUT.c and OUT.h (default: the source to stdout)")
    robotfile.add_arguments(s, name_option=False)  # the name: ROBOT
    s.set_defaults(func=cmd_kernel)
    s = sub.add_parser("opcount", help="operation counts: recurrence vs Lagrange")
    s.add_argument("--robot", default="puma560")
    s.add_argument("--locked", default="", help="comma-separated locked joint indices")
    s.set_defaults(func=cmd_opcount)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return int(args.func(args))
    except CliError as exc:
        print(f"phaseplan: {exc.code}: {exc}", file=sys.stderr)
        return exc.exit_code
    except PhaseplanError as exc:
        print(f"phaseplan: {exc.code}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("phaseplan: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        print(f"phaseplan: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
