"""The stacked right-hand side of a batch (:mod:`dynamics.batch`), from the models' generated source.

Each case's statements are those of :meth:`dynamics.models.GearModel.rhs_source` (linear contact
regime) with the case's local names suffixed, its segment clamps ``LO[i]``, ``HI[i]`` and its own
stiffness table: the same mesh-force expression and rows, not a re-derivation. Two backends:

* ``"c"``: the statements compiled as one C library (gcc, ``-ffp-contract=off`` so that products
  and sums round as in Python; the table lookup repeats the operations of
  :meth:`itvms.table.StiffnessTable.scalar_evaluator`), called through :mod:`ctypes`: the stacked
  function, and each case's alone at one point or many (:class:`CompiledRHS`);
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

__all__ = ["python_rhs", "c_rhs", "CompiledRHS", "CompiledModel", "compiled_model", "compile_reason"]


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
                v = {"lo": f"LO[{i}]", "hi": f"HI[{i}]", "kf": f"kf_{i}", "ef": f"ef_{i}"}.get(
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
        ns[f"ef_{i}"] = m.e_of
    src = "\n    ".join(
        ["def rhs(t, y):", f"{', '.join(names)}, = y.tolist()", *body, f"return array(({', '.join(rows)},))"]
    )
    exec(compile(src + "\n", f"<{models[0].name} batch rhs x{len(models)}>", "exec"), ns)  # noqa: S102
    return ns["rhs"]


_C_HEADER = """#include <math.h>
typedef struct {
    const double *C, *C2, *bc; long n; double inv_h; const double *E, *E2;
    const double *F, *inv_df; long nF; /* the load axis (N) and 1 / its steps; nF < 2: none */
} Tab;
/* the cell j of theta, the offset *d in it and whether theta reads the right piece of a breakpoint
   there: the operations of the scalar lookups of itvms.table.evaluation */
static long cell(const Tab *T, double theta, double *d, int *right) {
    double x = theta * T->inv_h;
    double flf = floor(x);
    long fl = (long)flf;
    *d = x - (double)fl;
    long j = ((fl % T->n) + T->n) % T->n;
    double b = T->bc[j];
    *right = b < 2.0 && *d >= b - ((x >= 0.0 ? x : -x) + (double)T->n) * SNAP;
    return j;
}
/* the stiffness of itvms.table.StiffnessTable.scalar_evaluator (no load axis), same operations */
static double kf(const Tab *T, double theta) {
    double d;
    int right;
    long o = 2 * cell(T, theta, &d, &right);
    const double *K = right ? T->C2 : T->C;
    return K[o] + K[o + 1] * d;
}
/* the stiffness at a mesh force of a table with a load axis: the operations of scalar_evaluator's
   k(theta, load) (bisect_right on the axis, linear in the load); a NaN load gives NaN */
