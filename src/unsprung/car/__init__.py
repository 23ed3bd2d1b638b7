"""The full car: the MuJoCo IWM car, its tyre contact, a run on a road, and its 7-DOF reference.

- :mod:`~unsprung.car.vehicle`: the MJCF car through MjSpec (``build_car``, ``car_spec``),
  its parameters read back from the compiled model (:class:`CarInfo`), ``CORNERS``;
- :mod:`~unsprung.car.contact`: tyre ground patches, tangent planes of the road's
  wheel-centre surface (``SurfaceGrid``, ``write_patches``);
- :mod:`~unsprung.car.tyre`: the surface the wheel centre rides on, rigid or enveloping;
- :mod:`~unsprung.car.config`: :class:`SimConfig` (steps, rates, driver, checks);
- :mod:`~unsprung.car.kinematics`: the position and velocity sensors, from the state;
- :mod:`~unsprung.car.kernels`: the per-step work between MuJoCo's steps (sensors from the
  state, ground patches, tread seating) and of each control step (sensing, actuation,
  traction control with the tyre load, recording), compiled with numba;
- :mod:`~unsprung.car.sensing`: realistic sensing (noisy accelerometers, integrated
  velocities) and a lagging actuator;
- :mod:`~unsprung.car.recorder`: a batch's record of every recorded step, in a temporary file;
- :mod:`~unsprung.car.plant`: :class:`FullCarPlant`, a ``mujoco.batch`` of cars, sensing,
  actuation, driver, failure checks and the recorder;
- :mod:`~unsprung.car.road_view`: the road ahead of the wheels, for a law with road preview;
- :mod:`~unsprung.car.simulate`: ``simulate``, ``simulate_batch``, ``simulate_cases``;
- :mod:`~unsprung.car.trace`: a run's :class:`Trace` and its KPIs (``run_kpis``);
- :mod:`~unsprung.car.linear`: the linear 7-DOF car assembled from the compiled model, the
  independent reference of the MuJoCo physics.

Data flow of a run: road → wheel-centre surface → ground patches → ``mujoco.batch`` step
(controllers in :mod:`unsprung.control.loop`) → trace → KPIs (:mod:`unsprung.metrics`).
"""
