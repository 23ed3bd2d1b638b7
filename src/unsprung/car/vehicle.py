"""The full IWM car: load ``models/iwm_car.xml``, make its variants, attach a road, read it back.

The MJCF file is the one source of truth for the car's parameters. This module

- makes the conventional variant (56 kg unsprung per corner, same total mass and CoG) by
  editing hub and body masses through ``MjSpec``;
- recomputes the derived numbers of the file — sprung CoG, axle positions, static loads
  and every ``springref`` — from the masses, stiffnesses and geometry it reads from the
  spec, so static equilibrium is ``qpos = 0`` for any sweep (a test checks that the
  literals in the file agree with these for the IWM car);
- puts the car on a road (:func:`attach_road`): by default each wheel's probe sphere rides
  on a ground patch that the simulation keeps tangent to the wheel-centre surface of its
  tyre (:mod:`unsprung.car.tyre`), with the raw road as a visual heightfield; the
  alternatives are a probe on a MuJoCo heightfield of ``envelope(R − r_p) + R − r_p``
  (exact too for the sphere, since dilation by B_R is dilation by B_{R−r_p} followed by
  B_{r_p}, but MuJoCo's sphere–prism collision brakes the car at road speed) and the
  full-radius reference wheel on the raw road;
- reads the car back from the compiled model (:class:`CarInfo`) and gives each corner's
  equivalent quarter car (for the SH/UNS crossovers).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from unsprung.car import kernels
from unsprung.errors import InputError
from unsprung.linear.quarter_car import QuarterCar
from unsprung.resources import models_dir

CORNERS = ("fl", "fr", "rl", "rr")
FRONT = ("fl", "fr")
VEHICLES = {"iwm": 70.0, "conventional": 56.0}
#: Active damping c_a of the controllers (thesis Table 3.2), N·s/m.
C_A = 800.0


#: A tread within this of where it hangs counts as in the air (its load is under 3 mN).
HANG_TOLERANCE_M = 1e-8


@dataclass(frozen=True)
class CarInfo:
    """The car as compiled: everything Python needs, read back from the model.

    Per-corner arrays are ordered ``fl, fr, rl, rr``. Units SI.
    """

    vehicle: str
    total_mass: float
    sprung_mass: float
    m_u: np.ndarray  # above the tyre spring, kg
    m_below: np.ndarray  # below the tyre spring (tread + wheel), kg
    k_s: np.ndarray
    c_s: np.ndarray
    k_t: np.ndarray
    c_t: np.ndarray
    corner_x: np.ndarray  # corner positions in the body frame, m
    corner_y: np.ndarray
    f_z0: np.ndarray  # static tyre load, N
    wheel_radius: float
    probe_radius: float
    cog_height: float  # sprung CoG above the road at design ride height, m
    gravity: float
    f_c_max: np.ndarray  # suspension actuator limit per corner, N
    bump_stop_m: np.ndarray  # hub travel (up) where the bump stop engages, m
    rebound_stop_m: np.ndarray  # hub travel where the rebound stop engages (negative), m
    wheel_spin_inertia: np.ndarray  # the real wheel's spin inertia about its axle, kg·m²
    rim_q: np.ndarray  # tyre joint position where the rim starts to bottom, m
    rim_stiffness: np.ndarray  # (4, 3) a, b, c of the rim's spring a·x + b·x² + c·x³ past it

    @property
    def wheelbase(self) -> float:
        return float(self.corner_x[0] - self.corner_x[2])

    @property
    def front_axle_x(self) -> float:
        """Front axle ahead of the sprung CoG, m."""
        return float(self.corner_x[0])

    @property
    def rear_axle_x(self) -> float:
        """Rear axle behind the sprung CoG (negative), m."""
        return float(self.corner_x[2])

    def tyre_load(self, tyre_q, tyre_qd) -> np.ndarray:
        """Tyre load F_z per corner (N) from the tyre joints' position (m) and rate (m/s).

        The spring and damper force plus the weight of the 1 kg below the spring (the static
        load at q = 0), plus the rim's push past where it starts to bottom, never negative:
        the ground cannot pull. A wheel in the air hangs its tread at the spring's extension
        under that weight, where the load is exactly zero. ``tyre_q`` is (..., 4), the
        corners last; ``tyre_qd`` broadcasts to it. Computed by the plant's per-step kernel
        (:func:`unsprung.car.kernels.tyre_load_at`), so the traces, the checks and the
        traction control share one formula.
        """
        q = np.asarray(tyre_q, dtype=float)
        rows = np.ascontiguousarray(q.reshape(-1, 4))
        rates = np.ascontiguousarray(
            np.broadcast_to(np.asarray(tyre_qd, dtype=float), q.shape).reshape(-1, 4)
        )
        out = np.empty(rows.shape)
        kernels.tyre_loads(rows, rates, self.tyre_constants, out)
        return out.reshape(q.shape)

    @functools.cached_property
    def tyre_constants(self) -> np.ndarray:
        """What :func:`unsprung.car.kernels.tyre_load_at` reads, (4, 8) per corner: f_z0,
        k_t, c_t, the rim's onset position, its spring's a, b, c, and the position at or
        below which the tread hangs (:attr:`tyre_hang_q` plus :data:`HANG_TOLERANCE_M`: a
        hanging tread's f_z0 + k_t·q rounds to ±1e-13 N, and a recorded q, single
        precision, 2e-9 m, to a few mN)."""
        return np.column_stack(
            (self.f_z0, self.k_t, self.c_t, self.rim_q, self.rim_stiffness,
             self.tyre_hang_q + HANG_TOLERANCE_M)
        ).astype(float)  # fmt: skip

    def tyre_deflection(self, tyre_q: np.ndarray) -> np.ndarray:
        """The tyre's deflection from its free radius (m), 0 in the air."""
        return np.maximum(tyre_q - self.tyre_hang_q, 0.0)

    @property
    def tyre_hang_q(self) -> np.ndarray:
        """Tyre joint position of a wheel in the air (m): the tread hangs on the spring."""
        return -self.f_z0 / self.k_t

    def quarter_cars(self, c_a: float = C_A) -> list[QuarterCar]:
        """Each corner's equivalent quarter car: its static sprung load as m_s."""
        m_s = (self.f_z0 - (self.m_u + self.m_below) * self.gravity) / self.gravity
        return [
            QuarterCar(
                m_s=float(m_s[i]),
                m_u=float(self.m_u[i]),
                k_s=float(self.k_s[i]),
                c_s=float(self.c_s[i]),
                k_t=float(self.k_t[i]),
                c_t=float(self.c_t[i]),
                c_a=c_a,
            )
            for i in range(4)
        ]


