"""Compile the FMU's C sources into shared libraries: the host (gcc) and, when the mingw-w64 cross
compiler is installed, 64-bit Windows.

The FMI 2.0 / 3.0 headers are those shipped with fmpy (``fmpy/c-code``, BSD-2-clause, Modelica
Association); they are not copied into the repository.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from fmu.errors import FMUBuildError

__all__ = ["Target", "host_target", "windows_target", "fmi_include_dir", "compile_shared"]


@dataclass(frozen=True)
class Target:
    """A compiler and the FMI platform folder names of its binaries."""

    cc: str
    fmi2_platform: str
    fmi3_platform: str
    suffix: str
    flags: tuple[str, ...]

    def platform(self, version: int) -> str:
        """``binaries/<platform>`` folder name for FMI ``version``."""
        return self.fmi2_platform if version == 2 else self.fmi3_platform


def host_target() -> Target:
    """Linux x86-64 with the system gcc.

    Returns
    -------
    Target
        Compiler, platform folder and library suffix.
    """
    import fmpy

    gcc = shutil.which("gcc") or "/usr/bin/gcc"
    return Target(gcc, fmpy.platform, fmpy.platform_tuple, ".so", ("-fPIC", "-D_POSIX_C_SOURCE=200809L"))


def windows_target() -> Target | None:
    """64-bit Windows with ``x86_64-w64-mingw32-gcc``, or None if it is not installed.

    Returns
    -------
    Target or None
        The cross target.
    """
    cc = shutil.which("x86_64-w64-mingw32-gcc")
    if cc is None:
        return None
    return Target(cc, "win64", "x86_64-windows", ".dll", ("-static-libgcc",))


def fmi_include_dir() -> Path:
    """Directory of the FMI 2.0/3.0 headers shipped with fmpy (``fmpy/c-code``).

    Returns
    -------
    pathlib.Path
        The directory.
    """
    import fmpy

    d = Path(fmpy.__file__).parent / "c-code"
    if not (d / "fmi2Functions.h").is_file() or not (d / "fmi3Functions.h").is_file():
        raise FMUBuildError(f"FMI headers not found in {d} (fmpy installation incomplete?)")
    return d


def compile_shared(
    src_dir: str | os.PathLike,
    source: str,
    out: str | os.PathLike,
    *,
    target: Target | None = None,
    hidden: bool = True,
    extra: tuple[str, ...] = (),
) -> Path:
    """Compile the one-translation-unit ``source`` (in ``src_dir``) into the shared library ``out``.

    ``-O2 -shared -std=c99 -Wall -Wextra``, the FMI headers on the include path, ``-lm``; with
    ``hidden`` only the FMI functions are exported.

    Parameters
    ----------
    src_dir : path
        Directory of the sources.
    source : str
        The translation unit (file name in ``src_dir``).
    out : path
        The shared library to write.
    target : Target, optional
        Compiler and platform (default :func:`host_target`).
    hidden : bool
        Export only the FMI functions.
    extra : tuple of str
        Further compiler flags.

    Returns
    -------
    pathlib.Path
        ``out``.

    Raises
    ------
    FMUBuildError
        Compiler missing or failing (its output in the message).
    """
    t = target or host_target()
    src_dir, out = Path(src_dir), Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    cmd = [
        t.cc,
        "-O2",
        "-shared",
        "-std=c99",
        "-Wall",
        "-Wextra",
        *t.flags,
        f"-I{src_dir}",
        f"-I{fmi_include_dir()}",
    ]
    if hidden:
        cmd.append("-fvisibility=hidden")
    cmd += [*extra, str(src_dir / source), "-o", str(out), "-lm"]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    except OSError as exc:
        raise FMUBuildError(f"cannot run the C compiler ({t.cc}): {exc}") from None
    if res.returncode != 0:
        raise FMUBuildError(f"{Path(t.cc).name} failed ({' '.join(cmd)}):\n{res.stderr.strip()}")
    if res.stderr.strip():
        raise FMUBuildError(f"{Path(t.cc).name} warnings ({' '.join(cmd)}):\n{res.stderr.strip()}")
    return out
