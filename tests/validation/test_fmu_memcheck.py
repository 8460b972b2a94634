"""Memory check: valgrind on a small C driver that dlopens the FMI 2.0 binary and runs a simulate cycle.

The driver instantiates a CS and an ME instance, steps 0.01 s (CS, with breakpoint events) and a few
ME evaluations, gets/sets/serialises the FMU state, provokes the error paths (bad parameter, NaN
input, missing resource table), resets and frees everything. valgrind must report no errors and no
definitely/indirectly lost bytes. Skipped when valgrind or gcc is missing.
"""

from __future__ import annotations

import shutil
import subprocess
import zipfile

import pytest

from fmu.compile import fmi_include_dir
from tests.fmu_support import built_fmus

DRIVER = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
    (void)e; (void)n; (void)c; if (s >= fmi2Warning) fprintf(stderr, "[%d] %s\n", s, m);
}
#define SYM(name) name##TYPE *name = (name##TYPE *)dlsym(h, #name); if (!name) return 2;

int main(int argc, char **argv) {
    void *h = dlopen(argv[1], RTLD_NOW);
    if (!h) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    SYM(fmi2Instantiate) SYM(fmi2FreeInstance) SYM(fmi2SetupExperiment) SYM(fmi2EnterInitializationMode)
    SYM(fmi2ExitInitializationMode) SYM(fmi2DoStep) SYM(fmi2GetReal) SYM(fmi2SetReal) SYM(fmi2Reset)
    SYM(fmi2GetFMUstate) SYM(fmi2SetFMUstate) SYM(fmi2FreeFMUstate) SYM(fmi2SerializedFMUstateSize)
    SYM(fmi2SerializeFMUstate) SYM(fmi2DeSerializeFMUstate) SYM(fmi2Terminate) SYM(fmi2GetDerivatives)
    SYM(fmi2GetEventIndicators) SYM(fmi2NewDiscreteStates) SYM(fmi2EnterContinuousTimeMode)
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    const char *guid = argv[2], *res = argv[3];
    fmi2Component c = fmi2Instantiate("cs", fmi2CoSimulation, guid, res, &cb, fmi2False, fmi2True);
    if (!c) return 3;
    fmi2ValueReference vr_dte = (fmi2ValueReference)atoi(argv[4]), vr_m = (fmi2ValueReference)atoi(argv[5]);
    fmi2ValueReference vr_t = (fmi2ValueReference)atoi(argv[6]);
    double bad = -1.0, nan = 0.0 / 0.0, y = 0.0;
    if (fmi2SetReal(c, &vr_m, 1, &bad) != fmi2Error) return 4;
    fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(c);
    if (fmi2ExitInitializationMode(c) != fmi2OK) return 5;
    if (fmi2SetReal(c, &vr_t, 1, &nan) != fmi2Error) return 6;
    fmi2FMUstate st = NULL, st2 = NULL;
    for (int i = 0; i < 100; i++) {
        if (fmi2DoStep(c, i * 1e-4, 1e-4, fmi2True) != fmi2OK) return 7;
        if (i == 50) fmi2GetFMUstate(c, &st);
    }
    fmi2GetReal(c, &vr_dte, 1, &y);
    size_t n = 0;
    fmi2SerializedFMUstateSize(c, st, &n);
    fmi2Byte *buf = malloc(n);
    fmi2SerializeFMUstate(c, st, buf, n);
    fmi2DeSerializeFMUstate(c, buf, n, &st2);
    fmi2SetFMUstate(c, st2);
    free(buf);
    fmi2FreeFMUstate(c, &st);
    fmi2FreeFMUstate(c, &st2);
    fmi2Reset(c);
    fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    fmi2DoStep(c, 0.0, 1e-4, fmi2True);
    fmi2Terminate(c);
    fmi2FreeInstance(c);
    /* ME: a few evaluations and an event update */
    fmi2Component m = fmi2Instantiate("me", fmi2ModelExchange, guid, res, &cb, fmi2False, fmi2False);
    fmi2SetupExperiment(m, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(m);
    fmi2ExitInitializationMode(m);
    fmi2EventInfo ei;
    fmi2NewDiscreteStates(m, &ei);
    fmi2EnterContinuousTimeMode(m);
    double dx[12], z[4];
    if (fmi2GetDerivatives(m, dx, 12) != fmi2OK || fmi2GetEventIndicators(m, z, 4) != fmi2OK) return 8;
    fmi2FreeInstance(m);
    /* missing resource table: error at initialisation, no leak */
    fmi2Component e = fmi2Instantiate("bad", fmi2CoSimulation, guid, "file:///nonexistent/dir/", &cb, 0, 0);
    fmi2EnterInitializationMode(e);
    if (fmi2ExitInitializationMode(e) != fmi2Error) return 9;
    fmi2FreeInstance(e);
    dlclose(h);
    printf("dte %.6e\n", y);
    return 0;
}
"""


@pytest.mark.slow
def test_valgrind_clean(tmp_path):
    if shutil.which("valgrind") is None or shutil.which("gcc") is None:
        pytest.skip("valgrind or gcc not installed")
    from fmpy import read_model_description

    fmu = built_fmus()[2]
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp_path / "fmu")
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    (tmp_path / "driver.c").write_text(DRIVER)
    exe = tmp_path / "driver"
    subprocess.run(
        ["gcc", "-g", "-O0", f"-I{fmi_include_dir()}", str(tmp_path / "driver.c"), "-o", str(exe), "-ldl"],
        check=True,
    )
    so = tmp_path / "fmu" / "binaries" / "linux64" / "itvms_gear.so"
    res_uri = (tmp_path / "fmu" / "resources").as_uri()
    cmd = [
        "valgrind",
        "--error-exitcode=99",
        "--leak-check=full",
        "--errors-for-leak-kinds=definite,indirect",
        str(exe),
        str(so),
        md.guid,
        res_uri,
        str(vr["dte"]),
        str(vr["mass_pinion"]),
        str(vr["torque_drive"]),
    ]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=110)
    assert r.returncode == 0, f"valgrind/driver exit {r.returncode}:\n{r.stdout}\n{r.stderr[-3000:]}"
    assert "ERROR SUMMARY: 0 errors" in r.stderr, r.stderr[-3000:]
    assert "definitely lost: 0 bytes" in r.stderr or "All heap blocks were freed" in r.stderr, r.stderr[
        -2000:
    ]
