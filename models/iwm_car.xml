<!--
  unsprung: the four-wheel in-wheel-motor (IWM) car of thesis §2.6, Table 2.2.

  What comes from the thesis (Table 2.2): total mass 1619.96 kg; wheelbase 2.800 m with the
  CoG 1.075 m behind the front axle and 1.725 m ahead of the rear; springs at the wheel
  25 000 (front) / 30 000 (rear) N/m; dampers at the wheel 2 500 / 3 000 N·s/m; tyre
  stiffness 300 kN/m and c_a 800 N·s/m (Table 3.2).

  What we assumed (the thesis ran IPG CarMaker with MF-Swift tyres; docs/conventions.md, "The full car"):
    - unsprung mass 70 kg per corner, the quarter car's IWM share 100/580 of 406 kg;
      69 kg above the tyre spring (hub, upright, motor stator) and 1 kg below it (tread
      0.5 kg and the spinning probe wheel 0.5 kg). The conventional variant (56 kg per
      corner, same total mass) is made by unsprung.car.vehicle through MjSpec;
    - tyre damping c_t 100 N·s/m; wheel radius R 0.31 m; track 1.6 m;
    - the tyre is a 205/55 R16 (free radius 0.316 m, loaded about 0.30 m: the 0.31 m used),
      section height H = 0.55 · 205 mm = 112.75 mm (ISO 4000-1: aspect ratio = H / width)
      on a 6.5J rim, whose flange stands 17.5 mm above the rim's seat (ETRTO J contour): the
      flange reaches the road at a deflection of H − 17.5 = 95.25 mm, with the tread,
      carcass and folded sidewall under it (20 mm, our estimate) crushed between. Bottoming
      starts at 75.25 mm of deflection from the free tyre ("rim_deflection_m") and stiffens
      as a cubic, F = c·x³ past it, c 2.5e9 N/m³ (our choice): 2.5 / 8.4 / 20 kN at 10 / 15 /
      20 mm, where its stiffness is 3 MN/m, ten times the tyre's (tendons "*_rim");
    - sprung-body inertia Ixx 500, Iyy 2500, Izz 2800 kg·m² about its own CoG;
    - sprung CoG 0.55 m above the road at design ride height;
    - suspension travel +80 mm bump / −100 mm rebound from static to the stops; the stops
      are progressive elastomer springs (tendons "*_bump_stop", "*_rebound_stop": a
      polynomial spring outside a dead band), F(δ) = a·δ + b·δ² + c·δ³ in the overtravel δ:
        bump    a 20 kN/m, b 2e6 N/m², c 4e8 N/m³: 0.8 / 4.4 / 13.2 / 29.6 kN at 10/20/30/40 mm
        rebound a 50 kN/m, b 3e6 N/m², c 6e8 N/m³: 1.4 / 7.0 / 20.4 / 45.2 kN at 10/20/30/40 mm
      (our choice, of the order of passenger-car jounce bumpers); the joint's hard limits
      lie 40 mm beyond the stops and are not reached on the bundled roads; active actuator
      limit ±6 kN; motor torque limit ±800 N·m at the wheel;
    - front steering about a vertical axis through the wheel centre (no caster, no
      kingpin offset), rear wheels fixed; no anti-dive/anti-squat geometry (slide joints).
      The hubs are fixed laterally to the body at wheel-centre height, so lateral tyre
      forces reach the body there: the roll axis lies at wheel-centre height (0.31 m above
      the road), not at ground level as in a linear model with ground-level lateral forces.

  Derived numbers (recomputed by unsprung.car.vehicle from the compiled masses; a test checks
  that these literals agree):
    sprung mass      m_s = 1619.96 − 4·70 = 1339.96 kg
    sprung CoG       a_s = (1619.96·1.075 − 2·70·2.8) / 1339.96 = 1.007088 m behind the front
                     axle (the 140 kg of rear unsprung mass pulls the total CoG back)
    static tyre load F_z0 = 1619.96·9.81·1.725/2.8 / 2 = 4895.24 N front,
                     1619.96·9.81·1.075/2.8 / 2 = 3050.66 N rear
    sprung load      W_s = F_z0 − 70·9.81 = 4208.54 N front, 2363.96 N rear
    springref        susp: −W_s/k_s = −0.168342 m front, −0.078799 m rear
                     tyre: −(F_z0 − 1·9.81)/k_t = −0.016285 m front, −0.010136 m rear
                     so every joint sits at qpos = 0 in static equilibrium.
    rim              the tread's travel where bottoming starts: 0.07525 − F_z0/k_t =
                     0.058933 m front, 0.065081 m rear

  Contact design (docs/conventions.md, "Tyre and road contact in MuJoCo"; measured in tests/test_vehicle_contact.py): the wheel touches
  the road through a small sphere "probe" of radius r_p = 0.02 m centred on the wheel axle.
  Each probe touches only its own ground patch, a plane on a mocap body ("*_patch", explicit
  <pair>s). unsprung.car.simulate moves each patch every physics step to the tangent plane of
  the wheel-centre surface C at the probe's mid-step position, lowered by r_p along the
  normal, so the probe's centre - the wheel centre - rides on C (unsprung.car.tyre: for the
  default enveloping tyre, the surface of a rigid 0.2 m wide disc of radius R averaged over
  its 0.2 m contact patch; for the rigid tyre, that disc's surface itself). Here, without
  Python, the patches are the flat road (z = R − r_p = 0.29 m). (A probe on a MuJoCo
  heightfield of the envelope was the first design; MuJoCo's sphere-prism collision on a
  2 cm grid gives contacts with tilted normals at prism edges that brake the car from 60 to
  25 km/h in half a second on a flat road, so it is kept only as a contact option.)
  Rolling makes the probe spin at v/r_p instead of v/R, so the motor acts through gear
  r_p/R = 0.064516 (ctrl is the real wheel torque, N·m) and the wheel's spin inertia is the
  real 1.3 kg·m² scaled by (r_p/R)² = 0.0041623: 0.005411 kg·m². Rolling, drive force and
  spin energy then match the real wheel. The drive reaction torque on the hub is r_p/R of
  the real one; tests/test_vehicle_contact.py shows the pitch moment it misses is small.

  Signs: joint "*_susp" is the hub's travel relative to the body, up (bump) positive;
  "*_tyre" the tread's travel relative to the hub, up (compression) positive. The
  actuator "*_damper_act" has gear −1 so that its ctrl is F_c of docs/conventions.md, "Signs" (positive pushes
  the body up and the hub down). Tyre load F_z = k_t·(q_tyre − springref) + c_t·q̇_tyre +
  m_below·g (the spring force plus the 1 kg below it), F_z0 at rest.

  The file compiles on its own on a flat road; unsprung.car.vehicle adds the road (a visual
  heightfield of the raw surface) and unsprung.car.simulate moves the patches.
