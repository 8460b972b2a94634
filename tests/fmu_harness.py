"""Build and run the strict FMI 2.0 importer of ``tests/c/fmi2_harness.c`` against a built FMU.

The value references come from the FMU's own ``modelDescription.xml`` (a generated header), so the
harness trusts the model description exactly as an importer does.
"""

from __future__ import annotations

import shutil
import subprocess
import zipfile
from functools import cache
from pathlib import Path

from fmpy import read_model_description

from fmu.codegen import c_name
from fmu.compile import fmi_include_dir
from tests.fmu_support import tmpdir

__all__ = ["Harness", "harness_for"]

SOURCE = Path(__file__).parent / "c" / "fmi2_harness.c"


class Harness:
    """The compiled harness for one unpacked FMI 2.0 FMU."""

    def __init__(self, fmu: Path, work: Path):
        self.dir = work / "fmu"
        with zipfile.ZipFile(fmu) as z:
            z.extractall(self.dir)
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.vars = self.md.modelVariables
        ident = self.md.modelExchange.modelIdentifier
        self.so = self.dir / "binaries" / "linux64" / f"{ident}.so"
        self.resources = (self.dir / "resources").as_uri()
        outs = [v.valueReference for v in self.vars if v.causality == "output"]
        ins = [v.valueReference for v in self.vars if v.causality == "input"]
        lines = [f'#define GUID "{self.md.guid}"', f"#define NX {self.md.numberOfContinuousStates}"]
        lines += [f"#define NZ {self.md.numberOfEventIndicators}"]
        lines += [f"#define VR_{c_name(n)} {r}" for n, r in self.vr.items()]
        lines += [f"#define NOUT {len(outs)}", f"#define NIN {len(ins)}"]
        lines += [f"static const fmi2ValueReference OUTS[] = {{{', '.join(map(str, outs))}}};"]
        lines += [f"static const fmi2ValueReference INPUTS[] = {{{', '.join(map(str, ins))}}};"]
        header = work / "vrs.h"
        header.write_text('#include "fmi2FunctionTypes.h"\n' + "\n".join(lines) + "\n")
        self.exe = work / "harness"
        cc = shutil.which("cc") or "gcc"
        subprocess.run(
            [
                cc,
                "-O2",
                "-std=c99",
                "-D_POSIX_C_SOURCE=200809L",
                f"-I{fmi_include_dir()}",
                "-include",
                str(header),
                str(SOURCE),
                "-o",
                str(self.exe),
                "-ldl",
                "-lm",
            ],
            check=True,
            capture_output=True,
        )

    def command(self, *args: object, valgrind: bool = False) -> list[str]:
        cmd = [str(self.exe), str(self.so), self.resources, *map(str, args)]
        if valgrind:
            cmd = [
                "valgrind",
                "--error-exitcode=99",
                "--leak-check=full",
                "--errors-for-leak-kinds=definite,indirect",
                *cmd,
            ]
        return cmd

    def run(self, *args: object) -> list[list[str]]:
        """Run a harness command; return its output lines split into words."""
        r = subprocess.run(self.command(*args), capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            raise AssertionError(
                f"harness {args} exit {r.returncode}:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
            )
        return [line.split() for line in r.stdout.splitlines()]


@cache
def harness_for(fmu: Path) -> Harness:
    """The harness for ``fmu`` (an FMI 2.0 ``.fmu``), compiled once per process."""
    work = tmpdir() / f"harness-{fmu.parent.name}-{fmu.stem}"
    work.mkdir(parents=True, exist_ok=True)
    return Harness(fmu, work)