def corner_joint_index(model: mujoco.MjModel, kind: str, attr: str) -> np.ndarray:
    """``attr`` (``qposadr`` or ``dofadr``) of the joint ``{c}_{kind}`` of each corner."""
    return np.array([getattr(model.joint(f"{c}_{kind}"), attr)[0] for c in CORNERS], np.intp)


#: Named elements a car model must have (``{c}`` for each corner), by MjSpec kind.
REQUIRED = {
    "body": ("chassis", "{c}_hub", "{c}_tread", "{c}_wheel", "{c}_patch"),
    "joint": ("{c}_susp", "{c}_tyre", "{c}_spin", "fl_steer", "fr_steer"),
    "tendon": ("{c}_bump_stop", "{c}_rebound_stop"),
    "geom": ("{c}_probe", "{c}_wheel_visual", "{c}_patch"),
    "site": ("{c}_body_site", "{c}_hub_site", "cog"),
    "actuator": ("{c}_damper_act", "{c}_motor", "fl_steer_act", "fr_steer_act"),
    "sensor": (
        "{c}_body_vel",
        "{c}_hub_vel",
        "{c}_body_acc",
        "{c}_hub_acc",
        "{c}_wheel_pos",
        "body_acc",
    ),
    "pair": ("{c}_contact",),
}


