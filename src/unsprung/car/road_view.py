"""What the full car lets a previewing law know of the road ahead (a
:class:`unsprung.control.road_ahead.RoadView`).

The road is the effective one the tyre model meets: the wheel-centre surface of the run's
tyre (:func:`unsprung.car.plant.surface_grid`, the grid the ground patches are planned on)
less the wheel radius, read on each wheel's own track (its ``y`` now). The wheel positions
are the wheel-centre sensors' (``*_wheel_pos``), as the physics last left them.
"""

from __future__ import annotations

import numpy as np


class PlantRoadView:
    """The road ahead of the cars ``rows`` of a :class:`~unsprung.car.plant.FullCarPlant`."""

    def __init__(self, plant, rows: slice, car_grids):
        """``car_grids``: the wheel-centre surface (a SurfaceGrid) of each car of ``rows``."""
        self._plant, self._rows = plant, rows
        self.target_speed = plant.speed[rows].copy()
        self.wheelbase_m = float(plant.info.wheelbase)
        self._radius = float(plant.info.wheel_radius)
        grids: dict[int, tuple] = {}
        for local, grid in enumerate(car_grids):
            grids.setdefault(id(grid), (grid, []))[1].append(local)
        self._grids = [(grid, np.array(local)) for grid, local in grids.values()]
        self._i_x = plant._i_wheel_xy[:, 0]
        self._i_y = plant._i_wheel_xy[:, 1]

    def wheel_x(self) -> np.ndarray:
        """(n, 4) each wheel centre's x now, m."""
        return self._plant.sensordata[self._rows][:, self._i_x]

    def heights(self, x: np.ndarray) -> np.ndarray:
        """(n, 4) the effective road at ``x`` on each wheel's track (its y now), m."""
        y = self._plant.sensordata[self._rows][:, self._i_y]
        out = np.empty(np.shape(x))
        for grid, local in self._grids:
            out[local] = grid.sample(x[local], y[local])[0] - self._radius
        return out