-->
<mujoco model="iwm_car">
  <compiler angle="radian" autolimits="true"/>
  <!-- RK4 at 0.5 ms (the simulator's default step; it controls every 1 ms): the KPIs are
       within their tolerance of the limit as the step shrinks on all 16 runs of
       scripts/timestep_convergence.py, against 60 of 64 run-KPIs at 1 ms (docs/physics.md);
       the first-order implicitfast was off by up to 1.8 % (VDV_v) and 6 % (a_peak) on the
       rough roads at 60 km/h at 1 ms -->
  <option timestep="0.0005" integrator="RK4" gravity="0 0 -9.81">
    <!-- no warm start: the patches and treads move between steps, so the last step's
         accelerations are a poor first guess; from zero the Newton solver converges to the
         same tolerance in fewer iterations on rough roads (1.3 against 2.0 at 60 km/h,
         docs/performance.md), and the KPIs move by under 1e-5 (scripts/solver_check.py) -->
    <flag warmstart="disable"/>
  </option>
  <size memory="8M"/>

  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <default class="suspension">
      <joint type="slide" axis="0 0 1" limited="true" range="-0.14 0.12" margin="0"
             solreflimit="0.01 1.0" solimplimit="0.95 0.99 0.005"/>
      <default class="suspension_front">
        <joint stiffness="25000" damping="2500" springref="-0.168342"/>
      </default>
      <default class="suspension_rear">
        <joint stiffness="30000" damping="3000" springref="-0.078799"/>
      </default>
    </default>
    <default class="tyre">
      <joint type="slide" axis="0 0 1" limited="false"/>
      <default class="tyre_front">
        <joint stiffness="300000" damping="100" springref="-0.016285"/>
      </default>
      <default class="tyre_rear">
        <joint stiffness="300000" damping="100" springref="-0.010136"/>
      </default>
    </default>
    <default class="steer">
      <joint type="hinge" axis="0 0 1" limited="true" range="-0.35 0.35" armature="0.3"
             damping="5"/>
    </default>
    <default class="spin">
      <joint type="hinge" axis="0 1 0" limited="false" damping="0"/>
    </default>
    <default class="probe">
      <geom type="sphere" size="0.02" contype="0" conaffinity="0" condim="3" group="3"
            priority="1" friction="1.0 0.005 0.0001" solref="0.008 1"
            solimp="0.99 0.999 0.001 0.5 2" rgba="1 0.5 0 1"/>
    </default>
    <default class="patch">
      <geom type="plane" size="0.3 0.3 0.01" contype="0" conaffinity="0" group="3"
            rgba="0.3 0.8 0.3 0.4"/>
    </default>
    <default class="wheel_visual">
      <geom type="cylinder" size="0.31 0.10" zaxis="0 1 0" rgba="0.12 0.12 0.12 1"/>
    </default>
    <!-- stops on the hub's travel q (bump up positive): springs outside a dead band; the
         stiffness polynomial acts on the overtravel x (f = a x + b x² + c x³, force −f), so
         the rebound stop's b is negative to push the same way on both sides of x² -->
    <default class="bump_stop">
      <tendon springlength="-1 0.08" stiffness="20000 2e6 4e8"/>
    </default>
    <default class="rebound_stop">
      <tendon springlength="-0.10 1" stiffness="50000 -3e6 6e8"/>
    </default>
    <!-- rim bottoming on the tread's travel q (compression up positive): a cubic spring past
         the deflection where the rim starts to crush the rubber under it (custom numeric
         rim_deflection_m from the free tyre, so the dead band's end is that less the free
         tyre's hang, F_z0/k_t; unsprung.car.vehicle recomputes it for every variant) -->
    <default class="rim">
      <tendon stiffness="0 0 2.5e9"/>
    </default>
    <default class="hub">
      <site type="sphere" size="0.03" rgba="0.2 0.6 1 1"/>
    </default>
  </default>

  <worldbody>
    <!-- ground patches: on a flat road at z = 0 a probe rests on z = R − r_p = 0.29 m -->
    <body name="fl_patch" mocap="true" pos="1.007088 0.8 0.29"><geom name="fl_patch" class="patch"/></body>
    <body name="fr_patch" mocap="true" pos="1.007088 -0.8 0.29"><geom name="fr_patch" class="patch"/></body>
    <body name="rl_patch" mocap="true" pos="-1.792912 0.8 0.29"><geom name="rl_patch" class="patch"/></body>
    <body name="rr_patch" mocap="true" pos="-1.792912 -0.8 0.29"><geom name="rr_patch" class="patch"/></body>
    <light name="sun" pos="0 0 10" dir="0 0 -1" directional="true"/>

    <body name="chassis" pos="0 0 0.55">
      <freejoint name="chassis"/>
      <inertial pos="0 0 0" mass="1339.96" diaginertia="500 2500 2800"/>
      <site name="cog" pos="0 0 0" size="0.04"/>
      <!-- the seats, where ISO 2631-1 scores the ride (accelerometers "seat_*_acc" below, in
           the chassis frame). Our choice, a mid-size saloon's H-points: the driver (left-hand
           drive) 1.45 m behind the front axle, 0.37 m left of the centre line, the seat's
           surface 0.50 m above the road at design ride height; the rear passenger (right)
           2.25 m behind the front axle (0.55 m ahead of the rear), 0.37 m right, 0.52 m up.
           A model file of one's own moves them; without them a run has no seat metrics -->
      <site name="seat_driver" pos="-0.442912 0.37 -0.05" size="0.03"/>
      <site name="seat_rear" pos="-1.242912 -0.37 -0.03" size="0.03"/>
      <geom name="body_shell" type="box" pos="-0.4 0 0.1" size="2.1 0.85 0.25"
            rgba="0.7 0.1 0.1 0.6"/>
      <site name="fl_body_site" pos="1.007088 0.8 -0.24" size="0.02"/>
      <site name="fr_body_site" pos="1.007088 -0.8 -0.24" size="0.02"/>
      <site name="rl_body_site" pos="-1.792912 0.8 -0.24" size="0.02"/>
      <site name="rr_body_site" pos="-1.792912 -0.8 -0.24" size="0.02"/>

      <!-- front left -->
      <body name="fl_hub" pos="1.007088 0.8 -0.24" childclass="hub">
        <joint name="fl_susp" class="suspension_front"/>
        <inertial pos="0 0 0" mass="69" diaginertia="1.0 1.2 1.0"/>
        <site name="fl_hub_site"/>
        <geom name="fl_wheel_visual" class="wheel_visual"/>
        <body name="fl_tread">
          <joint name="fl_tyre" class="tyre_front"/>
          <joint name="fl_steer" class="steer"/>
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
          <body name="fl_wheel">
            <joint name="fl_spin" class="spin"/>
            <inertial pos="0 0 0" mass="0.5" diaginertia="0.003 0.005411 0.003"/>
            <geom name="fl_probe" class="probe"/>
          </body>
        </body>
      </body>

      <!-- front right -->
      <body name="fr_hub" pos="1.007088 -0.8 -0.24" childclass="hub">
        <joint name="fr_susp" class="suspension_front"/>
        <inertial pos="0 0 0" mass="69" diaginertia="1.0 1.2 1.0"/>
        <site name="fr_hub_site"/>
        <geom name="fr_wheel_visual" class="wheel_visual"/>
        <body name="fr_tread">
          <joint name="fr_tyre" class="tyre_front"/>
          <joint name="fr_steer" class="steer"/>
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
          <body name="fr_wheel">
            <joint name="fr_spin" class="spin"/>
            <inertial pos="0 0 0" mass="0.5" diaginertia="0.003 0.005411 0.003"/>
            <geom name="fr_probe" class="probe"/>
          </body>
        </body>
      </body>

      <!-- rear left -->
      <body name="rl_hub" pos="-1.792912 0.8 -0.24" childclass="hub">
        <joint name="rl_susp" class="suspension_rear"/>
        <inertial pos="0 0 0" mass="69" diaginertia="1.0 1.2 1.0"/>
        <site name="rl_hub_site"/>
        <geom name="rl_wheel_visual" class="wheel_visual"/>
        <body name="rl_tread">
          <joint name="rl_tyre" class="tyre_rear"/>
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
          <body name="rl_wheel">
            <joint name="rl_spin" class="spin"/>
            <inertial pos="0 0 0" mass="0.5" diaginertia="0.003 0.005411 0.003"/>
            <geom name="rl_probe" class="probe"/>
          </body>
        </body>
      </body>

      <!-- rear right -->
      <body name="rr_hub" pos="-1.792912 -0.8 -0.24" childclass="hub">
        <joint name="rr_susp" class="suspension_rear"/>
        <inertial pos="0 0 0" mass="69" diaginertia="1.0 1.2 1.0"/>
        <site name="rr_hub_site"/>
        <geom name="rr_wheel_visual" class="wheel_visual"/>
        <body name="rr_tread">
          <joint name="rr_tyre" class="tyre_rear"/>
          <inertial pos="0 0 0" mass="0.5" diaginertia="0.01 0.01 0.01"/>
          <body name="rr_wheel">
            <joint name="rr_spin" class="spin"/>
            <inertial pos="0 0 0" mass="0.5" diaginertia="0.003 0.005411 0.003"/>
            <geom name="rr_probe" class="probe"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- the same contact as the probe class: solref 8 ms, Coulomb friction 1.0. With 2 ms
         (MuJoCo's least at a 1 ms step) fatigue's violent landings at 60 km/h did not
         converge as the step shrank; with 8 ms they do. The tread pressed by its tyre
         spring sinks into its patch, 0.44 mm (rear) and 0.53 mm (front) at the static load
         (0.04 and 0.07 mm with 2 ms), and about it the contact adds 1.8 % and 1.0 % to the
         tyre's compliance (0.4 % with 2 ms; docs/physics.md, "Integrator and time step") -->
    <pair name="fl_contact" geom1="fl_probe" geom2="fl_patch" condim="3" friction="1 1 0.005 0.0001 0.0001"
          solref="0.008 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <pair name="fr_contact" geom1="fr_probe" geom2="fr_patch" condim="3" friction="1 1 0.005 0.0001 0.0001"
          solref="0.008 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <pair name="rl_contact" geom1="rl_probe" geom2="rl_patch" condim="3" friction="1 1 0.005 0.0001 0.0001"
          solref="0.008 1" solimp="0.99 0.999 0.001 0.5 2"/>
    <pair name="rr_contact" geom1="rr_probe" geom2="rr_patch" condim="3" friction="1 1 0.005 0.0001 0.0001"
          solref="0.008 1" solimp="0.99 0.999 0.001 0.5 2"/>
  </contact>

  <tendon>
    <fixed name="fl_bump_stop" class="bump_stop"><joint joint="fl_susp" coef="1"/></fixed>
    <fixed name="fr_bump_stop" class="bump_stop"><joint joint="fr_susp" coef="1"/></fixed>
    <fixed name="rl_bump_stop" class="bump_stop"><joint joint="rl_susp" coef="1"/></fixed>
    <fixed name="rr_bump_stop" class="bump_stop"><joint joint="rr_susp" coef="1"/></fixed>
    <fixed name="fl_rebound_stop" class="rebound_stop"><joint joint="fl_susp" coef="1"/></fixed>
    <fixed name="fr_rebound_stop" class="rebound_stop"><joint joint="fr_susp" coef="1"/></fixed>
    <fixed name="rl_rebound_stop" class="rebound_stop"><joint joint="rl_susp" coef="1"/></fixed>
    <fixed name="rr_rebound_stop" class="rebound_stop"><joint joint="rr_susp" coef="1"/></fixed>
    <fixed name="fl_rim" class="rim" springlength="-1 0.058933"><joint joint="fl_tyre" coef="1"/></fixed>
    <fixed name="fr_rim" class="rim" springlength="-1 0.058933"><joint joint="fr_tyre" coef="1"/></fixed>
    <fixed name="rl_rim" class="rim" springlength="-1 0.065081"><joint joint="rl_tyre" coef="1"/></fixed>
    <fixed name="rr_rim" class="rim" springlength="-1 0.065081"><joint joint="rr_tyre" coef="1"/></fixed>
  </tendon>

  <custom>
    <!-- tyre deflection from the free tyre where the rim starts to bottom, m (see above) -->
    <numeric name="rim_deflection_m" data="0.07525"/>
  </custom>

  <actuator>
    <!-- suspension control force F_c (N): gear −1 turns the joint's hub-up sign into F_c's -->
    <motor name="fl_damper_act" joint="fl_susp" gear="-1" ctrlrange="-6000 6000"/>
    <motor name="fr_damper_act" joint="fr_susp" gear="-1" ctrlrange="-6000 6000"/>
    <motor name="rl_damper_act" joint="rl_susp" gear="-1" ctrlrange="-6000 6000"/>
    <motor name="rr_damper_act" joint="rr_susp" gear="-1" ctrlrange="-6000 6000"/>
    <!-- in-wheel motors: ctrl is the real wheel torque (N·m), gear r_p/R (see above) -->
    <motor name="fl_motor" joint="fl_spin" gear="0.064516" ctrlrange="-800 800"/>
    <motor name="fr_motor" joint="fr_spin" gear="0.064516" ctrlrange="-800 800"/>
    <motor name="rl_motor" joint="rl_spin" gear="0.064516" ctrlrange="-800 800"/>
    <motor name="rr_motor" joint="rr_spin" gear="0.064516" ctrlrange="-800 800"/>
    <!-- front steering servos (rad) -->
    <position name="fl_steer_act" joint="fl_steer" kp="3000" kv="60" ctrlrange="-0.35 0.35"/>
    <position name="fr_steer_act" joint="fr_steer" kp="3000" kv="60" ctrlrange="-0.35 0.35"/>
  </actuator>

  <sensor>
    <framelinvel name="fl_body_vel" objtype="site" objname="fl_body_site"/>
    <framelinvel name="fr_body_vel" objtype="site" objname="fr_body_site"/>
    <framelinvel name="rl_body_vel" objtype="site" objname="rl_body_site"/>
    <framelinvel name="rr_body_vel" objtype="site" objname="rr_body_site"/>
    <framelinvel name="fl_hub_vel" objtype="site" objname="fl_hub_site"/>
    <framelinvel name="fr_hub_vel" objtype="site" objname="fr_hub_site"/>
    <framelinvel name="rl_hub_vel" objtype="site" objname="rl_hub_site"/>
    <framelinvel name="rr_hub_vel" objtype="site" objname="rr_hub_site"/>
    <framelinacc name="fl_body_acc" objtype="site" objname="fl_body_site"/>
    <framelinacc name="fr_body_acc" objtype="site" objname="fr_body_site"/>
    <framelinacc name="rl_body_acc" objtype="site" objname="rl_body_site"/>
    <framelinacc name="rr_body_acc" objtype="site" objname="rr_body_site"/>
    <framelinacc name="fl_hub_acc" objtype="site" objname="fl_hub_site"/>
    <framelinacc name="fr_hub_acc" objtype="site" objname="fr_hub_site"/>
    <framelinacc name="rl_hub_acc" objtype="site" objname="rl_hub_site"/>
    <framelinacc name="rr_hub_acc" objtype="site" objname="rr_hub_site"/>
    <framelinacc name="body_acc" objtype="site" objname="cog"/>
    <!-- strokes and tyre deflections as sensors too, so one gather reads a corner's state -->
    <jointpos name="fl_susp_pos" joint="fl_susp"/>
    <jointpos name="fr_susp_pos" joint="fr_susp"/>
    <jointpos name="rl_susp_pos" joint="rl_susp"/>
    <jointpos name="rr_susp_pos" joint="rr_susp"/>
    <jointvel name="fl_susp_vel" joint="fl_susp"/>
    <jointvel name="fr_susp_vel" joint="fr_susp"/>
    <jointvel name="rl_susp_vel" joint="rl_susp"/>
    <jointvel name="rr_susp_vel" joint="rr_susp"/>
    <jointpos name="fl_tyre_pos" joint="fl_tyre"/>
    <jointpos name="fr_tyre_pos" joint="fr_tyre"/>
    <jointpos name="rl_tyre_pos" joint="rl_tyre"/>
    <jointpos name="rr_tyre_pos" joint="rr_tyre"/>
    <framepos name="fl_wheel_pos" objtype="body" objname="fl_wheel"/>
    <framepos name="fr_wheel_pos" objtype="body" objname="fr_wheel"/>
    <framepos name="rl_wheel_pos" objtype="body" objname="rl_wheel"/>
    <framepos name="rr_wheel_pos" objtype="body" objname="rr_wheel"/>
    <!-- what a seat pad's accelerometer reads: specific force in the chassis frame -->
    <accelerometer name="seat_driver_acc" site="seat_driver"/>
    <accelerometer name="seat_rear_acc" site="seat_rear"/>
  </sensor>
</mujoco>
