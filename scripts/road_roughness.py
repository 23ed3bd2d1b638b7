"""The bundled roads' roughness as road engineers state it: IRI per wheel track, ISO 8608 class.

    python scripts/road_roughness.py [--write docs/roads.md]

Prints a Markdown table: each bundled road's IRI (ASTM E1926 golden car at 80 km/h over the
0.25 m-averaged profile of the scored section) on the wheel tracks at y = ±0.8 m, its ISO
8608 class as specified and as fitted (G at 0.1 cycles/m of the power-law fit over 0.1–10
cycles/m), and the fit. With ``--write`` the table replaces the block between
``<!-- roughness-table -->`` markers of that page (atomically).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from unsprung.fileio import write_marked_block
from unsprung.road import load_road
from unsprung.road.names import bundled_names


def table() -> str:
    lines = [
        "| road | IRI left (m/km) | IRI right (m/km) | ISO 8608 class (specified / fitted) |"
        " fit A (m³), n |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name in bundled_names():
        s = load_road(name).summary()
        iri = s["iri_m_per_km"]
        fit = f"{s['A_fit']:.3g}, {s['n_fit']:.2f}" if s["A_fit"] else "—"
        classes = f"{s['iso8608_class'] or '—'} / {s['iso8608_class_fit'] or '—'}"
        lines.append(f"| `{name}` | {iri['left']:.2f} | {iri['right']:.2f} | {classes} | {fit} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", type=Path, metavar="PAGE", help="put the table into PAGE")
    args = ap.parse_args(argv)
    text = table()
    print(text)
    if args.write:
        write_marked_block(args.write, "roughness-table", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