def _check_vehicle(vehicle: str) -> float | None:
    """The unsprung mass per corner of a named variant; None for a model file of one's own."""
    if vehicle in VEHICLES:
        return VEHICLES[vehicle]
    if isinstance(vehicle, str) and vehicle.endswith(".xml"):
        return None
    raise InputError(
        f"unknown vehicle {vehicle!r}; choose one of: {', '.join(VEHICLES)}, or an MJCF file"
        " (.xml) built like models/iwm_car.xml"
    )


def vehicle_label(vehicle: str) -> str:
    """The name a vehicle goes by in tables: the variant, or the model file's stem."""
    return vehicle if vehicle in VEHICLES else Path(vehicle).stem


def load_model_spec(path: Path) -> mujoco.MjSpec:
    """Parse a car MJCF file and check it has every element the simulator drives.

    Raises
    ------
    InputError
        A missing or unreadable file, an MJCF error (with MuJoCo's message and line), or
        a missing named element.
    """
    if not path.is_file():
        raise InputError(f"{path}: no such model file")
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except ValueError as exc:
        first = " ".join(str(exc).split())
        raise InputError(f"{path}: not a valid MJCF model: {first}") from None
    for kind, names in REQUIRED.items():
        find = getattr(spec, kind)
        for pattern in names:
            for c in CORNERS if "{c}" in pattern else ("",):
                name = pattern.format(c=c)
                if find(name) is None:
                    raise InputError(
                        f"{path}: missing {kind} {name!r} (a car model names its parts like"
                        " models/iwm_car.xml)"
                    )
    return spec


def _below_mass(spec: mujoco.MjSpec, c: str) -> float:
    return spec.body(f"{c}_tread").mass + spec.body(f"{c}_wheel").mass


#: Vehicle parameters a study may change (:func:`car_spec`), each for all four corners or,
#: with ``_front`` / ``_rear``, for one axle: (unit, lowest, highest).
VEHICLE_PARAMS = {
    "m_u": ("kg", 20.0, 300.0),  # unsprung mass per corner: hub + wheel + tread
    "k_s": ("N/m", 1.0e3, 1.0e6),
    "c_s": ("N·s/m", 0.0, 1.0e5),
    "k_t": ("N/m", 1.0e4, 5.0e6),
    "c_t": ("N·s/m", 0.0, 1.0e4),
}


def check_vehicle_params(params: dict) -> dict[str, tuple[float, float]]:
    """Validate ``{name: value}`` (names of :data:`VEHICLE_PARAMS`, optionally ``_front`` or
    ``_rear``) and return ``{name: (front value, rear value)}`` with ``None`` where unchanged.

    Raises
    ------
    InputError
        An unknown name or a value out of range.
    """
    out: dict[str, list] = {}
    for key, value in params.items():
        axle = "front" if key.endswith("_front") else "rear" if key.endswith("_rear") else ""
        base = key[: -len(axle) - 1] if axle else key
        if base not in VEHICLE_PARAMS:
            names = ", ".join(VEHICLE_PARAMS)
            raise InputError(f"unknown vehicle parameter {key!r}; known: {names} (+ _front, _rear)")
        unit, low, high = VEHICLE_PARAMS[base]
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        if not ok or not low <= value <= high:
            raise InputError(
                f"vehicle parameter {key}: must be in [{low:g}, {high:g}] {unit}, got {value!r}"
            )
        pair = out.setdefault(base, [None, None])
        for i in (0, 1) if not axle else ((0,) if axle == "front" else (1,)):
            pair[i] = float(value)
    return {k: tuple(v) for k, v in out.items()}


