"""The ``irw`` command line (also ``python -m irw_symbolic``).

Run-time module: importing it does not import SymPy. Sub-commands that need the derivation
(``check``) import the build-time modules when they run.

Bad input gets one line on stderr naming what is wrong and a non-zero exit, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line: ``irw: error: ...``."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _cmd_check(args) -> int:
    started = time.perf_counter()
    from . import conformance  # build time: SymPy

    results = conformance.run_checks()
    elapsed = time.perf_counter() - started
    failed = [r for r in results if not r.equal]
    if args.json:
        rows = [
            {"equation": r.check.number, "what": r.check.what, "equal": r.equal} for r in results
        ]
        print(json.dumps({"rows": rows, "all_equal": not failed, "seconds": round(elapsed, 3)}))
    else:
        print("Conformance of the derivation with Jia, Yin & Wang (2024), Eqs. (2)-(48)")
        print(conformance.format_table(results))
        print(f"derived and checked in {elapsed:.2f} s")
    return 1 if failed else 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="irw",
        description="Independently rotating wheelset: derivation, conformance with the paper.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    check = sub.add_parser(
        "check", help="derive the models and compare every equation with the paper's"
    )
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.set_defaults(func=_cmd_check)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, OSError) as exc:
        print(f"irw {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("irw: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
