"""Test roads: synthesised Gerotek-style and ISO 8608 surfaces, measured OpenCRG scans.

A road is named by a bundled name (``roads/NAME.toml``), a path to a TOML file or a path to
a ``.crg`` file, and loads as a :class:`Road`: a height grid ``z`` (ny, nx) over ``x`` (along
the road, from 0) and ``y`` (across, centred, left positive) with a flat lead-in, the scored
section and a flat run-out. Public API::

    road = load_road("gerotek_potholes")
    road.height(x, y)                 # bilinear, vectorised
    road.psd(y, band); road.fit_psd(y, band)   # Welch PSD, (A, n) of G = A·φ^-n
    road.envelope(radius, width=0.0)  # tyre envelope (grey-scale dilation)
    road.to_trimesh(); road.export(path, format)

PSD convention: one-sided displacement PSD in m³ (m² per cycle/m), φ in cycles/m.
"""

from unsprung.road.build import (
    RoadInfo,
    build_road,
    bundled_names,
    list_roads,
    load_road,
    resolve_road,
)
from unsprung.road.crg import read_crg, write_crg
from unsprung.road.envelope import envelope
from unsprung.road.mesh import EXPORT_FORMATS
from unsprung.road.spec import (
    ISO8608_G0_M3,
    ISO8608_PHI0_CPM,
    RoadSpec,
    Roughness,
    iso8608_class_bounds,
    parse_spec,
    read_spec,
)
from unsprung.road.spectrum import FIT_BAND_CPM, fit_power_law, track_psd
from unsprung.road.surface import TRACK_WIDTH_M, Road
from unsprung.road.synth import model_coherence, power_law_psd, synthesise

__all__ = [
    "EXPORT_FORMATS",
    "FIT_BAND_CPM",
    "ISO8608_G0_M3",
    "ISO8608_PHI0_CPM",
    "TRACK_WIDTH_M",
    "Road",
    "RoadInfo",
    "RoadSpec",
    "Roughness",
    "build_road",
    "bundled_names",
    "envelope",
    "fit_power_law",
    "iso8608_class_bounds",
    "list_roads",
    "load_road",
    "model_coherence",
    "parse_spec",
    "power_law_psd",
    "read_crg",
    "read_spec",
    "resolve_road",
    "synthesise",
    "track_psd",
    "write_crg",
]