static double kl(const Tab *T, double theta, double load) {
    double d, w;
    int right;
    long j = cell(T, theta, &d, &right), stride = 2 * T->nF, o;
    if (load >= T->F[T->nF - 1]) {
        o = j * stride + 2 * (T->nF - 2);
        w = 1.0;
    } else if (load > T->F[0]) {
        long i = 0;
        while (i < T->nF && T->F[i] <= load) i++;
        i -= 1;
        o = j * stride + 2 * i;
        w = (load - T->F[i]) * T->inv_df[i];
    } else if (load <= T->F[0]) {
        o = j * stride;
        w = 0.0;
    } else {
        return NAN;
    }
    const double *K = right ? T->C2 : T->C;
    double v0 = K[o] + K[o + 1] * d;
    return v0 + w * (K[o + 2] + K[o + 3] * d - v0);
}
/* the displacement excitation e and de/dtheta of StiffnessTable.excitation_evaluator (no load axis) */
static double ef(const Tab *T, double theta, double *de) {
    double d;
    int right;
    long o = 2 * cell(T, theta, &d, &right);
    const double *E = right ? T->E2 : T->E;
    *de = E[o + 1] * T->inv_h;
    return E[o] + E[o + 1] * d;
}
"""

_TERNARY = re.compile(r"^(\w+)\s*=\s*(.+?)\s+if\s+(.+?)\s+else\s*\((.+?)\s+if\s+(.+?)\s+else\s+(.+?)\s*\)$")
_EXCITATION = re.compile(r"^(\w+)\s*,\s*(\w+)\s*=\s*ef_(\d+)\s*\((.+)\)$")
_C_TOKENS = re.compile(r"^[\w\s.+\-*/()<>=\[\],?:&]*$")


def _c_statement(line: str, declared: set[str], load_axis: bool = False) -> str | None:
    """One generated Python statement as C (None: not of the straight-line forms the generator writes)."""
    ex = _EXCITATION.match(line)
    if ex:  # e, de = ef_i(angle): the excitation and its slope
        e, de, i, arg = ex.groups()
        arg = arg.replace("LO[", "lo[").replace("HI[", "hi[")
        if not _C_TOKENS.match(arg) or e in declared or de in declared:
            return None
        declared |= {e, de}
        return f"double {de}; double {e} = ef(&T[{i}], {arg}, &{de});"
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
    rhs = re.sub(r"\bkf_(\d+)\s*\(", r"kl(&T[\1], " if load_axis else r"kf(&T[\1], ", rhs)
    rhs = re.sub(r"\babs\s*\(", "fabs(", rhs)
    rhs = rhs.replace("LO[", "lo[").replace("HI[", "hi[")
    if not _C_TOKENS.match(rhs) or re.search(r"\b(if|else)\b", rhs):
        return None
    decl = "" if x in declared else "double "
    declared.add(x)
    return f"{decl}{x} = {rhs};"


_C_SIG = "(double t, const double *y, double *out, const double *lo, const double *hi, const Tab *T)"


def _c_case(m: GearModel, i: int) -> list[str] | None:
    """C of case ``i``'s derivatives as ``case_i(t, y, out, ...)`` on its own ``n`` states (None:
    not translatable)."""
    body, rows = _case_source(m, i)
    declared: set[str] = set()
    out = [f"static void case_{i}{_C_SIG} {{"]
    for j, name in enumerate(_state_names(m, i)):
        out.append(f"    double {name} = y[{j}];")
        declared.add(name)
    for line in body:
        c = _c_statement(line, declared, m.has_load_axis)
        if c is None:
            return None
        out.append("    " + c)
    for j, row in enumerate(rows):
        if not _C_TOKENS.match(row):
            return None
        out.append(f"    out[{j}] = {row};")
    return [*out, "}"]


def _c_source(models: Sequence[GearModel]) -> str | None:
    """C of the stacked right-hand side from the cases' generated statements (None: not translatable):
    one function per case, ``rhs`` (all cases at one time) and ``many`` (one case at ``k`` times)."""
    out = [_C_HEADER.replace("SNAP", repr(_SNAP))]
    for i, m in enumerate(models):
        case = _c_case(m, i)
        if case is None:
            return None
        out += case
    n, B = models[0].n, len(models)
    out.append(f"void rhs{_C_SIG} {{")
    out += [f"    case_{i}(t, y + {i * n}, out + {i * n}, lo, hi, T);" for i in range(B)]
    out.append("}")
    out.append(f"static void (*const CASES[{B}]){_C_SIG} = {{{', '.join(f'case_{i}' for i in range(B))}}};")
    out.append(
        "void many(long i, long k, const double *ts, const double *Y, double *F, const double *lo, "
        "const double *hi, const Tab *T) {"
    )
    out.append(f"    for (long p = 0; p < k; p++) CASES[i](ts[p], Y + p * {n}, F + p * {n}, lo, hi, T);")
    out.append("}")
    # the per-step entry points: one pointer to the buffers (fewer ctypes argument conversions per call)
    out.append("typedef struct { const double *y; double *out; const double *lo, *hi; const Tab *T; } Ctx;")
    out.append("void rhs_ctx(double t, const Ctx *c) { rhs(t, c->y, c->out, c->lo, c->hi, c->T); }")
    out.append(
        "void case_ctx(double t, long i, const Ctx *c) { CASES[i](t, c->y, c->out, c->lo, c->hi, c->T); }"
    )
    return "\n".join(out) + "\n"


class _Ctx(ctypes.Structure):
    """The buffers of one entry point (``Ctx`` of the C source)."""

    _fields_ = [(name, ctypes.c_void_p) for name in ("y", "out", "lo", "hi", "T")]


class _Tab(ctypes.Structure):
    _fields_ = [
        ("C", ctypes.c_void_p),
        ("C2", ctypes.c_void_p),
        ("bc", ctypes.c_void_p),
        ("n", ctypes.c_long),
        ("inv_h", ctypes.c_double),
        ("E", ctypes.c_void_p),
        ("E2", ctypes.c_void_p),
        ("F", ctypes.c_void_p),
        ("inv_df", ctypes.c_void_p),
        ("nF", ctypes.c_long),
    ]


def _compile_c(src: str) -> ctypes.CDLL | None:
    """The shared library of ``src`` (cached by its hash in the temporary directory); None without a
    working C compiler, or when the cache directory cannot be written or the library not loaded
    (the caller then runs the Python function)."""
    cc = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    if not cc:
        return None
    d = Path(tempfile.gettempdir()) / f"itvms-batch-{os.getuid() if hasattr(os, 'getuid') else 0}"
    lib = d / f"{hashlib.sha256(src.encode()).hexdigest()[:24]}.so"
    try:
        if not lib.is_file() and not _build(cc, src, d, lib):
            return None
        return ctypes.CDLL(str(lib))
    except (OSError, subprocess.SubprocessError):
        return None


def _build(cc: str, src: str, d: Path, lib: Path) -> bool:
    """Compile ``src`` into ``lib`` (atomically: another process may build the same one); False when
    the compiler fails."""
    d.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=d) as tmp:
        c, so = Path(tmp) / "rhs.c", Path(tmp) / "rhs.so"
        c.write_text(src, encoding="utf-8")
        # no fused multiply-add: the C arithmetic rounds as the Python statements it comes from
        cmd = [cc, "-O2", "-ffp-contract=off", "-fPIC", "-shared", "-o", str(so), str(c), "-lm"]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            return False
        os.replace(so, lib)
    return True


class CompiledRHS:
    """The stacked right-hand side compiled from the cases' statements (:func:`c_rhs`).

    Attributes
    ----------
    stacked : callable
        ``f(t, Y)``: the derivatives of the stacked state (as :func:`python_rhs`).
    """

    def __init__(self, lib: ctypes.CDLL, models: Sequence[GearModel], lo: np.ndarray, hi: np.ndarray):
        keep: list[np.ndarray] = []
        tabs = (_Tab * len(models))()
        for i, m in enumerate(models):
            a, s, a2, s2, bc = m.table.cells
            # row 0 (no load axis with an excitation); its cells share k's breakpoints, so bcl serves both
            ea, es, ea2, es2, _ = m.table.excitation_cells
            C, C2, E, E2 = (
                np.ascontiguousarray(np.stack([x.T, y.T], axis=-1).ravel())
                for x, y in ((a, s), (a2, s2), (ea[:1], es[:1]), (ea2[:1], es2[:1]))
            )
            bcl = np.ascontiguousarray(np.where(np.isfinite(bc), bc, 9.0), dtype=float)
            keep += [C, C2, bcl, E, E2]
            n_ang = m.table.n_angles
            tabs[i] = _Tab(C.ctypes.data, C2.ctypes.data, bcl.ctypes.data, n_ang, n_ang / TWO_PI)
            tabs[i].E, tabs[i].E2 = E.ctypes.data, E2.ctypes.data
            if m.has_load_axis:  # the axis and 1 / its steps as the Python lookup computes them
                ax = [float(v) for v in m.table.load_N]
                F = np.array(ax)
                inv_df = np.array([1.0 / (ax[k + 1] - ax[k]) for k in range(len(ax) - 1)])
                keep += [F, inv_df]
                tabs[i].F, tabs[i].inv_df, tabs[i].nF = F.ctypes.data, inv_df.ctypes.data, len(ax)
        self.n = models[0].n
        self._lib, self._tabs, self._keep, self._lo, self._hi = lib, tabs, keep, lo, hi
        self._tail = (lo.ctypes.data, hi.ctypes.data, ctypes.addressof(tabs))
        for name in ("many", "rhs_ctx", "case_ctx"):
            getattr(lib, name).restype = None
        lib.many.argtypes = [ctypes.c_long, ctypes.c_long] + [ctypes.c_void_p] * 6
        lib.rhs_ctx.argtypes = [ctypes.c_double, ctypes.c_void_p]
        lib.case_ctx.argtypes = [ctypes.c_double, ctypes.c_long, ctypes.c_void_p]
        self.stacked = self._stacked(len(models) * self.n)

    def _ctx(self, size: int) -> tuple[_Ctx, np.ndarray, np.ndarray]:
        """A context of fresh state and derivative buffers of ``size`` (fixed addresses)."""
        ybuf, out = np.empty(size), np.empty(size)
        ctx = _Ctx(ybuf.ctypes.data, out.ctypes.data, *self._tail)
        return ctx, ybuf, out

    def _stacked(self, size: int):
        """``f(t, Y)`` of the whole batch."""
        ctx, ybuf, out = self._ctx(size)
        f, ptr = self._lib.rhs_ctx, ctypes.addressof(ctx)

        def rhs(t, y):
            ybuf[:] = y  # into a buffer of fixed address (cheaper than a pointer to each new y)
            f(t, ptr)
            return out  # the solver copies the derivatives before the next call

        rhs._keep = (self, ctx, out, ybuf)  # type: ignore[attr-defined]
        return rhs

    def case(self, i: int):
        """``f(t, y)`` of case ``i`` alone (its current segment clamps ``lo[i]``, ``hi[i]``), SI per
        state; bit-identical to its model's right-hand side."""
        ctx, ybuf, out = self._ctx(self.n)
        f, ptr = self._lib.case_ctx, ctypes.addressof(ctx)

        def rhs(t, y):
            ybuf[:] = y
            f(t, i, ptr)
            return out

        rhs._keep = (self, ctx, out, ybuf)  # type: ignore[attr-defined]
        return rhs

    def many(self, i: int):
        """``F = g(t, Y)``: case ``i``'s derivatives at the times ``t`` (k,) from the states ``Y``
        (n, k), one C call (the :class:`dynamics.dense.StepLog` derivatives at its step ends)."""

        def g(t: np.ndarray, Y: np.ndarray) -> np.ndarray:
            ts = np.ascontiguousarray(t, dtype=float)
            Yk = np.ascontiguousarray(np.asarray(Y, dtype=float).T)
            F = np.empty_like(Yk)
            self._lib.many(i, ts.size, ts.ctypes.data, Yk.ctypes.data, F.ctypes.data, *self._tail)
            return F.T

        return g


