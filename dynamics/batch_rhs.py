"""The stacked right-hand side of a batch (:mod:`dynamics.batch`), from the models' generated source.

Each case's statements are those of :meth:`dynamics.models.GearModel.rhs_source` (linear contact
regime) with the case's local names suffixed, its segment clamps ``LO[i]``, ``HI[i]`` and its own
stiffness table: the same mesh-force expression and rows, not a re-derivation. Two backends:

* ``"c"``: the statements compiled as one C function (gcc, ``-ffp-contract=off`` so that products
  and sums round as in Python; the table lookup repeats the operations of
  :meth:`itvms.table.StiffnessTable.scalar_evaluator`), called through :mod:`ctypes`;
* ``"python"``: the statements as one straight-line Python function.

Both give bit-identical derivatives to the models' own right-hand sides (``tests/unit/test_dyn_batch.py``).
"""

from __future__ import annotations

import ctypes
import hashlib
import io
import math
import os
import re
import shutil
import subprocess
import tempfile
import tokenize
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.models import LINEAR, GearModel
from itvms.table import TWO_PI
from itvms.table.evaluation import _SNAP

__all__ = ["python_rhs", "c_rhs"]


# ---------------------------------------------------------------------------------------- rhs

#: names of the generated right-hand side that are not the case's own variables
_GLOBAL = frozenset({"sin", "cos", "abs", "t", "kf", "lo", "hi", "if", "else"})


def _case_source(m: GearModel, i: int) -> tuple[list[str], list[str]]:
    """The statements and the derivative rows of ``m.rhs_source(LINEAR)`` for case ``i``: its local
    names suffixed ``_i``, the segment clamps ``LO[i]``, ``HI[i]``, the stiffness ``kf_i``."""
    lines = m.rhs_source(LINEAR).splitlines()
    body = [x.strip() for x in lines[3:] if x.strip() and not x.strip().startswith("return")]
    ret = next(x.strip() for x in lines if x.strip().startswith("return array(("))
    rows = _split_rows(ret[len("return array((") : -len(",))")])

    def rename(text: str) -> str:
        out = []
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            v = tok.string
            if tok.type == tokenize.NAME:
                v = {"lo": f"LO[{i}]", "hi": f"HI[{i}]", "kf": f"kf_{i}"}.get(
                    v, v if v in _GLOBAL else f"{v}_{i}"
                )
            out.append((tok.type, v))
        return tokenize.untokenize(out).strip()

    return [rename(x) for x in body], [rename(x) for x in rows]


def _split_rows(text: str) -> list[str]:
    """The comma-separated expressions of a tuple display (no nested commas in the generated rows)."""
    parts: list[str] = []
    cur: list[str] = []
    depth = 0
    for ch in text:
        depth += ch == "("
        depth -= ch == ")"
        if ch == "," and depth == 0:
            parts.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
    if "".join(cur).strip():
        parts.append("".join(cur).strip())
    return parts


def _state_names(m: GearModel, i: int) -> list[str]:
    return [f"z{j}_{i}" for j in range(m.n_dof)] + [f"v{j}_{i}" for j in range(m.n_dof)]


def python_rhs(models: Sequence[GearModel], LO: list[float], HI: list[float]):
    """The stacked right-hand side as one straight-line Python function over the cases' generated
    statements (one call per evaluation of the whole batch).

    Parameters
    ----------
    models : sequence of GearModel
        The cases' models (same model kind and state size).
    LO, HI : list of float
        Per case, the clamps of its current table segment (angle bounds, rad), updated in place by the caller.

    Returns
    -------
    callable
        ``f(t, Y)``: the stacked derivatives (SI per state) of the stacked state ``Y``.
    """
    ns: dict[str, Any] = {"array": np.array, "sin": math.sin, "cos": math.cos, "abs": abs, "LO": LO, "HI": HI}
    names, body, rows = [], [], []
    for i, m in enumerate(models):
        b, r = _case_source(m, i)
        names += _state_names(m, i)
        body += b
        rows += r
        ns[f"kf_{i}"] = m.k_of
    src = "\n    ".join(
        ["def rhs(t, y):", f"{', '.join(names)}, = y.tolist()", *body, f"return array(({', '.join(rows)},))"]
    )
    exec(compile(src + "\n", f"<{models[0].name} batch rhs x{len(models)}>", "exec"), ns)  # noqa: S102
    return ns["rhs"]


_C_HEADER = """#include <math.h>
typedef struct { const double *C, *C2, *bc; long n; double inv_h; } Tab;
/* the stiffness of itvms.table.StiffnessTable.scalar_evaluator (no load axis), same operations */
static double kf(const Tab *T, double theta) {
    double x = theta * T->inv_h;
    double flf = floor(x);
    long fl = (long)flf;
    double d = x - (double)fl;
    long j = ((fl % T->n) + T->n) % T->n;
    double b = T->bc[j];
    long o = 2 * j;
    if (b < 2.0 && d >= b - ((x >= 0.0 ? x : -x) + (double)T->n) * SNAP) return T->C2[o] + T->C2[o + 1] * d;
    return T->C[o] + T->C[o + 1] * d;
}
"""

_TERNARY = re.compile(r"^(\w+)\s*=\s*(.+?)\s+if\s+(.+?)\s+else\s*\((.+?)\s+if\s+(.+?)\s+else\s+(.+?)\s*\)$")
_C_TOKENS = re.compile(r"^[\w\s.+\-*/()<>=\[\],?:&]*$")