def car_spec(vehicle: str = "iwm", params: dict | None = None) -> mujoco.MjSpec:
    """The car's ``MjSpec``, derived numbers set.

    ``vehicle`` is "iwm", "conventional" (the bundled model with 70 or 56 kg unsprung per
    corner), or the path of an MJCF file of one's own built like ``models/iwm_car.xml``
    (its masses are kept; its springrefs and axle positions are derived the same way).
    ``params`` changes :data:`VEHICLE_PARAMS` (see :func:`check_vehicle_params`); an
    unsprung mass moves mass to or from the body, so the total mass and CoG stay, as for
    the conventional variant.
    """
    unsprung = _check_vehicle(vehicle)
    changes = check_vehicle_params(params or {})
    path = models_dir() / "iwm_car.xml" if unsprung is not None else Path(vehicle)
    spec = load_model_spec(path)
    body = spec.body("chassis")
    total = body.mass + sum(spec.body(f"{c}_hub").mass + _below_mass(spec, c) for c in CORNERS)
    # the total CoG's distance behind the front axle, from the file's masses and positions
    x_f, x_r = spec.body("fl_hub").pos[0], spec.body("rl_hub").pos[0]
    m_corner = {c: spec.body(f"{c}_hub").mass + _below_mass(spec, c) for c in CORNERS}
    x_cog = sum(m_corner[c] * spec.body(f"{c}_hub").pos[0] for c in CORNERS) / total
    a_total = x_f - x_cog  # body origin is the sprung CoG, so this includes it (at x = 0)
    wheelbase = x_f - x_r
    if unsprung is not None:
        m_corner = dict.fromkeys(CORNERS, unsprung)
    for c in CORNERS:
        axle = 0 if c in FRONT else 1
        if "m_u" in changes and changes["m_u"][axle] is not None:
            m_corner[c] = changes["m_u"][axle]
        if m_corner[c] <= _below_mass(spec, c):
            raise InputError(
                f"vehicle parameter m_u: {m_corner[c]:g} kg at {c} is not more than the wheel"
                f" and tread below the tyre spring ({_below_mass(spec, c):g} kg)"
            )
        spec.body(f"{c}_hub").mass = m_corner[c] - _below_mass(spec, c)
        for name, joint in (("k_s", "susp"), ("k_t", "tyre")):
            if name in changes and changes[name][axle] is not None:
                spec.joint(f"{c}_{joint}").stiffness[0] = changes[name][axle]
        for name, joint in (("c_s", "susp"), ("c_t", "tyre")):
            if name in changes and changes[name][axle] is not None:
                spec.joint(f"{c}_{joint}").damping[0] = changes[name][axle]
    body.mass = total - sum(m_corner.values())
    set_derived(spec, total, a_total, wheelbase)
    return spec


def set_derived(spec: mujoco.MjSpec, total: float, a_total: float, wheelbase: float) -> None:
    """Place the axles about the sprung CoG and set every springref for ``qpos = 0`` at rest.

    Parameters
    ----------
    total : float
        Total mass, kg.
    a_total : float
        Distance of the total CoG behind the front axle, m.
    wheelbase : float
        m.
    """
    g = -spec.option.gravity[2]
    m_s = spec.body("chassis").mass
    m_corner = {c: spec.body(f"{c}_hub").mass + _below_mass(spec, c) for c in CORNERS}
    m_u_axle = m_corner["fl"] + m_corner["fr"], m_corner["rl"] + m_corner["rr"]
    # sprung CoG behind the front axle: total·a = m_s·a_s + m_rear_unsprung·L
    a_s = (total * a_total - m_u_axle[1] * wheelbase) / m_s
    b_total = wheelbase - a_total
    for c in CORNERS:
        front = c in FRONT
        x = a_s if front else -(wheelbase - a_s)
        hub = spec.body(f"{c}_hub")
        hub.pos[0] = x
        spec.site(f"{c}_body_site").pos[0] = x
        f_z0 = total * g * (b_total if front else a_total) / wheelbase / 2
        sprung_load = f_z0 - m_corner[c] * g
        susp, tyre = spec.joint(f"{c}_susp"), spec.joint(f"{c}_tyre")
        susp.springref = -sprung_load / susp.stiffness[0]
        tyre.springref = -(f_z0 - _below_mass(spec, c) * g) / tyre.stiffness[0]
        # the rim bottoms at a deflection of the free tyre, which hangs at q = −F_z0/k_t
        rim = spec.tendon(f"{c}_rim")
        rim.springlength[1] = spec.numeric("rim_deflection_m").data[0] - f_z0 / tyre.stiffness[0]


