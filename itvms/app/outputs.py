"""Checks of output paths before any long work starts (a simulation must not die at its last step)."""

from __future__ import annotations

from pathlib import Path

from itvms.errors import ConfigError

__all__ = ["check_output_file", "check_output_dir", "OUTPUTS", "check_outputs"]

#: (command, argparse attribute, option, kind) of every output path the CLI writes
OUTPUTS = (
    ("stiffness", "out", "--out", "file"),
    ("stiffness", "csv", "--csv", "file"),
    ("stiffness", "plot", "--plot", "file"),
    ("simulate", "mcap", "--mcap", "file"),
    ("simulate", "rrd", "--rrd", "file"),
    ("simulate", "plot", "--plot", "file"),
    ("fmu", "out", "--out", "dir"),
    ("run", "out", "--out", "dir"),
    ("study", "out", "--out", "dir"),
)


def check_output_file(option: str, path) -> Path:
    """``path`` must name a file (not a directory) in an existing directory; returns it as a Path."""
    p = Path(path)
    if p.is_dir():
        raise ConfigError(f"{option} expects a file path; got {str(path)!r}, which is a directory")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        what = "is not a directory" if parent.exists() else "does not exist"
        raise ConfigError(
            f"{option} expects a file in an existing directory; got {str(path)!r} ({parent} {what})"
        )
    return p


def check_output_dir(option: str, path) -> Path:
    """``path`` must be a directory or not exist yet (with no file on its way); returns it as a Path."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ConfigError(f"{option} expects a directory; got {str(path)!r}, which is a file")
    for parent in p.parents:
        if parent.exists() and not parent.is_dir():
            raise ConfigError(f"{option} expects a directory; got {str(path)!r} ({parent} is a file)")
    return p


def check_outputs(args) -> None:
    """Check every output option of the parsed ``args`` (see :data:`OUTPUTS`)."""
    for command, attr, option, kind in OUTPUTS:
        value = getattr(args, attr, None)
        if args.command != command or not value:
            continue
        (check_output_file if kind == "file" else check_output_dir)(option, value)