def _c_statement(line: str, declared: set[str]) -> str | None:
    """One generated Python statement as C (None: not of the straight-line forms the generator writes)."""
    m = _TERNARY.match(line)
    if m:
        x, a, c1, b, c2, c = m.groups()
        rhs = f"({c1}) ? ({a}) : (({c2}) ? ({b}) : ({c}))"
    else:
        m2 = re.match(r"^(\w+)\s*(=|-=|\+=)\s*(.+)$", line)
        if not m2:
            return None
        x, op, rhs = m2.groups()
        if op != "=":
            return f"{x} {op} {rhs};" if x in declared and _C_TOKENS.match(rhs) else None
    rhs = re.sub(r"\bkf_(\d+)\s*\(", r"kf(&T[\1], ", rhs)
    rhs = re.sub(r"\babs\s*\(", "fabs(", rhs)
    rhs = rhs.replace("LO[", "lo[").replace("HI[", "hi[")
    if not _C_TOKENS.match(rhs) or re.search(r"\b(if|else)\b", rhs):
        return None
    decl = "" if x in declared else "double "
    declared.add(x)
    return f"{decl}{x} = {rhs};"


def _c_source(models: Sequence[GearModel]) -> str | None:
    """C of the stacked right-hand side from the cases' generated statements (None: not translatable)."""
    out = [_C_HEADER.replace("SNAP", repr(_SNAP))]
    out.append(
        "void rhs(double t, const double *y, double *out, const double *lo, const double *hi, const Tab *T) {"
    )
    for i, m in enumerate(models):
        body, rows = _case_source(m, i)
        declared: set[str] = set()
        out.append("    {")
        for j, name in enumerate(_state_names(m, i)):
            out.append(f"        double {name} = y[{i * m.n + j}];")
            declared.add(name)
        for line in body:
            c = _c_statement(line, declared)
            if c is None:
                return None
            out.append("        " + c)
        for j, row in enumerate(rows):
            if not _C_TOKENS.match(row):
                return None
            out.append(f"        out[{i * m.n + j}] = {row};")
        out.append("    }")
    out.append("}")
    return "\n".join(out) + "\n"


class _Tab(ctypes.Structure):
    _fields_ = [
        ("C", ctypes.c_void_p),
        ("C2", ctypes.c_void_p),
        ("bc", ctypes.c_void_p),
        ("n", ctypes.c_long),
        ("inv_h", ctypes.c_double),
    ]


def _compile_c(src: str) -> ctypes.CDLL | None:
    """The shared library of ``src`` (cached by its hash in the temporary directory); None without a
    working C compiler."""
    cc = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    if not cc:
        return None
    d = Path(tempfile.gettempdir()) / f"itvms-batch-{os.getuid() if hasattr(os, 'getuid') else 0}"
    lib = d / f"{hashlib.sha256(src.encode()).hexdigest()[:24]}.so"
    if not lib.is_file():
        d.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=d) as tmp:
            c, so = Path(tmp) / "rhs.c", Path(tmp) / "rhs.so"
            c.write_text(src, encoding="utf-8")
            # no fused multiply-add: the C arithmetic rounds as the Python statements it comes from
            cmd = [cc, "-O2", "-ffp-contract=off", "-fPIC", "-shared", "-o", str(so), str(c), "-lm"]
            try:
                r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            except (OSError, subprocess.SubprocessError):
                return None
            if r.returncode != 0:
                return None
            os.replace(so, lib)
    return ctypes.CDLL(str(lib))


def c_rhs(models: Sequence[GearModel], lo: np.ndarray, hi: np.ndarray):
    """The stacked right-hand side compiled from the same statements (None: no compiler, or a
    statement the translation does not know).

    Parameters
    ----------
    models : sequence of GearModel
        The cases' models.
    lo, hi : numpy.ndarray
        Per case, the clamps of its current table segment (angle bounds, rad), updated in place by the caller.

    Returns
    -------
    callable or None
        ``f(t, Y)`` as :func:`python_rhs`, or None when no C compiler or translation is available.
    """
    src = _c_source(models)
    lib = None if src is None else _compile_c(src)
    if lib is None:
        return None
    keep: list[np.ndarray] = []
    tabs = (_Tab * len(models))()
    for i, m in enumerate(models):
        a, s, a2, s2, bc = m.table._coef
        C = np.ascontiguousarray(np.stack([a.T, s.T], axis=-1).ravel())
        C2 = np.ascontiguousarray(np.stack([a2.T, s2.T], axis=-1).ravel())
        bcl = np.ascontiguousarray(np.where(np.isfinite(bc), bc, 9.0), dtype=float)
        keep += [C, C2, bcl]
        tabs[i] = _Tab(
            C.ctypes.data, C2.ctypes.data, bcl.ctypes.data, m.table.n_angles, m.table.n_angles / TWO_PI
        )
    f = lib.rhs
    f.argtypes = [ctypes.c_double] + [ctypes.c_void_p] * 5
    f.restype = None
    out = np.empty(len(models) * models[0].n)
    ybuf = np.empty_like(out)
    args = (ybuf.ctypes.data, out.ctypes.data, lo.ctypes.data, hi.ctypes.data, ctypes.addressof(tabs))

    def rhs(t, y):
        ybuf[:] = y  # into a buffer of fixed address (cheaper than a pointer to each new y)
        f(t, *args)
        return out  # the solver copies the derivatives before the next call

    rhs._keep = (lib, tabs, keep, out, ybuf, lo, hi)  # type: ignore[attr-defined]
    return rhs