CONTACTS = ("tangent", "hfield-probe", "full-radius")


def _add_hfield(spec: mujoco.MjSpec, name: str, road, surface: np.ndarray, collide: bool) -> None:
    """Add ``surface`` (ny, nx heights over the road's grid) as a heightfield geom."""
    z_min, z_max = float(surface.min()), float(surface.max())
    span = max(z_max - z_min, 1e-6)
    ny, nx = surface.shape
    hfield = spec.add_hfield()
    hfield.name = name
    hfield.nrow, hfield.ncol = ny, nx
    hfield.size = [0.5 * (road.x[-1] - road.x[0]), 0.5 * (road.y[-1] - road.y[0]), span, 0.5]
    hfield.userdata = ((surface - z_min) / span).astype(np.float32).ravel().tolist()
    geom = spec.worldbody.add_geom()
    geom.name = name
    geom.type = mujoco.mjtGeom.mjGEOM_HFIELD
    geom.hfieldname = name
    geom.pos = [0.5 * (road.x[0] + road.x[-1]), 0.5 * (road.y[0] + road.y[-1]), z_min]
    geom.contype, geom.conaffinity, geom.group = 0, int(collide), 0
    geom.rgba = [0.45, 0.45, 0.45, 1.0]


def attach_road(spec: mujoco.MjSpec, road, contact: str = "tangent", visual: bool = True) -> None:
    """Put the car on ``road``.

    Parameters
    ----------
    contact : {"tangent", "hfield-probe", "full-radius"}
        ``tangent`` (default): the probes keep their ground patches, which the simulation
        moves along the wheel-centre surface ``envelope(R) + R``; the raw road is a visual
        heightfield. ``hfield-probe``: the probes collide with a MuJoCo heightfield of
        ``envelope(R − r_p) + R − r_p`` (the first design, kept to measure it).
        ``full-radius``: the reference — wheels are spheres of radius R (real spin inertia,
        gear 1) on the raw road heightfield, at full collision cost.
    visual : bool
        Add the raw road as a visual heightfield in the ``tangent`` mode.
    """
    if contact not in CONTACTS:
        raise InputError(f"unknown contact {contact!r}; choose one of: {', '.join(CONTACTS)}")
    radius = spec.geom("fl_wheel_visual").size[0]
    probe = spec.geom("fl_probe").size[0]
    if contact == "tangent":
        if visual:
            _add_hfield(spec, "road", road, road.z, collide=False)
        return
    for c in CORNERS:
        spec.delete(spec.pair(f"{c}_contact"))
        spec.delete(spec.body(f"{c}_patch"))
        spec.geom(f"{c}_probe").contype = 1
    if contact == "hfield-probe":
        lift = radius - probe
        _add_hfield(spec, "road", road, road.envelope(lift) + lift, collide=True)
        return
    spin = spec.body("fl_wheel").inertia[1] * (radius / probe) ** 2  # the real 1.3 kg·m²
    for c in CORNERS:
        spec.geom(f"{c}_probe").size[0] = radius
        # a real wheel: spin inertia 1.3 kg·m², about half of it about the other two axes
        spec.body(f"{c}_wheel").inertia = [0.55 * spin, spin, 0.55 * spin]
        spec.actuator(f"{c}_motor").gear[0] = 1.0
    _add_hfield(spec, "road", road, road.z, collide=True)


