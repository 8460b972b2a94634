"""Figure of docs/model/stiffness-tip-relief: peak-to-peak loaded static transmission error (PPTE) of the
healthy baseline pair (dry contact) against the amount of a long linear tip relief on both gears, at the
design load and at lighter and heavier loads (the trend of Harris 1958 / Smith 2003, ch. 3).

Run: ``python docs/tip_relief_figure.py`` (writes ``docs/images/tip_relief_ppte.png``, prints the
minimum of each curve).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from itvms.config import Config  # noqa: E402
from itvms.mesh import mesh_stiffness  # noqa: E402
from itvms.modification import TipRelief  # noqa: E402
from itvms.stiffness import mesh_model_for  # noqa: E402

OUT = Path(__file__).resolve().parent / "images" / "tip_relief_ppte.png"


def main() -> None:
    cfg = Config().with_(model={"lubrication": False, "roughness": False}, crack={"type": "none"})
    model = mesh_model_for(cfg)
    pair, F = model.pair, model.normal_load
    length = (pair.contact_ratio - 1.0) * pair.base_pitch
    c0 = mesh_stiffness(model, 64, angle_gear="pinion")
    d_single = F / float(np.mean(c0.k[c0.n_contact == 1]))
    ratios = np.linspace(0.0, 2.0, 81)
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=120)
    for factor, style in ((0.3, "--"), (1.0, "-"), (1.5, ":")):
        ppte = []
        for r in ratios:
            m = dataclasses.replace(model, relief=TipRelief("linear", r * d_single, length, "both"))
            ppte.append(np.ptp(mesh_stiffness(m, 64, angle_gear="pinion", load=factor * F).ste))
        ppte = np.array(ppte) * 1e6
        i = int(np.argmin(ppte))
        print(
            f"load {factor:.1f} x F: PPTE {ppte[0]:.3f} um unmodified, minimum {ppte[i]:.3f} um at "
            f"C_a = {ratios[i]:.3f} x delta_single ({ratios[i] * d_single * 1e6:.2f} um)"
        )
        ax.plot(ratios, ppte, style, label=f"{factor:.1f} x design load ({factor * F:.0f} N)")
    ax.axvline(1.0, color="0.5", lw=0.8)
    ax.set_xlabel(f"tip relief C_a / single-pair deflection at the design load ({d_single * 1e6:.2f} µm)")
    ax.set_ylabel("peak-to-peak loaded static TE, µm")
    ax.set_title(
        f"Long linear tip relief on both gears (L_a = {length * 1e3:.2f} mm along the line of action)"
    )
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT)
    print(f"wrote {OUT}; single-pair deflection {d_single * 1e6:.3f} um, F = {F:.1f} N")


if __name__ == "__main__":
    main()
