"""Hidden partial files left by writers that were killed, found and cleaned.

Every log is written to ``.<name>.<pid>.<random>.partial`` beside its target
(:func:`itvms.atomic.unique_temp_path`) and renamed when complete; a writer killed outright (SIGKILL,
OOM, power loss) leaves that hidden file behind. Such a partial is *stale* when the process that wrote
it no longer runs (its ``pid`` is not a live process on this machine). When the next write to the same
path starts, the stale partials of that path are removed (a partial whose writer still runs, e.g. a
concurrent writer, is kept); :func:`find_partials` lists the partials of a directory so that a command
can name them (:func:`partials_warning`).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from itvms.docstrings import fill

__all__ = [
    "Partial",
    "PartialFileWarning",
    "find_partials",
    "remove_stale_partials",
    "partials_warning",
    "warn_partials",
]

#: shared numpydoc parameter descriptions (:func:`itvms.docstrings.fill`)
_DOC = {
    "directories": """\
*directories : path
    Directories to look in.""",
}

_PARTIAL = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)\.[^.]+\.partial$")


class PartialFileWarning(UserWarning):
    """Left-over hidden partial files of interrupted writes were found."""


@dataclass(frozen=True)
class Partial:
    """A hidden partial file: its path, the target it was written for and the writer's pid."""

    path: Path
    target: Path
    pid: int

    @property
    def stale(self) -> bool:
        """Whether its writer no longer runs (then nothing will finish or remove it)."""
        return not _alive(self.pid)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    except OSError:
        return False
    return True


def find_partials(directory: str | os.PathLike, *, target: str | os.PathLike | None = None) -> list[Partial]:
    """Hidden ``.partial`` files in ``directory`` (of ``target`` only, when given), sorted by name.

    Parameters
    ----------
    directory : str or Path
        Directory to look in (a missing directory has none).
    target : str or Path, optional
        Only the partials written for this file.

    Returns
    -------
    find_partials : list[Partial]
    """
    d = Path(directory)
    if not d.is_dir():
        return []
    want = Path(target).name if target is not None else None
    out = []
    for p in sorted(d.iterdir()):
        m = _PARTIAL.match(p.name)
        if m is None or not p.is_file() or (want is not None and m.group("name") != want):
            continue
        out.append(Partial(p, d / m.group("name"), int(m.group("pid"))))
    return out


def remove_stale_partials(target: str | os.PathLike) -> list[Path]:
    """Remove the stale partials of ``target`` (writer no longer running); returns the removed paths.

    Parameters
    ----------
    target : path
        The file whose partials are looked for.

    Returns
    -------
    remove_stale_partials : list of pathlib.Path
        The removed files.
    """
    t = Path(target)
    removed = []
    for part in find_partials(t.parent, target=t):
        if part.stale:
            try:
                part.path.unlink()
            except FileNotFoundError:
                continue
            removed.append(part.path)
    return removed


@fill(_DOC)
def partials_warning(*directories: str | os.PathLike) -> str | None:
    """One line naming the left-over partials of ``directories`` (``None`` when there are none).

    Parameters
    ----------
    %(directories)s

    Returns
    -------
    partials_warning : str or None
        The warning text.
    """
    parts = [p for d in directories for p in find_partials(d)]
    if not parts:
        return None
    stale = [p for p in parts if p.stale]
    names = ", ".join(str(p.path) for p in parts[:5]) + (
        f" and {len(parts) - 5} more" if len(parts) > 5 else ""
    )
    what = f"{len(stale)} of them from writers no longer running" if stale else "their writers still run"
    return (
        f"{len(parts)} left-over partial log file(s) of an interrupted write ({what}): {names}; "
        "a new write to the same file removes the stale ones"
    )


@fill(_DOC)
def warn_partials(*directories: str | os.PathLike) -> str | None:
    """Emit :func:`partials_warning` of ``directories`` as a :class:`PartialFileWarning`; returns it.

    Parameters
    ----------
    %(directories)s

    Returns
    -------
    warn_partials : str or None
        The warning text.
    """
    import warnings

    text = partials_warning(*directories)
    if text is not None:
        warnings.warn(text, PartialFileWarning, stacklevel=2)
    return text
