"""Command line of the face: argument parsing, config loading and dispatch.

Each command's work lives in :mod:`itvms.app.commands` and the face modules it calls
(:mod:`itvms.app.ehl`, :mod:`itvms.app.simulate`, :mod:`itvms.app.fmu`, :mod:`itvms.app.studies`,
:mod:`itvms.app.mainjob`).
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

from itvms import __version__
from itvms.app import commands, ehl, fmu, messages, simulate, sweep, validate
from itvms.app.outputs import check_outputs
from itvms.config import load_config
from itvms.errors import ItvmsError

__all__ = ["main", "build_parser"]


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", metavar="FILE", help="TOML configuration (default: built-in baseline)")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override one configuration value (repeatable), e.g. --set crack.depth_pct=50",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="itvms",
        description="Integrated time-varying mesh stiffness of cracked spur gears, vibration model, FMU and logs.",
    )
    parser.add_argument("--version", action="version", version=f"itvms {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("run", help="main job on the configured (baseline) pair: tables, figures, simulations")
    _common(p)
    p.add_argument("--out", default="out", metavar="DIR", help="output directory (default ./out)")
    p.add_argument("--quick", action="store_true", help="shorter simulations (for smoke tests)")

    p = sub.add_parser("stiffness", help="healthy and cracked mesh stiffness over one revolution")
    _common(p)
    p.add_argument("--out", metavar="TABLE.npz", help="write the stiffness table (.npz)")
    p.add_argument("--csv", metavar="FILE", help="write the curves as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="plot healthy vs cracked")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument(
        "--regularise", type=float, metavar="DEG", help="C1 blend width at jumps (deg of rotation)"
    )
    p.add_argument("--loads", metavar="F1,F2,...", help="load axis of the table: mesh forces in N")

    p = sub.add_parser("ehl", help="solve one line-contact EHL problem (default: baseline pitch point)")
    _common(p)
    ehl.add_arguments(p)

    p = sub.add_parser("simulate", help="vibration response of the configured pair")
    _common(p)
    p.add_argument(
        "--table", metavar="FILE", help="stiffness table (.npz); default: computed from the config"
    )
    simulate.add_arguments(p)

    p = sub.add_parser("fmu", help="Functional Mock-up Unit of the vibration model: `itvms fmu build`")
    _common(p)
    fmu.add_arguments(p)

    p = sub.add_parser("study", help="parameter studies of the paper's section 3")
    _common(p)
    p.add_argument("name", help="study name or 'all'")
    p.add_argument("--out", default="out/studies", metavar="DIR")
    p.add_argument("--workers", type=int, default=None, help="parallel worker processes (default: cores)")

    p = sub.add_parser(
        "sweep",
        help="vibration response sweep over a grid of config keys (resumable; process pool or Dask)",
    )
    sweep.add_arguments(p)

    p = sub.add_parser(
        "validate",
        help="every check against its published source (ISO 6336-1, Hertz, Pan-Hamrock, exact solutions, ...)",
    )
    _common(p)
    validate.add_arguments(p)
    return parser


#: exit code after a closed output pipe (``itvms stiffness --json | head``): 128 + SIGPIPE, what a shell
#: reports for a process ended by SIGPIPE
EXIT_BROKEN_PIPE = 141


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    0 success; 2 an error (one line on stderr: ``itvms: error: ...``, naming the option, the expected
    value and the value got; also for argparse usage errors); 130 interrupted (Ctrl-C);
    :data:`EXIT_BROKEN_PIPE` when stdout was closed by the reader. Python warnings are printed as one
    line ``itvms: warning: <Category>: message`` and collected (:mod:`itvms.app.messages`) for the JSON
    summaries.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    with warnings.catch_warnings():
        # every warning of the package in this run is reported (and collected) once, also when main()
        # runs again in one process; other categories keep Python's default filters
        warnings.filterwarnings("always", category=UserWarning)
        messages.start()
        warnings.showwarning = messages.show_warning
        try:
            check_outputs(args)
            cfg = load_config(args.config, args.overrides) if hasattr(args, "overrides") else None
            return int(commands.dispatch(args, cfg) or 0)
        except ItvmsError as exc:
            print(f"itvms: error: {exc}", file=sys.stderr)
            return 2
        except MemoryError:
            print(
                "itvms: error: out of memory: the problem is too large for this machine (reduce "
                "dynamics.duration_s, dynamics.rate_hz, ehl.nodes or model.points_per_mesh)",
                file=sys.stderr,
            )
            return 2
        except BrokenPipeError:
            _silence_stdout()
            return EXIT_BROKEN_PIPE
        except KeyboardInterrupt:
            print("itvms: interrupted", file=sys.stderr)
            return 130
        finally:
            messages.stop()


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # pragma: no cover - stdout without a file descriptor (tests)
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
