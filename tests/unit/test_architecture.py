"""The layer contracts of pyproject.toml ([tool.importlinter]) hold, and they can fail.

Architecture: docs/model/00-structure.md, "Architecture". The contracts are checked with
import-linter (``lint-imports``); a deliberate forbidden import in a copy of the tree must break them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from itvms.config import Config, load_config

ROOT = Path(__file__).resolve().parents[2]
LINT = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))


def _lint(root: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run(
        [LINT, "--config", str(root / "pyproject.toml"), "--no-cache"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def _contracts() -> dict[str, dict]:
    data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    return {c["id"]: c for c in data["tool"]["importlinter"]["contracts"]}


def test_contracts_hold_on_the_tree():
    res = _lint(ROOT)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "8 kept, 0 broken" in res.stdout


def test_core_contract_lists_every_core_module():
    # a new module of itvms must join the core contract (or the library layer, or the face)
    children = {
        f"itvms.{p.stem if p.suffix == '.py' else p.name}"
        for p in (ROOT / "itvms").iterdir()
        if (p.suffix == ".py" and p.stem != "__init__") or (p.is_dir() and (p / "__init__.py").exists())
    }
    assert set(_contracts()["core"]["source_modules"]) == children - {"itvms.app", "itvms.pipeline"}


@pytest.mark.parametrize(
    "module, line, contract",
    [
        ("itvms/geometry.py", "import dynamics.params", "core: itvms (without itvms.pipeline"),
        ("dynamics/params.py", "import itvms.assembly", "dynamics: from itvms only"),
        ("itvms/table/stiffness_table.py", "import itvms.app.cli", "face: nothing imports itvms.app"),
        ("itvms/stiffness.py", "import itvms.pipeline.simulation", "core: itvms (without itvms.pipeline"),
        ("itvms/pipeline/job.py", "import itvms.app.cli", "pipeline: the library layer"),
    ],
)
def test_forbidden_import_breaks_the_contracts(tmp_path, module, line, contract):
    for name in ("itvms", "dynamics", "fmu"):
        shutil.copytree(ROOT / name, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / module
    target.write_text(target.read_text(encoding="utf-8") + f"\n{line}  # deliberate violation\n")
    res = _lint(tmp_path)
    assert res.returncode != 0, res.stdout
    assert contract in res.stdout and "BROKEN" in res.stdout


def test_baseline_toml_mirrors_the_config_defaults():
    """configs/baseline.toml holds the defaults of the key declaration, itvms/config/ (each default is defined there once)."""
    assert load_config(ROOT / "configs" / "baseline.toml") == Config()
