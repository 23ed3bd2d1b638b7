"""The 3-D scene of a recording: the road mesh, the car's shapes and their poses over time.

Shapes are logged once (static) under moving entities whose transforms are sent as
columns. The body and wheel shapes come from the display geoms of ``models/iwm_car.xml``
(``body_shell``, ``*_wheel_visual``), so the picture follows the model file; the wheel
radius is the run's own (:attr:`CarInfo.wheel_radius`).

Wheel pose: the wheel centre sits at the body-frame point ``(corner_x, corner_y, R − h)``
(``h`` the CoG height at design ride height, so the hub is ``h − R`` below the CoG, as in
the MJCF) carried by the body pose, with its world height replaced by the traced
``wheel_z`` — the suspension and tyre strokes are what moves it off the body point. Its
orientation is the body's, turned by the steer angle about the body z axis (front) and by
the spin angle about the wheel axle (body y).
"""

from __future__ import annotations

import mujoco
import numpy as np
import rerun as rr
from scipy.spatial.transform import Rotation

from unsprung.car.vehicle import CORNERS, FRONT
from unsprung.record.columns import sim_time
from unsprung.resources import models_dir

#: Rate of the 3-D transforms, Hz: 50 Hz is smooth to the eye (a film's 24–60 frames per
#: second) and 20× fewer rows than the 1 kHz trace (a 60 s run's poses are then 3 000 rows
#: per entity, not 60 000).
POSE_RATE_HZ = 50.0
#: Road colour ramp from the lowest to the highest point (sRGB, 0–255).
ROAD_LOW_RGB = np.array([70.0, 70.0, 78.0])
ROAD_HIGH_RGB = np.array([205.0, 195.0, 160.0])
TYRE_RGBA = (30, 30, 30, 255)
SPOKE_RGBA = (220, 220, 220, 255)
#: Half-thickness of the white bar across each wheel that makes its spin visible, m.
SPOKE_HALF_THICKNESS_M = 0.03
#: Cylinders3D are built along their local z; this turns z onto the wheel axle (y).
Z_TO_Y_XYZW = (-np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5))


def pose_rows(t: np.ndarray, dt: float, rate_hz: float = POSE_RATE_HZ) -> np.ndarray:
    """Indices of the trace rows kept for the 3-D transforms: every k-th, k = 1/(rate·dt)."""
    step = max(1, int(round(1.0 / (rate_hz * dt))))
    return np.arange(0, t.size, step)


def _rgba(rgba01) -> tuple[int, int, int, int]:
    return tuple(int(round(255 * c)) for c in rgba01)


def log_road(rec: rr.RecordingStream, road, max_faces: int) -> int:
    """Log ``road`` as a static, decimated, height-coloured mesh at ``world/road``.

    Returns
    -------
    int
        Number of triangles logged.
    """
    vertices, faces, normals = road.display_mesh(max_faces)
    z = vertices[:, 2].astype(float)
    span = float(np.ptp(z))
    # colour by height so 25 mm corrugations show on a road 150 m long (shading alone does not)
    u = (z - z.min()) / span if span > 0 else np.zeros_like(z)
    rgb = ROAD_LOW_RGB + u[:, None] * (ROAD_HIGH_RGB - ROAD_LOW_RGB)
    colors = np.column_stack([rgb, np.full(z.size, 255.0)]).astype(np.uint8)
    rec.log(
        "world/road",
        rr.Mesh3D(
            vertex_positions=vertices,
            triangle_indices=faces,
            vertex_normals=normals,
            vertex_colors=colors,
        ),
        static=True,
    )
    return int(len(faces))


def _display_geoms() -> tuple[mujoco.MjsGeom, mujoco.MjsGeom]:
    spec = mujoco.MjSpec.from_file(str(models_dir() / "iwm_car.xml"))
    return spec.geom("body_shell"), spec.geom("fl_wheel_visual")


