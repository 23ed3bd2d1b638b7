"""Where the bundled models, roads and example data live, installed or in a checkout.

``models/`` and ``roads/`` sit at the top of the repository and are installed as the data
packages ``unsprung.models`` and ``unsprung.roads``; this module is the one place that
knows that.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def _package_dir(package: str) -> Path:
    return Path(str(resources.files(package)))


def models_dir() -> Path:
    """Directory of the bundled MJCF models."""
    return _package_dir("unsprung.models")


def roads_dir() -> Path:
    """Directory of the bundled road TOML files."""
    return _package_dir("unsprung.roads")


def data_dir() -> Path:
    """Directory of bundled example data."""
    return _package_dir("unsprung.data")


def example_record() -> Path:
    """The bundled example vertical-acceleration record (CSV)."""
    return data_dir() / "example_ride.csv"
