"""Command line of the face: argument parsing, config loading and dispatch.

Each command's work lives in :mod:`itvms.app.commands` and the face modules it calls
(:mod:`itvms.app.cmd_ehl`, :mod:`itvms.app.simulate`, :mod:`itvms.app.cmd_fmu`, :mod:`itvms.app.cmd_studies`,
:mod:`itvms.app.mainjob`).
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Callable

from dynamics.models import MODELS
from itvms import __version__
from itvms.app import cmd_ehl, cmd_fmu, cmd_validate, commands, interrupts, messages, simulate, sweep
from itvms.app.arguments import check_values
from itvms.app.outputs import check_outputs
from itvms.config import Config, load_config
from itvms.errors import ItvmsError, storage_error
from itvms.studies import STUDIES, STUDY_NAMES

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


def _study_list() -> str:
    return "".join(f"\n  {n:<9} {s.title} ({s.figure})" for n, s in STUDIES.items())


_EPILOG = "--config FILE and --set SECTION.KEY=VALUE select the configuration (keys: configs/baseline.toml)."


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="itvms",
        description="Integrated time-varying mesh stiffness of cracked spur gears, vibration model, FMU and logs.",
        epilog="Run `itvms COMMAND --help` for what a command does and its options.",
    )
    parser.add_argument("--version", action="version", version=f"itvms {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name: str, help: str, description: str, epilog: str | None = _EPILOG) -> argparse.ArgumentParser:
        return sub.add_parser(
            name,
            help=help,
            description=description,
            epilog=epilog,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )

    _add_core_commands(add)
    _add_dynamics_commands(add)
    _add_study_commands(add)
    return parser


#: adds one sub-command parser: ``add(name, help, description, epilog=...)``
_Add = Callable[..., argparse.ArgumentParser]


def _add_core_commands(add: _Add) -> None:
    """``run``, ``stiffness``, ``ehl``."""
    p = add(
        "run",
        "main job on the configured (baseline) pair: tables, figures, simulations, logs, FMU, summary",
        "Main job on the configured pair (default: the built-in Table 1 baseline): mesh stiffness of the\n"
        "dry, lubricated and lubricated+rough models for a root and a surface crack (curves, figures),\n"
        "the healthy and cracked stiffness tables, W-M surface figures, healthy and cracked vibration\n"
        "simulations with MCAP and rerun logs, the FMI 2.0/3.0 FMUs (skipped without a C compiler) and\n"
        "summary.json / summary.md in --out.",
    )
    _common(p)
    p.add_argument("--out", default="out", metavar="DIR", help="output directory (default ./out)")
    p.add_argument("--quick", action="store_true", help="shorter simulations (for smoke tests)")

    p = add(
        "stiffness",
        "healthy and cracked mesh stiffness over one revolution",
        "Healthy and cracked mesh stiffness of the configured pair over one revolution of the cracked\n"
        "gear; prints the means over the revolution, the cracked tooth's meshing interval and its\n"
        "single/double-contact regions (N/m, both curves over the same windows), the largest reductions\n"
        "and, for a lubricated model, the film thickness; optionally writes the table, CSV and a plot.",
    )
    _common(p)
    p.add_argument("--out", metavar="TABLE.npz", help="write the stiffness table (.npz)")
    p.add_argument("--csv", metavar="FILE", help="write the curves as CSV")
    p.add_argument("--plot", metavar="FILE.png", help="plot healthy vs cracked")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument(
        "--regularise", type=float, metavar="DEG", help="C1 blend width at jumps (deg of rotation)"
    )
    p.add_argument("--loads", metavar="F1,F2,...", help="load axis of the table: mesh forces in N")
    p.add_argument(
        "--ensemble",
        type=int,
        metavar="N",
        help="N roughness realisations (seeds surface.seed ... +N-1): mean and 5-95 %% band",
    )
    p.add_argument("--workers", type=int, metavar="W", help="processes of --ensemble (default min(N, cores))")

    p = add(
        "ehl",
        "solve one line-contact EHL problem (default: baseline pitch point)",
        "Solve one isothermal line-contact EHL problem (Reynolds equation with elastic deformation)\n"
        "and print the central and minimum film thickness and the pressure; default: the baseline\n"
        "pitch point.",
    )
    _common(p)
    cmd_ehl.add_arguments(p)


def _add_dynamics_commands(add: _Add) -> None:
    """``simulate``, ``fmu``."""
    p = add(
        "simulate",
        "vibration response of the configured pair and its condition indicators",
        f"Simulate the lumped-parameter vibration model (dynamics.model: {', '.join(MODELS)}) on the\n"
        "stiffness table and print the condition indicators (rms, kurtosis, crest factor, FM0, FM4,\n"
        "NA4, NB4, ER, with signal name and unit) of the signal measured through the [sensor] chain\n"
        "(anti-alias filter, DAQ rate, background, ADC, order tracking), the ideal values of the\n"
        "noiseless simulated signal beside them, and the dynamic transmission error. Without --table\n"
        "the healthy pair is simulated too and\n"
        "shown side by side. A progress bar goes to stderr.",
    )
    _common(p)
    p.add_argument(
        "--table", metavar="FILE", help="stiffness table (.npz); default: computed from the config"
    )
    simulate.add_arguments(p)

    p = add(
        "fmu",
        "Functional Mock-up Unit of the vibration model: `itvms fmu build`",
        "Build the vibration model as a Functional Mock-up Unit (FMI 2.0 and/or 3.0, Model Exchange\n"
        "and Co-Simulation, compiled C with the stiffness table as a resource), zip it and validate it\n"
        "with fmpy. Needs a C compiler (gcc); Windows binaries too when x86_64-w64-mingw32-gcc exists.",
    )
    _common(p)
    cmd_fmu.add_arguments(p)


def _add_study_commands(add: _Add) -> None:
    """``study``, ``sweep``, ``validate``."""
    p = add(
        "study",
        "parameter studies of the paper's section 3",
        "Run one of the paper's parameter studies (section 3), or all of them: stiffness curves per\n"
        "parameter value, figure, CSV and Markdown tables (relative variations) in --out.\n\n"
        "Studies:" + _study_list() + "\n  all       every study (shared cases computed once)",
    )
    _common(p)
    p.add_argument(
        "name",
        metavar="NAME",
        help=f"study name: {', '.join(STUDY_NAMES)}, module_scaled_bores, module_fixed_bores (= module) or all",
    )
    p.add_argument(
        "--out", default="out/studies", metavar="DIR", help="output directory (default out/studies)"
    )
    p.add_argument("--workers", type=int, default=None, help="parallel worker processes (default: cores)")
    p.add_argument(
        "--ensemble",
        type=int,
        metavar="N",
        help="N roughness realisations per case (seeds surface.seed ... +N-1): mean and 5-95 %% band columns",
    )
    p.add_argument(
        "--fixed-bores",
        action="store_true",
        help="module study: keep the bore radii fixed (the default of the module study; kept for old scripts)",
    )

    p = add(
        "sweep",
        "vibration response sweep over a grid of config keys (resumable; process pool or Dask)",
        "Sweep the vibration response over a grid of configuration keys given in a sweep TOML file:\n"
        "one stiffness table per distinct stiffness input (cached), a simulation per case measured\n"
        "through the [sensor] chain (seeded background), measured and ideal indicators in\n"
        "results.parquet, figures.\n"
        "Resumable after an interruption; runs on a process pool or a Dask cluster.",
        epilog=sweep.EPILOG,
    )
    sweep.add_arguments(p)

    p = add(
        "validate",
        "every check against its published source (ISO 6336-1, Hertz, Pan-Hamrock, exact solutions, ...)",
        "Run every validation check of the model against its published source or closed form (ISO\n"
        "6336-1 stiffness, Hertz contact, Pan-Hamrock film, exact solutions, the paper's trends) and\n"
        "write validation.md / validation.json and figures; the exit code says whether all passed.",
    )
    _common(p)
    cmd_validate.add_arguments(p)


#: exit code after a closed output pipe (``itvms stiffness --json | head``): 128 + SIGPIPE, what a shell
#: reports for a process ended by SIGPIPE
EXIT_BROKEN_PIPE = 141


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code.

    0 success; 2 an error (one line on stderr: ``itvms: error: ...``, naming the option, the expected
    value and the value got; also for argparse usage errors); 130 interrupted (Ctrl-C);
    :data:`~itvms.app.interrupts.EXIT_TERMINATED` (143) after SIGTERM, which is handled as Ctrl-C is (the same clean-up);
    :data:`EXIT_BROKEN_PIPE` when stdout was closed by the reader. Python warnings are printed as one
    line ``itvms: warning: <Category>: message`` and collected (:mod:`itvms.app.messages`) for the JSON
    summaries.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    with warnings.catch_warnings(), interrupts.handled():
        # every warning of the package in this run is reported (and collected) once, also when main()
        # runs again in one process; other categories keep Python's default filters
        warnings.filterwarnings("always", category=UserWarning)
        messages.start()
        warnings.showwarning = messages.show_warning
        try:
            check_outputs(args)
            check_values(args)
            # the sweep reads its configuration from its spec: it gets the (unused) baseline
            cfg = load_config(args.config, args.overrides) if hasattr(args, "overrides") else Config()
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
        except OSError as exc:  # after BrokenPipeError (an OSError too)
            err = storage_error(exc)
            if err is None:
                raise
            print(f"itvms: error: {err}", file=sys.stderr)
            return 2
        except interrupts.Terminated:
            print("itvms: terminated (SIGTERM)", file=sys.stderr)
            return interrupts.EXIT_TERMINATED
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