def car_info(model: mujoco.MjModel, vehicle: str = "iwm") -> CarInfo:
    """Read the car back from a compiled model."""
    g = -float(model.opt.gravity[2])

    def per_corner(fn):
        return np.array([fn(c) for c in CORNERS], dtype=float)

    def stiffness(name):
        return per_corner(lambda c: model.joint(f"{c}_{name}").stiffness[0])

    def damping(name):
        return per_corner(lambda c: model.dof_damping[model.joint(f"{c}_{name}").dofadr[0]])

    m_below = per_corner(
        lambda c: model.body(f"{c}_tread").mass[0] + model.body(f"{c}_wheel").mass[0]
    )
    k_t = stiffness("tyre")
    tyre_ref = per_corner(lambda c: model.qpos_spring[model.joint(f"{c}_tyre").qposadr[0]])
    chassis = model.body("chassis")
    hub_z = model.body("fl_hub").pos[2]
    radius = float(model.geom("fl_wheel_visual").size[0])
    probe = model.geom("fl_probe").size[0]
    return CarInfo(
        vehicle=vehicle,
        total_mass=float(model.body_subtreemass[chassis.id]),
        sprung_mass=float(chassis.mass[0]),
        m_u=per_corner(lambda c: model.body(f"{c}_hub").mass[0]),
        m_below=m_below,
        k_s=stiffness("susp"),
        c_s=damping("susp"),
        k_t=k_t,
        c_t=damping("tyre"),
        corner_x=per_corner(lambda c: model.body(f"{c}_hub").pos[0]),
        corner_y=per_corner(lambda c: model.body(f"{c}_hub").pos[1]),
        f_z0=-k_t * tyre_ref + m_below * g,
        wheel_radius=radius,
        probe_radius=float(probe),
        cog_height=float(radius - hub_z),
        gravity=g,
        f_c_max=per_corner(lambda c: model.actuator(f"{c}_damper_act").ctrlrange[1]),
        # the stops are springs outside a dead band of the hub's travel (models/iwm_car.xml)
        bump_stop_m=per_corner(
            lambda c: model.tendon_lengthspring[model.tendon(f"{c}_bump_stop").id, 1]
        ),
        rebound_stop_m=per_corner(
            lambda c: model.tendon_lengthspring[model.tendon(f"{c}_rebound_stop").id, 0]
        ),
        # the probe wheel spins at v/r_p with its inertia scaled by (r_p/R)² (models/iwm_car.xml)
        wheel_spin_inertia=per_corner(
            lambda c: model.body(f"{c}_wheel").inertia[1] * (radius / probe) ** 2
        ),
        rim_q=per_corner(lambda c: model.tendon_lengthspring[model.tendon(f"{c}_rim").id, 1]),
        # MuJoCo keeps a polynomial spring's a in tendon_stiffness, b and c beside it
        rim_stiffness=np.array(
            [
                [model.tendon_stiffness[t], *model.tendon_stiffnesspoly[t]]
                for t in (model.tendon(f"{c}_rim").id for c in CORNERS)
            ]
        ),
    )


def build_car(
    road=None,
    vehicle: str = "iwm",
    timestep: float | None = None,
    contact: str = "tangent",
    visual: bool = False,
    params: dict | None = None,
):
    """Compile the car (on ``road`` if given) and read it back: ``(model, CarInfo)``.

    ``visual`` adds the raw road as a visual heightfield (for a viewer; simulations and
    recordings do without it); ``params`` changes vehicle parameters (:func:`car_spec`).
    """
    spec = car_spec(vehicle, params)
    if timestep is not None:
        spec.option.timestep = timestep
    if road is not None:
        attach_road(spec, road, contact, visual)
    model = spec.compile()
    return model, car_info(model, vehicle)
