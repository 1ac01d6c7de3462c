<!--
  Electric variable valve timing (EVVT) actuator: a planetary gear set after
  Ren & Zhu, "Modeling and Control of an Electric Variable Valve Timing System",
  ASME JDSMC 136(2):021015, 2014 (equation numbers below are the paper's).

  Nominal configuration: Table 1 teeth (sun 30, ring 60, planet 15), module 1.5 mm,
  three equally spaced planets, steel gears 8 mm wide.  Every length is in metres,
  every angle in radians (cam angle), every inertia in kg m^2.

  Shafts (all hinges about z, the gear axis):
    ring     VVT pulley, belt-driven at half crank speed (Sec. 2.1); its dynamics are
             ignored as in the paper: a stiff velocity servo on a large inertia holds it
             at the commanded speed (the cam torque's reaction moves it by ~3e-7 rad/s).
    carrier  EVVT motor shaft (motor shaft = carrier, Sec. 2.1); the rotor inertia is
             the carrier joint's armature.
    planet_* on pins on the carrier; their hinges measure spin RELATIVE to the carrier.
    sun      bolted to the camshaft, whose inertia it carries (the camshaft turns with
             it); carries the cam torque (applied by evvt_mj's passive callback, eq. 8).

  The initial configuration (qpos0) is the "home" keyframe: mid-range phase, 22.5 crank
  deg, every mesh at zero offset.
  This file is loadable on its own (python -m mujoco.viewer --mjcf models/evvt.xml):
  without evvt_mj's callbacks the governor (35), the cam load and the motor are inactive
  (the callbacks drive the motor's "ff" input), and MuJoCo integrates the dampers below
  implicitly (evvt_mj moves them into its callback, evvt_mj/_native.c dampers()).
  evvt_mj.model.build_model() edits this file through MjSpec for other parameters
  (teeth, planets, motor, oil, solver) and adds one visual tooth per gear tooth.
-->
<mujoco model="evvt">
  <compiler angle="radian" autolimits="true"/>
  <!-- dt = 1e-4 s: from the timestep convergence study (scripts/timestep_envelope.py,
       evvt validate); see SolverParams.timestep in evvt_mj/params/groups.py. -->
  <!-- No geom collides (every geom is contype="0" conaffinity="0", visual only): the
       collision stage and the constraint-island discovery only cost time.  Disabling
       them leaves every result bit-identical (with islands on, one island holds every
       dof: the gear meshes couple all shafts) and makes stepping faster
       (scripts/benchmark_speed.py measures both). -->
  <option timestep="1e-4" integrator="implicitfast" solver="Newton" iterations="50"
          tolerance="1e-12" gravity="0 0 0">
    <flag contact="disable" island="disable"/>
  </option>
  <!-- userdata: state written by evvt_mj's callbacks (layout in _native.c):
       [0-6] governor (35): speed command rad/s, integral rad, derivative filter rad/s,
       last error rad/s, last update time s, windup flag, cam torque applied over the
       coming step (the profile's step mean) N m;
       [7-140] cam position sensor: slot-0 angle, previous sample, event count and a
       ring of the last 64 slot events (time s, phase crank deg);
       [141] the speed command held over the last physics step rad/s;
       [142-155] the speeds of the last two steps (2 x 6 dofs) and their time: the
       history from which the callbacks extrapolate speeds to each step's instant.
       With gears.mesh_efficiency < 1 evvt_mj.model adds the mesh losses' block after these
       (and a loss tendon and a tooth_force sensor per mesh). -->
  <size nuserdata="156"/>
  <visual>
    <quality shadowsize="1024"/>
    <global offwidth="640" offheight="480"/>
  </visual>

  <default>
    <joint type="hinge" axis="0 0 1"/>
    <!-- Visual-only geometry: inertias come from explicit <inertial> elements. -->
    <geom contype="0" conaffinity="0" group="1" type="cylinder"/>
    <default class="sun">
      <geom rgba="0.85 0.55 0.15 1"/>
    </default>
    <default class="planet">
      <geom rgba="0.3 0.6 0.85 1"/>
    </default>
    <default class="ring">
      <geom rgba="0.55 0.55 0.6 1"/>
    </default>
    <default class="carrier">
      <geom rgba="0.25 0.7 0.35 1"/>
    </default>
    <default class="marker">
      <geom type="box" rgba="0.95 0.1 0.1 1" group="2"/>
    </default>
    <!-- Gear meshes: near-rigid tooth contact.  solref timeconst = 2 dt (the refsafe
         floor) and solimp 0.9999 (MuJoCo's maximum); evvt_mj's compiled model stiffens
         these rows further (mjmodel.build.MESH_INVWEIGHT_SCALE), which MJCF cannot say
         (evvt validate, "mesh compliance", bounds the violation under the cam load). -->
    <default class="mesh">
      <equality solref="2e-4 1" solimp="0.9999 0.9999 0.001 0.5 2"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 -0.1 0.3" dir="0 0.3 -1" directional="true"/>
    <camera name="front" pos="0 0 0.28" xyaxes="1 0 0 0 1 0"/>

    <!-- Ring gear, 60 internal teeth, pitch radius rr = m nr / 2 = 45 mm (eq. 6). -->
    <body name="ring" childclass="ring">
      <joint name="ring" armature="1000" damping="0"/>
      <inertial pos="0 0 0" mass="0.05504" diaginertia="5.987e-5 5.987e-5 1.1914e-4"/>
      <geom name="ring_plate" size="0.0525 0.002" pos="0 0 -0.009"/>
      <geom name="ring_marker" class="marker" size="0.003 0.0015 0.0045" pos="0 0.049 0"/>
    </body>

    <!-- Carrier = EVVT motor shaft; armature = motor rotor inertia (Sec. 3.2:
         (33)-(34) imply J = Jc + Jgears = 0.12 kg m^2, far above a real EVVT's). -->
    <body name="carrier" childclass="carrier" quat="0.999464587 0 0 0.0327190828">
      <joint name="carrier" ref="0.0654498469" armature="0.115212" damping="0.04602"/>
      <inertial pos="0 0 0" mass="0.1998" diaginertia="1.01e-4 1.01e-4 2.02e-4"/>
      <geom name="carrier_plate" size="0.045 0.002" pos="0 0 -0.006"/>
      <!-- Planets at the pitch-circle distance a = rs + rp = 33.75 mm, 120 deg apart:
           (ns + nr) / N = 90 / 3 is an integer (equal spacing). -->
      <body name="planet_0" pos="0.03375 0 0" quat="0.991444861 0 0 -0.130526192" childclass="planet">
        <!-- Pin damping: oil film of the planet pin journal (Petroff, evvt_mj.oil). -->
        <joint name="planet_0" ref="-0.261799388" damping="2.66e-5"/>
        <inertial pos="0 0 0" mass="0.02497" diaginertia="9.2e-7 9.2e-7 1.58e-6"/>
        <geom name="planet_0_disc" size="0.01125 0.004"/>
        <geom name="planet_0_marker" class="marker" size="0.0015 0.003 0.0045" pos="0 0.0085 0"/>
      </body>
      <body name="planet_1" pos="-0.016875 0.029228 0" quat="0.991444861 0 0 -0.130526192" childclass="planet">
        <joint name="planet_1" ref="-0.261799388" damping="2.66e-5"/>
        <inertial pos="0 0 0" mass="0.02497" diaginertia="9.2e-7 9.2e-7 1.58e-6"/>
        <geom name="planet_1_disc" size="0.01125 0.004"/>
        <geom name="planet_1_marker" class="marker" size="0.0015 0.003 0.0045" pos="0 0.0085 0"/>
      </body>
      <body name="planet_2" pos="-0.016875 -0.029228 0" quat="0.991444861 0 0 -0.130526192" childclass="planet">
        <joint name="planet_2" ref="-0.261799388" damping="2.66e-5"/>
        <inertial pos="0 0 0" mass="0.02497" diaginertia="9.2e-7 9.2e-7 1.58e-6"/>
        <geom name="planet_2_disc" size="0.01125 0.004"/>
        <geom name="planet_2_marker" class="marker" size="0.0015 0.003 0.0045" pos="0 0.0085 0"/>
      </body>
    </body>

    <!-- Sun gear, 30 teeth, pitch radius rs = 22.5 mm, on the camshaft: the inertial is
         the gear's (axial 2.53e-5) with the camshaft's axial inertia (4.7e-4) added on
         every axis; the camshaft's mass, on the axis, is left out. -->
    <body name="sun" childclass="sun" quat="0.995184727 0 0 0.0980171403">
      <joint name="sun" ref="0.196349541"/>
      <inertial pos="0 0 0" mass="0.09988" diaginertia="4.832e-4 4.832e-4 4.953e-4"/>
      <geom name="sun_disc" size="0.0225 0.004"/>
      <geom name="sun_marker" class="marker" size="0.0015 0.003 0.0045" pos="0 0.019 0"/>
    </body>
  </worldbody>

  <tendon>
    <!-- Cam phase in cam radians, sun - ring (eq. 3: crank deg = 2 x cam deg).  Its range
         is the 45 crank-deg mechanical phasing range (end stops); 0 = most retarded.
         Damping: oil film between the camshaft nose and the ring hub. -->
    <fixed name="phase" range="0 0.392699" damping="1.39e-3"
           solreflimit="2e-4 1" solimplimit="0.99 0.9999 0.001 0.5 2">
      <joint joint="sun" coef="1"/>
      <joint joint="ring" coef="-1"/>
    </fixed>
    <!-- Carrier relative to ring; damping: oil film of the carrier bearing in the ring. -->
    <fixed name="carrier_ring" damping="2.08e-4">
      <joint joint="carrier" coef="1"/>
      <joint joint="ring" coef="-1"/>
    </fixed>
    <!-- One tendon per mesh, in metres of pitch-circle arc relative to the carrier, so
         that each equality's constraint force is that mesh's tangential tooth force [N].
         Sun-planet (external): rs (th_s - th_c) + rp th_p = 0   (eq. 9)
         Planet-ring (internal): rp th_p - rr (th_r - th_c) = 0  (with the above: eq. 1) -->
    <fixed name="mesh_sun_planet_0">
      <joint joint="sun" coef="0.0225"/> <joint joint="carrier" coef="-0.0225"/>
      <joint joint="planet_0" coef="0.01125"/>
    </fixed>
    <fixed name="mesh_planet_ring_0">
      <joint joint="planet_0" coef="0.01125"/> <joint joint="ring" coef="-0.045"/>
      <joint joint="carrier" coef="0.045"/>
    </fixed>
    <fixed name="mesh_sun_planet_1">
      <joint joint="sun" coef="0.0225"/> <joint joint="carrier" coef="-0.0225"/>
      <joint joint="planet_1" coef="0.01125"/>
    </fixed>
    <fixed name="mesh_planet_ring_1">
      <joint joint="planet_1" coef="0.01125"/> <joint joint="ring" coef="-0.045"/>
      <joint joint="carrier" coef="0.045"/>
    </fixed>
    <fixed name="mesh_sun_planet_2">
      <joint joint="sun" coef="0.0225"/> <joint joint="carrier" coef="-0.0225"/>
      <joint joint="planet_2" coef="0.01125"/>
    </fixed>
    <fixed name="mesh_planet_ring_2">
      <joint joint="planet_2" coef="0.01125"/> <joint joint="ring" coef="-0.045"/>
      <joint joint="carrier" coef="0.045"/>
    </fixed>
  </tendon>

  <equality>
    <tendon name="mesh_sun_planet_0" class="mesh" tendon1="mesh_sun_planet_0"/>
    <tendon name="mesh_planet_ring_0" class="mesh" tendon1="mesh_planet_ring_0"/>
    <tendon name="mesh_sun_planet_1" class="mesh" tendon1="mesh_sun_planet_1"/>
    <tendon name="mesh_planet_ring_1" class="mesh" tendon1="mesh_planet_ring_1"/>
    <tendon name="mesh_sun_planet_2" class="mesh" tendon1="mesh_sun_planet_2"/>
    <tendon name="mesh_planet_ring_2" class="mesh" tendon1="mesh_planet_ring_2"/>
  </equality>

  <actuator>
    <!-- Crank drive: ring speed [rad/s] = half crank speed (ctrl).  kv large against the
         gear reaction torques (time constant armature / kv = 1e-4 s), so the ring speed
         is constant as in Sec. 2.3. -->
    <velocity name="ring_drive" joint="ring" kv="1e7"/>
    <!-- EVVT DC motor on the carrier: R [Ohm], K [N m/A, = V s/rad].  Its on-board
         controller with inputs "vel ff" realises the paper's VOLTAGE-mode governor (35):
         the velocity gain kdm = (K/R)(kp + kd35/tau + K) = 162.54 is applied by evvt_mj's
         control callback through ff, on the carrier speed at each step's instant (so
         kd = 0 here: MuJoCo would integrate it implicitly); Vmax = voltage limit.  The
         callback writes vel = (kp + kd35/tau) u / (kp + kd35/tau + K) and
         ff = (K/R)(ki I - kd35/tau F) + kdm (vel - w) each physics step (see
         evvt_mj/governor.py for the proof of the mapping and the time stepping). -->
    <dcmotor name="motor" joint="carrier" resistance="7.4074e-4" motorconst="0.02 0.02"
             input="vel ff" controller="0 0 0 0 0 12"/>
  </actuator>

  <sensor>
    <tendonpos name="phase" tendon="phase"/>
    <jointpos name="ring_angle" joint="ring"/>
    <jointpos name="sun_angle" joint="sun"/>
    <jointvel name="ring_speed" joint="ring"/>
    <jointvel name="carrier_speed" joint="carrier"/>
    <jointvel name="sun_speed" joint="sun"/>
    <actuatorfrc name="motor_torque" actuator="motor"/>
    <tendonlimitfrc name="end_stop_torque" tendon="phase"/>
    <!-- Simulation time [s]: read by the governor callback (position stage, so it is
         current when mjcb_control runs). -->
    <clock name="time"/>
  </sensor>

  <keyframe>
    <!-- qpos0 is this keyframe's qpos: each hinge's ref is its home angle and its body
         frame is turned by the same angle (MuJoCo turns a body by qpos - ref), so the
         file opened on its own starts at mid-range phase, clear of the end stops.
         Held at 1500 rpm crank (ring 78.54 rad/s), mid-range phase 22.5 crank deg:
         sun - ring = 0.19635 cam rad = k (carrier - ring), planets -(nr/np) carrier.
         ctrl: ring speed; motor vel = (6/6.02) x 78.54; motor ff = (K/R) x 1.8157 V, the
         governor's hold voltage against the 1 N m mean cam friction. -->
    <key name="home" qpos="0 0.0654498469 -0.261799388 -0.261799388 -0.261799388 0.196349541"
         qvel="78.5398 78.5398 0 0 0 78.5398" ctrl="78.5398 78.2789 49.02"/>
  </keyframe>
</mujoco>
