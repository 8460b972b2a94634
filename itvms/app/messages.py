"""Warnings of one CLI run: printed as one clean line and collected for the JSON summaries.

:func:`itvms.app.cli.main` installs :func:`show_warning` as ``warnings.showwarning``; the commands add
:func:`collected` to their JSON output (``warnings: [...]``), so a warning never goes only to stderr.
"""

from __future__ import annotations

import sys

__all__ = ["start", "stop", "show_warning", "format_warning", "collected", "merged"]

_collected: list[str] | None = None


def start() -> None:
    """Begin collecting (a new, empty list)."""
    global _collected
    _collected = []


def stop() -> None:
    """Stop collecting."""
    global _collected
    _collected = None


def format_warning(message, category) -> str:
    """``<Category>: message`` on one line (newlines of the message folded)."""
    text = " ".join(str(message).split())
    return f"{category.__name__}: {text}"


def show_warning(message, category, filename=None, lineno=None, file=None, line=None) -> None:
    """``warnings.showwarning`` replacement: ``itvms: warning: <Category>: message``, no source line."""
    text = format_warning(message, category)
    if _collected is not None:
        if text in _collected:
            return  # the same warning again (e.g. healthy and cracked curve): shown once
        _collected.append(text)
    stream = sys.stderr if file is None else file
    try:
        stream.write(f"itvms: warning: {text}\n")
    except (OSError, ValueError):  # pragma: no cover - closed stderr
        pass


def collected() -> list[str]:
    """The warnings of the current run so far (``<Category>: message``)."""
    return list(_collected or ())


def merged(*lists) -> list[str]:
    """The warnings of the current run plus ``lists`` (plain texts), without duplicates, in order.

    A plain text equal to a collected ``<Category>: text`` entry is dropped.
    """
    out = collected()
    tails = {t.split(": ", 1)[-1] for t in out}
    for lst in lists:
        for t in lst or ():
            if t not in out and t not in tails:
                out.append(t)
    return out
