"""``unsprung roads``: list, inspect, export and plot test roads (thesis §2.7).

A ROAD is a bundled name (``unsprung roads list``), a path to a road TOML file, or a path to
an OpenCRG ``.crg`` file.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

# the package's names load on first use, so building the parser stays light (scipy is not
# imported until a road is)
from unsprung import road as road_api
from unsprung.errors import InputError
from unsprung.fileio import require_parent_dir, write_bytes
from unsprung.road.mesh import EXPORT_FORMATS, TRACKS_Y_M
from unsprung.road.spectrum import FIT_BAND_CPM
from unsprung.tables import format_table

ROAD_HELP = "bundled road name, or a path to a .toml or .crg file"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "roads",
        help="list, show, export and plot test roads",
        description="Test roads: synthesised Gerotek-style and ISO 8608 roads and measured "
        "OpenCRG surfaces. A ROAD is a bundled name, a .toml path or a .crg path.",
    )
    rsub = p.add_subparsers(dest="roads_command", metavar="ACTION", required=True)

    q = rsub.add_parser("list", help="bundled roads: names, scored lengths, descriptions")
    q.set_defaults(func=run_list)

    q = rsub.add_parser(
        "show",
        help="a road's grid, RMS, specified and fitted PSD (A, n), coherence, features",
        description="Describe a road. The fit is G = A·φ^-n to the Welch PSD of the centre "
        "line over the scored section, in the band.",
    )
    q.add_argument("road", metavar="ROAD", help=ROAD_HELP)
    q.add_argument("--json", action="store_true", help="print one JSON object")
    _band_argument(q)
    q.set_defaults(func=run_show)

    q = rsub.add_parser(
        "export",
        help="write a road as csv, npz, stl, obj, ply, glb or crg",
        description="Export a road. csv: x_m, z_left_m, z_center_m, z_right_m (tracks at "
        "y = +0.8, 0, −0.8 m); npz: arrays x, y, z of the whole grid; stl/obj/ply/glb: a "
        "decimated surface mesh; crg: OpenCRG (KRBI) of the whole grid.",
    )
    q.add_argument("road", metavar="ROAD", help=ROAD_HELP)
    q.add_argument(
        "--format", choices=EXPORT_FORMATS, default=None, help="default: the file suffix"
    )
    q.add_argument("-o", "--output", required=True, metavar="PATH", help="output file")
    q.add_argument(
        "--max-faces", type=int, default=400_000, help="mesh formats: face budget (default 4e5)"
    )
    q.set_defaults(func=run_export)

    q = rsub.add_parser(
        "plot",
        help="height map beside the track PSDs with fitted and specified lines (PNG)",
    )
    q.add_argument("road", metavar="ROAD", help=ROAD_HELP)
    q.add_argument("-o", "--output", required=True, metavar="FILE.png", help="output PNG")
    _band_argument(q)
    q.set_defaults(func=run_plot)


def _band_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--band",
        nargs=2,
        type=float,
        default=list(FIT_BAND_CPM),
        metavar=("LO", "HI"),
        help="fit band, cycles/m (default: 0.1 10)",
    )


def _band(args: argparse.Namespace) -> tuple[float, float]:
    lo, hi = args.band
    if not 0 < lo < hi:
        raise InputError(f"--band: expected 0 < LO < HI cycles/m, got {lo:g} {hi:g}")
    return lo, hi


def run_list(args: argparse.Namespace) -> int:
    roads = road_api.list_roads()
    width = max(len(r.name) for r in roads)
    print(f"{'road':<{width}}  {'scored':>8}  description")
    for r in roads:
        length = "from CRG" if r.length_m is None else f"{r.length_m:g} m"
        print(f"{r.name:<{width}}  {length:>8}  {r.description}")
    return 0


def _feature_line(f: dict, offset_m: float = 0.0) -> str:
    """A feature in one line; positions along the road from the scored section's start, and
    (``offset_m``: where that start is on the grid) as the x of ``roads plot``."""
    kind = f["type"]

    def at(*s_m) -> str:
        along = ", ".join(f"{s:g}" for s in s_m)
        grid = ", ".join(f"{s + offset_m:g}" for s in s_m)
        return f"{along} m from the scored start (x = {grid} m)"

    if kind == "corrugations":
        angles = f["angle_deg"]
        angle = f"{angles[0]:g}°" if len(angles) == 1 else "→".join(f"{a:g}" for a in angles) + "°"
        return (
            f"corrugations from {at(f['start_m'])} to {f['end_m']:g} m: {f['profile']}, height"
            f" {f['height_m'] * 1e3:g} mm, spacing {f['spacing_m']:g} m, angle {angle}"
        )
    if kind == "potholes":
        return (
            f"{len(f['x_m'])} potholes: depth {f['depth_m'] * 1e3:g} mm,"
            f" {f['length_m']:g} × {f['width_m']:g} m, edge {f['edge_m']:g} m, at"
            f" {at(*f['x_m'])}"
        )
    return (
        f"bump at {at(f['x_m'])}: {f['profile']}, height {f['height_m'] * 1e3:g} mm,"
        f" length {f['length_m']:g} m"
    )


def _model_msc(road) -> list[float | None]:
    from unsprung.road.surface import COHERENCE_BANDS_CPM, TRACK_WIDTH_M

    if road.n_spec is None:
        return [None] * (len(COHERENCE_BANDS_CPM) - 1)
    centres = np.sqrt(np.array(COHERENCE_BANDS_CPM[:-1]) * np.array(COHERENCE_BANDS_CPM[1:]))
    gamma = road_api.model_coherence(centres, TRACK_WIDTH_M, road.n_spec, road.width_m, road.dy)
    return [float(g * g) for g in gamma]


def run_show(args: argparse.Namespace) -> int:
    road = road_api.load_road(args.road)
    band = _band(args)
    s = road.summary(band)
    if args.json:
        keys = ("name", "length_m", "width_m", "dx_m", "dy_m", "rms_m", "A_spec", "n_spec",
                "A_fit", "n_fit", "band_cpm", "features")  # fmt: skip
        out = {k: s[k] for k in keys}
        out.update({k: v for k, v in s.items() if k not in out})
        print(json.dumps(out, allow_nan=False))
        return 0
    print(f"{road.name}: {road.description}")
    print(f"file: {road.source}")
    print(
        f"layout: flat lead-in 0–{road.lead_in_m:g} m, transition to {road.scored_start_m:g} m,"
        f" scored {road.scored_start_m:g}–{road.scored_end_m:g} m ({road.scored_length_m:g} m),"
        f" flat run-out to {road.length_m:g} m"
    )
    print(
        f"grid: {road.x.size} × {road.y.size} points, {road.dx:g} × {road.dy:g} m,"
        f" width {road.width_m:g} m (y {road.y[0]:g}…{road.y[-1]:g} m)"
    )
    rows = [
        ("rms_m", None, s["rms_m"], "centre line, scored section"),
        (
            "A_m3",
            s["A_spec"],
            s["A_fit"],
            f"G = A·φ^-n, φ in cycles/m, fit {band[0]:g}–{band[1]:g}",
        ),
        ("n", s["n_spec"], s["n_fit"], "road index"),
    ]
    rows.append(("iso8608", road.iso8608_class or None, s["iso8608_class_fit"],
                 "class: of G(φ0) at 0.1 cycles/m (the fit's, fitted)"))  # fmt: skip
    for side, sign in (("left", "+"), ("right", "−")):
        where = f"track y = {sign}{road_api.TRACK_WIDTH_M / 2:g} m"
        note = f"golden car, 80 km/h, 0.25 m average; {where}"
        rows.append((f"IRI_{side} (m/km)", None, s["iri_m_per_km"][side], note))
    print(format_table(["quantity", "specified", "fitted", "note"], rows))
    width = road_api.TRACK_WIDTH_M
    print(f"left/right coherence γ² at {width:g} m (y = ±{width / 2:g} m):")
    model = _model_msc(road)
    crows = [
        (f"{c['band_cpm'][0]:g}–{c['band_cpm'][1]:g}", c["msc"], m)
        for c, m in zip(s["coherence_1p6m"], model, strict=True)
    ]
    print(format_table(["band (cycles/m)", "Welch estimate", "synthesis model"], crows, ".2f"))
    print("  (Welch γ² of incoherent tracks reads ≈ 1/segments, not 0)")
    if road.features:
        print("features:")
        for f in road.features:
            print(f"  {_feature_line(f, road.scored_start_m)}")
    return 0


def run_export(args: argparse.Namespace) -> int:
    road = road_api.load_road(args.road)
    path = Path(args.output)
    fmt = args.format or path.suffix.lstrip(".").lower()
    if fmt not in EXPORT_FORMATS:
        raise InputError(
            f"{path}: cannot tell the format from the suffix; give --format"
            f" ({', '.join(EXPORT_FORMATS)})"
        )
    if args.max_faces < 2:
        raise InputError(f"--max-faces: must be ≥ 2, got {args.max_faces}")
    road.export(path, fmt, max_faces=args.max_faces)
    print(f"wrote {path} ({fmt})")
    return 0


def run_plot(args: argparse.Namespace) -> int:
    road = road_api.load_road(args.road)
    band = _band(args)
    path = Path(args.output)
    if path.suffix.lower() != ".png":
        raise InputError(f"{path}: roads plot writes PNG; name the file with a .png suffix")
    require_parent_dir(path)
    write_bytes(path, plot_png(road, band))
    print(f"wrote {path}")
    return 0


def plot_png(road, band: tuple[float, float]) -> bytes:
    """PNG bytes: the height map (like thesis Figs. 2.7–2.10) beside the track PSDs."""
    from matplotlib.figure import Figure

    from unsprung.study.report.style import png_bytes

    fig = Figure(figsize=(13, 4.2), layout="constrained")
    ax_map, ax_psd = fig.subplots(1, 2, width_ratios=[2.2, 1])
    step = max(1, road.x.size // 3000)
    z_mm = road.z[:, ::step] * 1e3
    image = ax_map.imshow(
        z_mm,
        origin="lower",
        aspect="auto",
        extent=(road.x[0], road.x[-1], road.y[0], road.y[-1]),
        cmap="viridis",
        interpolation="nearest",
    )
    for edge in (road.scored_start_m, road.scored_end_m):
        ax_map.axvline(edge, color="w", lw=0.8, ls="--")
    ax_map.set_xlabel("x along the road (m)")
    ax_map.set_ylabel("y (m, left +)")
    ax_map.set_title(f"{road.name}: height map (scored section between dashes)")
    fig.colorbar(image, ax=ax_map, label="height (mm)")

    shown = []
    for label, y in TRACKS_Y_M.items():
        phi, G = road.psd(y)
        keep = (phi >= band[0] / 2) & (phi <= min(2 * band[1], phi[-1]))
        where = f"y = {y:+g} m" if y else "y = 0"
        positive = keep & (G > 0)  # a flat road has none: nothing to draw on a log axis
        if positive.any():
            ax_psd.loglog(phi[positive], G[positive], lw=0.8, label=f"{label} track ({where})")
            shown.append(G[positive])
    line = np.geomspace(*band, 50)
    try:
        A_fit, n_fit = road.fit_psd(0.0, band)
        ax_psd.loglog(line, A_fit * line**-n_fit, "k--", lw=1.5,
                      label=f"fit A = {A_fit:.3g} m³, n = {n_fit:.2f}")  # fmt: skip
    except ValueError:
        pass
    if road.A_spec is not None:
        ax_psd.loglog(line, road.A_spec * line**-road.n_spec, "r:", lw=2,
                      label=f"spec A = {road.A_spec:.3g} m³, n = {road.n_spec:g}")  # fmt: skip
    ax_psd.axvspan(*band, color="0.9", zorder=0)
    values = np.concatenate(shown) if shown else np.array([])
    if values.size:
        ax_psd.set_ylim(max(values.min(), values.max() * 1e-9) / 3, values.max() * 3)
    else:
        ax_psd.set_xscale("log")
        ax_psd.text(0.5, 0.5, "flat: the PSD is zero", ha="center", transform=ax_psd.transAxes)
    ax_psd.set_xlabel("spatial frequency φ (cycles/m)")
    ax_psd.set_ylabel("one-sided PSD G (m³)")
    ax_psd.set_title("track PSDs (Welch), scored section")
    if ax_psd.get_legend_handles_labels()[0]:
        ax_psd.legend(fontsize=7, loc="lower left")
    return png_bytes(fig, 110)
