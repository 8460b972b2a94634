"""Shared numpydoc text: a parameter described once and filled into every docstring that takes it.

The pattern of ``scipy._lib.doccer``: a docstring holds a line ``%(name)s`` where a shared block
goes, and :func:`fill` replaces it, indented as the line, when the module is imported (so
``help()``, Sphinx and ``numpydoc.validate`` read the full text)::

    _DOC = {"signal": "x : array_like\\n    Signal samples (any unit)."}

    @fill(_DOC)
    def rms(x):
        \"\"\"Root mean square.

        Parameters
        ----------
        %(signal)s
        \"\"\"
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from typing import TypeVar

__all__ = ["fill", "fill_text"]

F = TypeVar("F", bound=Callable)

_SLOT = re.compile(r"^(?P<indent>[ \t]*)%\((?P<name>\w+)\)s[ \t]*$", re.MULTILINE)


def fill_text(doc: str, blocks: Mapping[str, str]) -> str:
    """``doc`` with each line ``%(name)s`` replaced by ``blocks[name]``, indented as that line.

    Parameters
    ----------
    doc : str
        A docstring.
    blocks : mapping
        ``{name: text}``; the text's lines are indented by the slot's indentation.

    Returns
    -------
    str
        The filled docstring.

    Raises
    ------
    KeyError
        A slot names no block.
    """

    def one(m: re.Match) -> str:
        indent = m.group("indent")
        lines = blocks[m.group("name")].strip("\n").split("\n")
        return "\n".join(indent + line if line.strip() else "" for line in lines)

    return _SLOT.sub(one, doc)


def fill(blocks: Mapping[str, str]) -> Callable[[F], F]:
    """Decorator: fill the ``%(name)s`` slots of the function's docstring from ``blocks``.

    Parameters
    ----------
    blocks : mapping
        ``{name: text}`` of the shared descriptions.

    Returns
    -------
    callable
        The decorator (it returns the function itself, its ``__doc__`` filled).
    """

    def decorate(f: F) -> F:
        if f.__doc__:
            f.__doc__ = fill_text(f.__doc__, blocks)
        return f

    return decorate
