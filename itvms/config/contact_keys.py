"""The keys of the contact: ``[lubricant]``, ``[surface]``, ``[ehl]``, ``[model]``, ``[table]``
(declared with :func:`itvms.keys.key`; collected in :data:`itvms.config.KEYS`).
"""

from __future__ import annotations

from dataclasses import dataclass

from itvms.errors import ConfigError
from itvms.keys import TABLE_ALWAYS, TABLE_LUBRICATED, TABLE_NEVER, key

_A, _N, _L = TABLE_ALWAYS, TABLE_NEVER, TABLE_LUBRICATED


#: values of ``model.contact`` (itvms.contact.conjunction): the lubricated contact term of a tooth pair
CONTACT_MODES = ("paper", "series")
#: values of ``model.asperity`` (the registry itvms.contact.asperity_models.ASPERITY_MODELS): summit law
ASPERITY_MODEL_NAMES = ("gw", "kogut-etsion")


@dataclass(frozen=True)
class LubricantConfig:
    """Lubricant (Table 1 for eta0, p0, Z; the rest are documented defaults)."""

    eta0_Pas: float = key(
        0.05, unit="Pas", lo=0.0, hi=100.0, lo_open=True, table=_L, doc="ambient dynamic viscosity eta_0"
    )
    p0_Pa: float = key(
        1.96e8, unit="Pa", lo=0.0, lo_open=True, table=_L, doc="Roelands reference pressure p_0"
    )
    Z: float = key(0.68, unit="1", lo=0.1, hi=1.5, table=_L, doc="Roelands pressure-viscosity index Z")
    rho0_kg_m3: float = key(870.0, unit="kg_m3", lo=100.0, hi=3000.0, table=_L, doc="ambient density rho_0")
    B0_GPa: float = key(
        1.5,
        unit="GPa",
        lo=0.0,
        hi=100.0,
        lo_open=True,
        table=_L,
        doc="bulk modulus at ambient pressure B_0 (Tait)",
    )
    B0_prime: float = key(
        11.0,
        unit="1",
        lo=0.0,
        hi=50.0,
        lo_open=True,
        table=_L,
        doc="pressure derivative B_0' of the bulk modulus (Tait); the paper prints 1.1, "
        "only ~11 agrees with its own Dowson-Higginson density law (docs/model/deviations.md)",
    )


@dataclass(frozen=True)
class SurfaceConfig:
    """Weierstrass-Mandelbrot roughness (Table 1; the unit of G and the rest in docs/model/contact.md)."""

    D: float = key(
        2.8,
        unit="1",
        lo=2.0,
        hi=3.0,
        lo_open=True,
        hi_open=True,
        table=_L,
        doc="fractal dimension of the surface",
    )
    G: float = key(
        1e-4,
        unit="mm",
        lo=0.0,
        hi=1.0,
        lo_open=True,
        table=_L,
        stem_unit=False,
        doc="characteristic length scale G of the W-M function, read in mm (the unit of surface.L_mm)",
    )
    L_mm: float = key(1.0, unit="mm", lo=0.0, hi=100.0, lo_open=True, table=_L, doc="sample length L")
    seed: int = key(0, unit="1", lo=0, hi=2**63 - 1, table=_L, doc="seed of the random W-M phases")
    gamma: float = key(1.5, unit="1", lo=1.0, hi=5.0, lo_open=True, table=_L, doc="frequency density gamma")
    ridges: int = key(10, unit="1", lo=1, hi=200, table=_L, doc="number M of superposed ridges")


@dataclass(frozen=True)
class EHLConfig:
    """Line-contact EHL settings (Table 1): domain in Hertz half-widths, nodes, tolerance."""

    nodes: int = key(256, unit="1", lo=33, hi=16385, table=_L, doc="grid nodes of the Reynolds solution")
    x_in: float = key(
        -4.0, unit="1", lo=-50.0, hi=-1.0, table=_L, doc="inlet of the domain, Hertz half-widths"
    )
    x_out: float = key(
        1.5, unit="1", lo=1.0, hi=20.0, table=_L, doc="outlet of the domain, Hertz half-widths"
    )
    tolerance: float = key(1e-5, unit="1", lo=1e-14, hi=1e-1, table=_L, doc="relative tolerance of the solve")
    max_iter: int = key(200, unit="1", lo=1, hi=100_000, table=_L, doc="Newton iteration limit")


@dataclass(frozen=True)
class ModelConfig:
    """Which stiffness model: dry, lubricated, lubricated + rough; the contact term; the resolution."""

    lubrication: bool = key(True, unit="", table=_A, doc="oil film between the teeth (EHL)")
    roughness: bool = key(
        True, unit="", table=_A, doc="W-M rough surfaces (asperity stiffness); needs model.lubrication"
    )
    contact: str = key(
        "paper",
        unit="",
        choices=CONTACT_MODES,
        table=_A,
        doc='lubricated contact term: "paper" = k_r + k_o replaces the Hertz contact stiffness (Zhou et al. '
        '2026, section 2.3), "series" = Hertz compliance in series with k_r + k_o (docs/model/contact.md)',
    )
    asperity: str = key(
        "kogut-etsion",
        unit="",
        choices=ASPERITY_MODEL_NAMES,
        table=_L,
        doc='summit law of the rough contact: "kogut-etsion" (elastic-plastic, Kogut & Etsion 2002/2003) '
        'or "gw" (elastic, Greenwood & Williamson 1966)',
    )
    points_per_mesh: int = key(
        64, unit="1", lo=4, hi=100_000, table=_A, doc="points per mesh period along the angle axis"
    )

    def cross_check(self) -> None:
        """The combinations a single key's range cannot express."""
        if self.roughness and not self.lubrication:
            # rough dry contact is not a case of the paper; keep the model matrix explicit
            raise ConfigError(
                "model.roughness = true needs model.lubrication = true (the asperity term is the mixed-EHL "
                "share of the lubricated contact); got model.lubrication = false"
            )


@dataclass(frozen=True)
class TableConfig:
    """The stiffness table: regularisation of its jumps and its load axis."""

    regularise_deg: float = key(
        0.5,
        unit="deg",
        lo=0.0,
        hi=10.0,
        table=_A,
        doc="C1 blend width at stiffness jumps, degrees of rotation of the cracked gear (0 = off)",
    )
    regularise_transitions: bool = key(
        False, unit="", table=_A, doc="also blend the single/double-contact transitions"
    )
    loads_N: tuple[float, ...] = key(
        (),
        unit="N",
        lo=0.0,
        lo_open=True,
        table=_A,
        doc="load axis (total normal mesh force values); empty = one curve at the operating torque",
    )