def log_car_shapes(rec: rr.RecordingStream, wheel_radius: float) -> None:
    """Log the body box under ``world/car`` and a tyre and spoke under each ``world/wheels/c``.

    Parameters
    ----------
    wheel_radius : float
        Tyre radius R, m.
    """
    shell, wheel = _display_geoms()
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(
        "world/car/shell",
        rr.Boxes3D(
            centers=[shell.pos],
            half_sizes=[shell.size],
            colors=[_rgba(shell.rgba)],
            fill_mode="solid",
        ),
        static=True,
    )
    half_width = float(wheel.size[1])
    for c in CORNERS:
        rec.log(
            f"world/wheels/{c}/tyre",
            rr.Cylinders3D(
                lengths=[2 * half_width],
                radii=[wheel_radius],
                quaternions=[Z_TO_Y_XYZW],
                colors=[TYRE_RGBA],
                fill_mode="solid",
            ),
            static=True,
        )
        # a bar across the wheel face, proud of the tyre's sides, shows it turning
        spoke = (0.95 * wheel_radius, 1.02 * half_width, SPOKE_HALF_THICKNESS_M)
        rec.log(
            f"world/wheels/{c}/spoke",
            rr.Boxes3D(half_sizes=[spoke], colors=[SPOKE_RGBA], fill_mode="solid"),
            static=True,
        )


def body_rotation(quat_wxyz: np.ndarray) -> Rotation:
    """The body orientations of quaternions ``(n, 4)`` in MuJoCo's w-x-y-z order."""
    # reordered by hand: scipy's ``scalar_first`` needs scipy 1.14, the project allows 1.11
    return Rotation.from_quat(np.asarray(quat_wxyz, dtype=float)[:, [1, 2, 3, 0]])


def wheel_poses(run, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World wheel-centre positions and orientations at trace ``rows``.

    Returns
    -------
    centres : ndarray, shape (m, 4, 3)
        Wheel centres, m, corners ``fl, fr, rl, rr``.
    quats : ndarray, shape (m, 4, 4)
        Wheel orientations as x-y-z-w quaternions (rerun's order).
    """
    tr, info = run.trace, run.info
    body = body_rotation(tr.quat[rows])
    hub_z = info.wheel_radius - info.cog_height  # hub below the CoG at design ride height
    centres = np.empty((rows.size, 4, 3))
    quats = np.empty((rows.size, 4, 4))
    for i, c in enumerate(CORNERS):
        point = np.array([info.corner_x[i], info.corner_y[i], hub_z])
        centres[:, i] = tr.pos[rows] + body.apply(point)
        centres[:, i, 2] = tr.wheel_z[rows, i]
        steer = tr.steer[rows, FRONT.index(c)] if c in FRONT else np.zeros(rows.size)
        turn = Rotation.from_rotvec(steer[:, None] * [0.0, 0.0, 1.0])
        spin = Rotation.from_rotvec(tr.wheel_angle[rows, i, None] * [0.0, 1.0, 0.0])
        quats[:, i] = (body * turn * spin).as_quat()
    return centres, quats


#: The entity the 3-D view is anchored to: it moves along the road with the car.
FOLLOW = "world/follow"


def log_car_motion(rec: rr.RecordingStream, run, rows: np.ndarray) -> None:
    """Send the body and wheel transforms at trace ``rows`` as columns."""
    tr = run.trace
    time = [sim_time(tr.t[rows])]
    body_xyzw = body_rotation(tr.quat[rows]).as_quat()
    rec.send_columns(
        "world/car",
        indexes=time,
        columns=rr.Transform3D.columns(translation=tr.pos[rows], quaternion=body_xyzw),
    )
    # the camera's frame: the car's position on the road, without its pitch, roll, yaw or
    # heave, so the 3-D view rides along and shows the body's motion against the road
    follow = np.column_stack([tr.pos[rows, 0], tr.pos[rows, 1], np.zeros(rows.size)])
    rec.send_columns(FOLLOW, indexes=time, columns=rr.Transform3D.columns(translation=follow))
    centres, quats = wheel_poses(run, rows)
    for i, c in enumerate(CORNERS):
        rec.send_columns(
            f"world/wheels/{c}",
            indexes=time,
            columns=rr.Transform3D.columns(translation=centres[:, i], quaternion=quats[:, i]),
        )
