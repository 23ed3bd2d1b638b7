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

Modules:

- :mod:`~unsprung.road.spec`: road files, the TOML schema and its validation;
- :mod:`~unsprung.road.synth`: random surfaces with a prescribed PSD (spectral synthesis);
- :mod:`~unsprung.road.features`: corrugations, potholes and bumps;
- :mod:`~unsprung.road.crg`: OpenCRG import and export;
- :mod:`~unsprung.road.surface`: :class:`Road`, the height grid and what is read off it;
- :mod:`~unsprung.road.spectrum`: Welch PSD, the power-law fit, track coherence;
- :mod:`~unsprung.road.iri`: the International Roughness Index (ASTM E1926) and the ISO 8608
  class of a spectrum;
- :mod:`~unsprung.road.envelope`: the tyre envelope (grey-scale dilation);
- :mod:`~unsprung.road.mesh`: display meshes and file exports;
- :mod:`~unsprung.road.cache`: the content-addressed cache of grids and envelopes;
- :mod:`~unsprung.road.names`: the bundled roads and the file behind a name;
- :mod:`~unsprung.road.build`: building and caching roads (``load_road``);
- :mod:`~unsprung.road.variant`: a road file with changes (seed, scale, PSD reading).
"""

# The names are loaded from their modules on first use (PEP 562), so that importing one
# light module of the package (``road.mesh``'s formats, say) does not pull scipy in with it:
# the command line builds its parser from such constants and must answer at once.
# ``envelope`` is bound now, not on first use: it shares its name with its module, which
# importing the module would otherwise leave in its place (the module imports only numpy).
from unsprung.road.envelope import envelope  # noqa: E402

_SOURCES = {
    "EXPORT_FORMATS": "unsprung.road.mesh",
    "FIT_BAND_CPM": "unsprung.road.spectrum",
    "ISO8608_G0_M3": "unsprung.road.spec",
    "ISO8608_PHI0_CPM": "unsprung.road.spec",
    "Road": "unsprung.road.surface",
    "RoadInfo": "unsprung.road.names",
    "RoadSpec": "unsprung.road.spec",
    "Roughness": "unsprung.road.spec",
    "TRACK_WIDTH_M": "unsprung.road.surface",
    "build_road": "unsprung.road.build",
    "bundled_names": "unsprung.road.names",
    "fit_power_law": "unsprung.road.spectrum",
    "iso8608_class_bounds": "unsprung.road.spec",
    "list_roads": "unsprung.road.names",
    "load_road": "unsprung.road.build",
    "model_coherence": "unsprung.road.synth",
    "parse_spec": "unsprung.road.spec",
    "power_law_psd": "unsprung.road.synth",
    "read_crg": "unsprung.road.crg",
    "read_spec": "unsprung.road.spec",
    "resolve_road": "unsprung.road.names",
    "synthesise": "unsprung.road.synth",
    "track_psd": "unsprung.road.spectrum",
    "write_crg": "unsprung.road.crg",
}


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


def __getattr__(name: str):
    """Import a public name from its module when it is first asked for."""
    module = _SOURCES.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_SOURCES])
