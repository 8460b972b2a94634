"""Bad command lines: (id, argv, expected message fragment). ``{d}`` is the directory of badfiles.

Every case must end with exit code 2 and one line ``itvms: error: ...`` (or argparse's ``error:``
line) on stderr, no traceback. Commands that would compute use the dry, coarse model (``DRY``) so
that each case takes well under a second.
"""

from __future__ import annotations

DRY = [
    "--set",
    "model.lubrication=false",
    "--set",
    "model.roughness=false",
    "--set",
    "model.points_per_mesh=16",
]


def _s(*kv: str) -> list[str]:
    out = []
    for x in kv:
        out += ["--set", x]
    return out


#: stiffness (dry, coarse) with options
def _stiff(*extra: str) -> list[str]:
    return ["stiffness", *DRY, *extra]


#: stiffness writing the table t.npz (dry, coarse)
def _table(*extra: str) -> list[str]:
    return _stiff("--out", "{d}/t.npz", *extra)


#: stiffness with overrides (dry, coarse)
def _st(*kv: str) -> list[str]:
    return _stiff(*_s(*kv))


#: simulate on the good table
def _sim(*extra: str) -> list[str]:
    return ["simulate", "--table", "{d}/good.npz", *extra]


CASES: list[tuple[str, list[str], str]] = [
    # --- config files
    ("config-dir", ["stiffness", "--config", "{d}/cfgdir"], "--config expects a TOML file"),
    ("config-nonutf8", ["stiffness", "--config", "{d}/nonutf8.toml"], "not UTF-8"),
    ("config-missing", ["stiffness", "--config", "{d}/missing.toml"], "config file not found"),
    ("config-badtoml", ["stiffness", "--config", "{d}/badtoml.toml"], "not valid TOML"),
    (
        "config-unknown-section",
        ["stiffness", "--config", "{d}/unknown_section.toml"],
        "unknown config section",
    ),
    ("config-badtype", ["stiffness", "--config", "{d}/badtype.toml"], "gear.z1 must be an integer"),
    # --- --set syntax and values
    ("set-no-eq", ["stiffness", "--set", "gear.z1"], "--set expects section.key=value"),
    ("set-no-section", ["stiffness", "--set", "z1=3"], "--set key must be section.key"),
    ("set-unknown-key", _st("gear.zz=3"), "unknown config key 'gear.zz'"),
    ("set-unknown-section", _st("gears.z1=3"), "unknown config section"),
    ("z1-text", _st("gear.z1=abc"), "gear.z1 must be an integer"),
    ("z1-low", _st("gear.z1=7"), "gear.z1 must be in"),
    ("z1-high", _st("gear.z1=401"), "gear.z1 must be in"),
    ("z1-float", _st("gear.z1=16.5"), "gear.z1 must be an integer"),
    ("module-zero", _st("gear.module_mm=0"), "gear.module_mm must be in"),
    ("module-nan", _st("gear.module_mm=nan"), "gear.module_mm must be in"),
    ("face-width-neg", _st("gear.face_width_mm=-1"), "gear.face_width_mm must be in"),
    ("pressure-angle", _st("gear.pressure_angle_deg=50"), "gear.pressure_angle_deg must be in"),
    ("x1-high", _st("gear.x1=3"), "gear.x1 must be in"),
    ("bore-zero", _st("gear.bore_radius_mm=0"), "gear.bore_radius_mm must be in"),
    ("bore-large", _st("gear.bore_radius_mm=40"), "bore radius must be below the root radius"),
    ("poisson-half", _st("material.poisson_ratio=0.5"), "material.poisson_ratio must be in"),
    ("youngs-inf", _st("material.youngs_modulus_GPa=inf"), "material.youngs_modulus_GPa must be in"),
    ("torque-zero", _st("operating.torque_Nm=0"), "operating.torque_Nm must be in"),
    ("speed-neg", _st("operating.speed_rpm=-5"), "operating.speed_rpm must be in"),
    ("crack-type", _st("crack.type=foo"), "crack.type must be one of"),
    ("crack-depth", _st("crack.depth_pct=201"), "crack.depth_pct must be in"),
    ("crack-angle", _st("crack.angle_deg=1"), "crack.angle_deg must be in"),
    ("crack-tooth-pinion", _st("crack.tooth=100"), "crack.tooth must be in [0, 15]"),
    ("crack-tooth-wheel", _st("crack.gear=wheel", "crack.tooth=24"), "crack.tooth must be in [0, 23]"),
    ("crack-gear", _st("crack.gear=both"), "crack.gear must be one of"),
    ("crack-path", _st("crack.path=zigzag"), "crack.path must be one of"),
    ("ehl-nodes-low", _st("ehl.nodes=10"), "ehl.nodes must be in"),
    ("ehl-nodes-memory", ["stiffness", "--set", "ehl.nodes=16385"], "ehl.nodes = 16385 needs dense"),
    ("ehl-tolerance", _st("ehl.tolerance=1"), "ehl.tolerance must be in"),
    ("rough-dry", ["stiffness", *_s("model.lubrication=false", "model.roughness=true")], "model.roughness"),
    ("points-per-mesh", _st("model.points_per_mesh=2"), "model.points_per_mesh must be in"),
    ("contact-mode", _st("model.contact=foo"), "model.contact must be one of"),
    ("surface-D", _st("surface.D=3"), "surface.D must be in"),
    ("lubricant-Z", _st("lubricant.Z=5"), "lubricant.Z must be in"),
    ("regularise", _st("table.regularise_deg=20"), "table.regularise_deg must be in"),
    ("loads-neg", _st("table.loads_N=-1"), "table.loads_N[0] must be in"),
    (
        "iso-z400",
        _st("gear.z1=400", "gear.z2=400", "crack.type=none", "model.points_per_mesh=4"),
        "ISO 6336-1",
    ),
    # --- stiffness options
    ("loads-text", _table("--loads", "abc"), "--loads expects"),
    (
        "loads-zero",
        _table("--loads", "0"),
        "--loads (sets table.loads_N) must be in (0.0, inf) N; got 0.0",
    ),
    (
        "loads-nan",
        _table("--loads", "100,nan"),
        "--loads (sets table.loads_N) must be in",
    ),
    (
        "loads-list-text",
        _table("--loads", "100,abc"),
        "--loads expects comma-separated",
    ),
    (
        "loads-repeated",
        _table("--loads", "100,100"),
        "--loads values must be distinct",
    ),
    (
        "loads-no-out",
        _stiff("--loads", "100,200"),
        "--loads applies to the table written by --out",
    ),
    (
        "regularise-neg",
        _table("--regularise", "-1"),
        "--regularise (sets table.regularise_deg) must be in [0.0, 10.0] deg; got -1.0",
    ),
    (
        "regularise-no-out",
        _stiff("--regularise", "1"),
        "--regularise applies to the table written by --out",
    ),
    (
        "stiffness-plot-format",
        _stiff("--plot", "{d}/p.xyz"),
        "--plot expects a file ending in .avif",
    ),
    (
        "stiffness-out-format",
        _stiff("--out", "{d}/t.txt"),
        "--out expects a file ending in .npz; got",
    ),
    (
        "stiffness-csv-format",
        _stiff("--csv", "{d}/c.npz"),
        "--csv expects a file ending in .csv",
    ),
    ("stiffness-workers", _stiff("--workers", "0"), "--workers must be in [1, 1024]; got 0"),
    ("ehl-nodes-memory-ehl", ["ehl", "--set", "ehl.nodes=16385"], "ehl.nodes = 16385 needs dense"),
    ("ehl-w-negative", ["ehl", "--w", "-3"], "--w must be in (0, 1e+09]; got -3.0"),
    ("ehl-R-inf", ["ehl", "--R", "inf"], "--R must be in (0, 10]; got inf"),
    ("stiffness-out-dir", _stiff("--out", "{d}/adir.npz"), "--out expects a file path"),
    ("stiffness-csv-dir", _stiff("--csv", "{d}/adir"), "--csv expects a file path"),
    ("stiffness-out-missing", _stiff("--out", "{d}/missing/t.npz"), "does not exist"),
    ("stiffness-plot-missing", _stiff("--plot", "{d}/missing/p.png"), "--plot expects a file"),
    ("stiffness-out-under-file", _stiff("--out", "{d}/afile/t.npz"), "is not a directory"),
    # --- dynamics settings
    ("dyn-model", _sim(*_s("dynamics.model=2dof")), "dynamics.model must be one of"),
    ("dyn-rtol", _sim(*_s("dynamics.rtol=0")), "dynamics.rtol must be in"),
    ("dyn-atol-zero", _sim(*_s("dynamics.atol=0")), "dynamics.atol must be in"),
    ("dyn-atol-one", _sim(*_s("dynamics.atol=1")), "dynamics.atol must be well below"),
    ("dyn-duration-zero", _sim(*_s("dynamics.duration_s=0")), "dynamics.duration_s must be in"),
    ("dyn-rate-low", _sim(*_s("dynamics.rate_hz=0.5")), "dynamics.rate_hz must be in"),
    ("dyn-engine", _sim(*_s("dynamics.engine=dop853", "dynamics.method=RK45")), "dynamics.engine"),
    ("dyn-warmup", _sim(*_s("dynamics.warmup_revs=1e4")), "right-hand-side evaluations"),
    ("dyn-bearing", _sim(*_s("dynamics.bearing_stiffness_N_m=1e20")), "right-hand-side evaluations"),
    ("dyn-duration-1e4", _sim("--duration", "1e4"), "samples"),
    ("dyn-rate-1e8", _sim("--rate", "1e8", "--duration", "1"), "samples"),
    ("dyn-duration-neg", _sim("--duration", "-1"), "dynamics.duration_s must be in"),
    ("dyn-duration-text", _sim("--duration", "abc"), "invalid float value"),
    # --- simulate outputs (checked before the simulation)
    ("mcap-missing-dir", _sim("--mcap", "{d}/missing/x.mcap"), "--mcap expects a file in an existing"),
    ("rrd-missing-dir", _sim("--rrd", "{d}/missing/x.rrd"), "--rrd expects a file in an existing"),
    ("mcap-dir", _sim("--mcap", "{d}/adir"), "--mcap expects a file path"),
    ("sim-plot-missing", _sim("--plot", "{d}/missing/p.png"), "--plot expects a file"),
    ("sim-mcap-format", _sim("--mcap", "{d}/x.txt"), "--mcap expects a file ending in .mcap"),
    ("sim-rrd-format", _sim("--rrd", "{d}/x.mcap"), "--rrd expects a file ending in .rrd"),
    ("sim-spectrogram-format", _sim("--spectrogram", "{d}/s"), "--spectrogram expects a file ending in"),
    # --- tables
    ("table-missing", ["simulate", "--table", "{d}/missing.npz"], "file not found"),
    ("table-garbage", ["simulate", "--table", "{d}/garbage.npz"], "corrupt or truncated"),
    ("table-truncated", ["simulate", "--table", "{d}/truncated.npz"], "corrupt or truncated"),
    ("table-empty", ["simulate", "--table", "{d}/empty.npz"], "corrupt or truncated"),
    ("table-strings", ["simulate", "--table", "{d}/k_strings.npz"], "k must be stored as numbers"),
    ("table-format-v2", ["simulate", "--table", "{d}/format_v2.npz"], "format_version must be 1"),
    ("table-nometa", ["simulate", "--table", "{d}/nometa.npz"], "missing key(s) metadata_json"),
    ("table-hash", ["simulate", "--table", "{d}/hash_mismatch.npz"], "content hash mismatch"),
    ("table-nogeom", ["simulate", "--table", "{d}/nogeom.npz"], "the table's metadata has no geometry"),
    ("table-k-x1e12", ["simulate", "--table", "{d}/k_x1e12.npz"], "ISO 6336-1"),
    ("table-k-x1e-11", ["simulate", "--table", "{d}/k_x1e-11.npz"], "ISO 6336-1"),
    ("table-dir", ["simulate", "--table", "{d}/adir"], "file not found"),
    # --- fmu, run, study
    (
        "fmu-out-file",
        ["fmu", "build", "--table", "{d}/good.npz", "--out", "{d}/afile"],
        "--out expects a directory",
    ),
    (
        "fmu-nogeom",
        ["fmu", "build", "--table", "{d}/nogeom.npz", "--out", "{d}/fmu"],
        "metadata has no geometry",
    ),
    ("fmu-table-missing", ["fmu", "build", "--table", "{d}/missing.npz", "--out", "{d}/fmu"], "not found"),
    (
        "fmu-name",
        ["fmu", "build", "--table", "{d}/good.npz", "--out", "{d}/fmu", "--name", "1bad-id"],
        "name",
    ),
    ("run-out-file", ["run", "--out", "{d}/afile", "--quick"], "--out expects a directory"),
    ("run-out-under-file", ["run", "--out", "{d}/afile/sub", "--quick"], "is a file"),
    ("study-name", ["study", "nosuchstudy", *DRY, "--out", "{d}/st"], "nosuchstudy"),
    ("unknown-command", ["frobnicate"], "invalid choice"),
]