def c_rhs(models: Sequence[GearModel], lo: np.ndarray, hi: np.ndarray) -> CompiledRHS | None:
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
    CompiledRHS or None
        The stacked, per-case and many-point functions, or None when no C compiler or translation
        is available.
    """
    src = _c_source(models)
    lib = None if src is None else _compile_c(src)
    return None if lib is None else CompiledRHS(lib, models, lo, hi)


# ---------------------------------------------------------------------------------------- one model

#: simulated span (s) from which a single run compiles its right-hand side: about 0.1 s of compiling
#: against about 1.5 us saved per evaluation (some 1e6 evaluations per simulated second)
COMPILE_FROM_S = 0.05


def compile_reason(m: GearModel) -> str | None:
    """Why the right-hand side of ``m`` is not compiled (None: it can be).

    Parameters
    ----------
    m : GearModel

    Returns
    -------
    str or None
        The reason: a speed ramp, backlash, a load axis together with a displacement excitation
        (the C translation covers the constant-speed linear contact regime of a table with a load
        axis or a displacement excitation).
    """
    if m.ramp is not None:
        return "a speed ramp"
    if m.p.backlash_m != 0.0:
        return "backlash"
    if m.has_load_axis and m.table.has_excitation:
        return "a load axis with a displacement excitation"
    return None


class CompiledModel:
    """One model's right-hand side compiled from its generated statements (:class:`CompiledRHS` of a
    batch of one): bit-identical derivatives to ``model.rhs(seg)``, so a run gives the same numbers.

    Parameters
    ----------
    rhs : CompiledRHS
        The compiled library of the model alone.
    model : GearModel
    lo, hi : numpy.ndarray
        The (1,) clamp arrays the library reads.
    """

    def __init__(self, rhs: CompiledRHS, model: GearModel, lo: np.ndarray, hi: np.ndarray) -> None:
        self.model, self._lo, self._hi = model, lo, hi
        self._one, self._many = rhs.case(0), rhs.many(0)

    def for_segment(self, seg) -> tuple[Any, Any] | None:
        """``(rhs, many)`` on segment ``seg`` (the clamps set for it; valid until the next call), or
        None outside the linear contact regime."""
        if seg.regime != LINEAR:
            return None
        self._lo[0], self._hi[0] = self.model.segment_clamps(seg)
        return self._one, self._many


def compiled_model(m: GearModel) -> CompiledModel | None:
    """:class:`CompiledModel` of ``m``, or None (:func:`compile_reason`, or no C compiler).

    Parameters
    ----------
    m : GearModel

    Returns
    -------
    CompiledModel or None
    """
    if compile_reason(m) is not None:
        return None
    lo, hi = np.zeros(1), np.zeros(1)
    c = c_rhs([m], lo, hi)
    return None if c is None else CompiledModel(c, m, lo, hi)
