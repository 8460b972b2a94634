"""numpydoc Parameters / Returns on every public function of the modules listed here (numpydoc's
validator, ``numpydoc.validate``: GL08 no docstring, PR01 a parameter not documented, RT01 no
Returns section of a function that returns a value).

The list grows module by module until it holds the whole of itvms, dynamics and fmu; a module that
joins it stays documented. ``python tests/unit/test_docstrings.py`` prints the count over all
public functions of the three packages.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import sys

import pytest

numpydoc_validate = pytest.importorskip("numpydoc.validate")

#: modules whose public functions are all documented (Parameters with units, Returns)
CHECKED = (
    "itvms.assembly",
    "itvms.atomic",
    "itvms.checks",
    "itvms.compliance",
    "itvms.config",
    "itvms.config.dynamics_keys",
    "itvms.config.stiffness_keys",
    "itvms.docstrings",
    "itvms.crack",
    "itvms.mesh",
    "itvms.modification",
    "itvms.table.regularise",
    "itvms.table.stiffness_table",
    "itvms.table.evaluation",
    "itvms.table.tabulate",
    "itvms.table.table_metadata",
    "itvms.table.canonical",
    "itvms.ensemble",
    "itvms.errors",
    "itvms.geometry",
    "itvms.iso6336",
    "itvms.keys",
    "itvms.plausibility",
    "itvms.stiffness",
    "itvms.stiffness_summary",
    "itvms.plots",
    "itvms.plots.stiffness",
    "itvms.plots.studies",
    "itvms.plots.surfaces",
    "itvms.studies",
    "itvms.study_defs",
    "itvms.study_runner",
    "itvms.study_tables",
    "fmu.build",
    "fmu.codegen",
    "fmu.compile",
    "fmu.package",
    "fmu.tablefile",
    "fmu.validate",
    "fmu.variables",
    "itvms.pipeline.simulation",
    "itvms.pipeline.guards",
    "itvms.pipeline.job",
    "itvms.pipeline.fmu_build",
    "itvms.pool",
    "itvms.contact.asperity",
    "itvms.contact.asperity_models",
    "itvms.contact.conjunction",
    "itvms.contact.contact_map",
    "itvms.contact.elastoplastic",
    "itvms.contact.hertz",
    "itvms.contact.model",
    "itvms.contact.oilfilm",
    "itvms.contact.surface",
    "itvms.contact.ehl.solver",
    "itvms.contact.ehl.newton",
    "itvms.contact.ehl.formulas",
    "itvms.contact.ehl.kernel",
    "itvms.contact.ehl.lubricant",
    "itvms.contact.ehl.operating",
    "dynamics.models",
    "dynamics.models.spec",
    "dynamics.logs.codec",
    "dynamics.logs.foxglove_layout",
    "dynamics.logs.mcap_file",
    "dynamics.logs.mcap_reader",
    "dynamics.logs.mcap_topics",
    "dynamics.logs.partials",
    "dynamics.logs.recording",
    "dynamics.logs.rerun_blueprint",
    "dynamics.logs.rerun_reader",
    "dynamics.logs.run_logs",
    "dynamics.logs.units",
    "dynamics.logs.views",
    "dynamics.acquisition",
    "dynamics.internal_record",
    "dynamics.batch",
    "dynamics.batch_rhs",
    "fmu.modeldescription",
    "dynamics.integrate",
    "dynamics.integrate.dop853",
    "dynamics.integrate.integrator",
    "dynamics.integrate.ivp",
    "dynamics.integrate.sampling",
    "dynamics.integrate.shooting",
    "dynamics.integrate.simulation",
    "dynamics.signals",
    "dynamics.logs.rrd_decode",
    "dynamics.dense",
    "dynamics.diagnostics",
    "dynamics.filters",
    "dynamics.indicators",
    "dynamics.monitoring",
    "dynamics.noise",
    "dynamics.order_tracking",
    "dynamics.params",
    "dynamics.synthetic",
    "dynamics.plots",
    "dynamics.spectrum_plots",
    "dynamics.overview_plots",
    "dynamics.runup_plots",
)
#: the numpydoc checks kept
CODES = {"GL08", "PR01", "RT01"}


def public_functions(module_name: str) -> list[str]:
    """Qualified names of the public functions defined in ``module_name``."""
    mod = importlib.import_module(module_name)
    return [
        f"{module_name}.{name}"
        for name, obj in vars(mod).items()
        if not name.startswith("_") and inspect.isfunction(obj) and obj.__module__ == module_name
    ]


def missing(qualname: str) -> set[str]:
    """The kept numpydoc error codes of one function."""
    return {code for code, _ in numpydoc_validate.validate(qualname)["errors"]} & CODES


@pytest.mark.parametrize("module_name", CHECKED)
def test_public_functions_document_parameters_and_returns(module_name):
    bad = {q: sorted(missing(q)) for q in public_functions(module_name)}
    bad = {q: codes for q, codes in bad.items() if codes}
    assert not bad, f"numpydoc Parameters/Returns missing (GL08/PR01/RT01): {bad}"


def count(roots=("itvms", "dynamics", "fmu")) -> tuple[int, int]:
    """(documented, public) functions of the packages, without the face itvms.app."""
    names: list[str] = []
    for root in roots:
        pkg = importlib.import_module(root)
        mods = [root] + [m.name for m in pkgutil.walk_packages(pkg.__path__, root + ".")]
        for m in mods:
            if m.startswith("itvms.app") or any(p.startswith("_") for p in m.split(".")[1:]):
                continue
            names += public_functions(m)
    return sum(1 for q in names if not missing(q)), len(names)


if __name__ == "__main__":
    ok, total = count()
    sys.stdout.write(f"public functions with Parameters/Returns: {ok} of {total}\n")
