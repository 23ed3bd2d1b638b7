"""The columns of a run's row: KPIs, per-corner values and run checks (``kpis.csv``, sweeps)."""

from __future__ import annotations

from unsprung.car.vehicle import CORNERS

KPI_KEYS = ("a_peak", "vdv_v", "vdv_ms", "msdv", "aw_v", "sigma_fz", "e_c")
CORNER_KEYS = tuple(f"{q}_{c}" for q in ("sigma_fz", "e_c", "liftoff") for c in CORNERS)
RUN_KEYS = (
    "speed_mean_kmh",
    "speed_max_error_kmh",
    "speed_max_error_1s_kmh",
    "lateral_max_m",
    "saturation",
    "stop_hits",
    "overtravel_max_m",
    "sh_share",
    "uns_share",
    "sim_time_s",
    "wall_time_s",
)
#: Every value of a run's row beyond its names: KPIs, per-corner values, run checks.
ROW_KEYS = (*KPI_KEYS, *CORNER_KEYS, *RUN_KEYS)
CSV_COLUMNS = (
    "road",
    "seed",
    "speed_kmh",
    "controller",
    "vehicle",
    "status",
    "error",
    *KPI_KEYS,
    *CORNER_KEYS,
    *RUN_KEYS,
)
