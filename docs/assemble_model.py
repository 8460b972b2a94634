"""Assemble docs/MODEL.md from the chapters in docs/model/ (edit the chapters, then run this).

python docs/assemble_model.py          # write docs/MODEL.md
python docs/assemble_model.py --check  # exit 1 if docs/MODEL.md is out of date (used by a test)
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

HERE = Path(__file__).parent
CHAPTERS = [
    "00-structure.md",
    "01-geometry-compliance.md",
    "02-integrated.md",
    "tip-relief.md",
    "ehl.md",
    "contact.md",
    "table.md",
    "studies.md",
    "dynamics.md",
    "fmu.md",
    "logs.md",
    "validation.md",
    "deviations.md",
]
HEADER = """# itvms — model reference

Every equation the code implements, with its source, units and every assumption or interpretation.
Assembled from the chapters in `docs/model/` by `python docs/assemble_model.py` (edit the chapters;
a test checks this file is up to date). The source paper is Zhou et al., *An Improved Mesh Stiffness
Model for Cracked Spur Gears Considering Tooth Surface Contact Characteristics*, Machines 2026, 14, 759.

Data flow: config → geometry → tooth compliance (+ crack) → contact (EHL, surface) → I-TVMS table →
dynamics → logs / FMU.

"""


def _demote(text: str) -> str:
    """Chapters written with a top-level '# Title' become '## Title' (and their subsections shift)."""
    if re.match(r"^# ", text):
        return re.sub(r"^(#+) ", lambda m: "#" + m.group(1) + " ", text, flags=re.M)
    return text


def assemble() -> str:
    parts = [HEADER, "## Contents\n\n"]
    parts += [f"- [{c}](model/{c})\n" for c in CHAPTERS]
    parts.append("\n")
    for c in CHAPTERS:
        body = (HERE / "model" / c).read_text(encoding="utf-8").strip()
        parts.append(f"<!-- chapter: docs/model/{c} -->\n\n{_demote(body)}\n\n")
    return "".join(parts)


if __name__ == "__main__":
    text = assemble()
    target = HERE / "MODEL.md"
    if "--check" in sys.argv:
        sys.exit(0 if target.exists() and target.read_text(encoding="utf-8") == text else 1)
    target.write_text(text, encoding="utf-8")
    print(f"wrote {target} ({len(text.splitlines())} lines)")
