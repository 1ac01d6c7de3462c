# evvt_mj.params: the typed, validated parameter object of the EVVT model.
"""Parameters of the EVVT model, grouped by part, every field with its unit.

All values are SI inside (metres, kilograms, seconds, radians, volts, ohms) unless a
field's name says otherwise (``*_deg`` crank degrees, ``*_rpm``, ``*_c`` deg Celsius).
Each group is a frozen dataclass that validates itself on construction and raises a
:class:`ValueError` naming the field, the value and the rule; nothing is built from an
invalid parameter set.  The presets built from these groups (:func:`evvt_mj.presets.paper`,
:func:`evvt_mj.presets.bench`) live in :mod:`evvt_mj.presets`: they are solved from
the analytic twin, which itself reads these groups.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace

from ._validation import fail as _fail, integer as _integer, nonneg as _nonneg
from ._validation import positive as _positive, typed as _typed

__all__ = [
    "GearParams", "MotorParams", "GovernorParams", "EngineParams", "BeltParams", "CamLoadParams",
    "OilParams", "SolverParams", "SensorParams", "EVVTParams",
]

STEEL_DENSITY = 7850.0  # kg/m^3



@dataclass(frozen=True)
class GearParams:
    """Planetary gear set (Sec. 2.1, Table 1, eq. (6)).

    Parameters
    ----------
    sun_teeth, ring_teeth, planet_teeth : int
        Teeth counts ns, nr, np [-].  Assembly needs nr = ns + 2 np (eq. (6) with a
        common module); equal planet spacing needs (ns + nr) / n_planets integer.
    n_planets : int
        Number of planets N [-] (the paper's analysis uses one "without loss of
        generality"; the nominal unit has three).
    module : float
        Gear module m [m]; pitch radius r = m n / 2.
    face_width : float
        Face width of every gear [m] (sets the disc masses).
    density : float
        Material density [kg/m^3] from which the gear inertias follow (solid discs;
        the ring an annulus 2 m deep; the carrier a plate of radius rs + 2 rp).
    carrier_thickness : float
        Carrier plate thickness [m].
    pressure_angle_deg : float
        Pressure angle theta [deg] of eqs. (8)-(11); tooth normal force =
        tangential force / cos(theta).
    phasing_range_deg : float
        Mechanical phasing range [crank deg] between the end stops (45 on the bench).
    """

    sun_teeth: int = 30
    ring_teeth: int = 60
    planet_teeth: int = 15
    n_planets: int = 3
    module: float = 1.5e-3
    face_width: float = 8e-3
    density: float = STEEL_DENSITY
    carrier_thickness: float = 4e-3
    pressure_angle_deg: float = 20.0
    phasing_range_deg: float = 45.0

    def __post_init__(self):
        s = "gears"
        _integer(s, self, "sun_teeth", 4)
        _integer(s, self, "planet_teeth", 4)
        _integer(s, self, "ring_teeth", 12)
        _integer(s, self, "n_planets", 1)
        _positive(s, self, "module", "face_width", "density", "carrier_thickness",
                  "phasing_range_deg")
        if self.ring_teeth != self.sun_teeth + 2 * self.planet_teeth:
            _fail(s, "ring_teeth", self.ring_teeth,
                  "assembly condition nr = ns + 2 np requires "
                  f"{self.sun_teeth + 2 * self.planet_teeth}")
        if (self.sun_teeth + self.ring_teeth) % self.n_planets:
            _fail(s, "n_planets", self.n_planets,
                  f"equal planet spacing needs (ns + nr) / N integer; ns + nr = "
                  f"{self.sun_teeth + self.ring_teeth}")
        if self.n_planets > 1:
            # neighbouring planets must not overlap: 2 a sin(pi/N) > 2 (rp + m)
            a = self.centre_distance
            if 2 * a * math.sin(math.pi / self.n_planets) <= 2 * (self.planet_radius + self.module):
                _fail(s, "n_planets", self.n_planets,
                      "neighbouring planets would overlap (2 a sin(pi/N) <= 2 (rp + m))")
        if not 0 < self.pressure_angle_deg < 45:
            _fail(s, "pressure_angle_deg", self.pressure_angle_deg, "must be in (0, 45) deg")
        if self.phasing_range_deg >= 180:
            _fail(s, "phasing_range_deg", self.phasing_range_deg, "must be < 180 crank deg")

    # -- geometry, eq. (6) --------------------------------------------------
    @property
    def sun_radius(self) -> float:
        """Sun pitch radius rs [m]."""
        return self.module * self.sun_teeth / 2

    @property
    def planet_radius(self) -> float:
        """Planet pitch radius rp [m]."""
        return self.module * self.planet_teeth / 2

    @property
    def ring_radius(self) -> float:
        """Ring pitch radius rr [m] (= rs + 2 rp by the assembly condition)."""
        return self.module * self.ring_teeth / 2

    @property
    def centre_distance(self) -> float:
        """Sun-to-planet centre distance a = rs + rp [m]."""
        return self.sun_radius + self.planet_radius

    # -- mass properties -----------------------------------------------------
    def _disc(self, r, w):
        m = self.density * math.pi * r * r * w
        return m, 0.5 * m * r * r, m * (3 * r * r + w * w) / 12

    @property
    def sun_mass_props(self):
        """(mass [kg], axial inertia [kg m^2], transverse inertia [kg m^2]) of the sun."""
        return self._disc(self.sun_radius, self.face_width)

    @property
    def planet_mass_props(self):
        """(mass, axial, transverse inertia) of one planet (Jp of eq. (10))."""
        return self._disc(self.planet_radius, self.face_width)

    @property
    def carrier_mass_props(self):
        """(mass, axial, transverse inertia) of the carrier plate, pins excluded."""
        return self._disc(self.sun_radius + 2 * self.planet_radius, self.carrier_thickness)

    @property
    def ring_mass_props(self):
        """(mass, axial, transverse inertia) of the ring: annulus rr .. rr + 2 m."""
        ri, ro, w = self.ring_radius, self.ring_radius + 2 * self.module, self.face_width
        m = self.density * math.pi * (ro * ro - ri * ri) * w
        return m, 0.5 * m * (ro * ro + ri * ri), m * (3 * (ro * ro + ri * ri) + w * w) / 12

    @property
    def k(self) -> float:
        """Gear-ratio factor k = (nr + ns) / ns of eq. (14) [-]."""
        return (self.ring_teeth + self.sun_teeth) / self.sun_teeth


@dataclass(frozen=True)
class MotorParams:
    """EVVT DC motor driving the carrier (eqs. (15)-(20)).

    Parameters
    ----------
    resistance : float
        Armature resistance Rm [Ohm].
    torque_constant : float
        Torque constant Ks = back-EMF constant Km [N m/A = V s/rad].
    inductance : float
        Armature inductance Lm [H]; 0 gives the approximation of (19)-(20) used by (33).
    rotor_inertia : float
        Motor rotor inertia [kg m^2], the carrier joint's armature.
    damping : float
        Viscous damping of the motor bearings on the absolute carrier speed [N m s/rad].
    voltage_limit : float
        Supply voltage limit [V] of the drive (the governor's output saturates here); up
        to ``voltage_limit_rpm`` if ``voltage_limit_slope`` is not 0.
    voltage_limit_slope : float
        Rise of the drive's voltage limit with the ring speed above ``voltage_limit_rpm``
        [V per rad/s]: at ring speed wr the limit is voltage_limit + voltage_limit_slope
        max(0, |wr| - wr_ref), wr_ref the ring speed at ``voltage_limit_rpm``.  0 (the
        default) is a fixed supply (the bench preset uses it to keep its headroom over the
        hold voltage at high engine speed).
    voltage_limit_rpm : float
        Engine speed [rpm] above which the limit rises (see ``voltage_limit_slope``).
    """

    resistance: float = 7.4074e-4
    torque_constant: float = 0.02
    inductance: float = 0.0
    rotor_inertia: float = 0.1194
    damping: float = 0.046
    voltage_limit: float = 12.0
    voltage_limit_slope: float = 0.0
    voltage_limit_rpm: float = 0.0

    def __post_init__(self):
        s = "motor"
        _positive(s, self, "resistance", "torque_constant", "voltage_limit", "rotor_inertia")
        _nonneg(s, self, "inductance", "damping", "voltage_limit_slope", "voltage_limit_rpm")

    def drive_voltage_limit(self, ring_speed_rad_s: float) -> float:
        """The drive's voltage limit [V] at a ring speed [rad/s] (half crank speed)."""
        above = abs(ring_speed_rad_s) - self.voltage_limit_rpm * math.pi / 60.0
        return self.voltage_limit + self.voltage_limit_slope * max(0.0, above)


@dataclass(frozen=True)
class GovernorParams:
    """Local motor speed governor, eq. (35): Kmotor(s) = kp + ki/s + kd s / (tau s + 1).

    It acts on the carrier speed error [rad/s] and outputs the motor voltage [V].

    Parameters
    ----------
    enabled : bool
        False: no governor; the motor is commanded by voltage directly (as in (18)).
    kp : float
        Proportional gain [V per rad/s].
    ki : float
        Integral gain [V per rad].
    kd : float
        Derivative gain [V per rad/s^2].
    derivative_tau : float
        Derivative filter time constant [s].
    anti_windup : bool
        Stop integrating while the voltage is saturated in the direction of the error
        (not in the paper, which never saturates; matters for the oil study).
    """

    enabled: bool = True
    kp: float = 1.0
    ki: float = 0.1
    kd: float = 0.05
    derivative_tau: float = 0.01
    anti_windup: bool = True

    def __post_init__(self):
        s = "governor"
        _positive(s, self, "derivative_tau")
        _nonneg(s, self, "kp", "ki", "kd")
        if self.kp + self.kd / self.derivative_tau <= 0:
            _fail(s, "kp", self.kp, "kp + kd/derivative_tau must be > 0")


@dataclass(frozen=True)
class EngineParams:
    """Crank drive of the ring (Sec. 2.1): the ring turns at half crank speed.

    Parameters
    ----------
    rpm : float
        Default engine speed [rpm].
    ring_servo_gain : float
        Gain of the velocity servo that holds the ring speed [N m s/rad].
    ring_armature : float
        Inertia of the ring's drive [kg m^2] (the crank train seen at the cam pulley).

    The paper's ring follows the crank exactly.  The defaults (1e7 N m s/rad on
    1000 kg m^2: time constant 1e-4 s) make the ring that rigid: the cam torque's reaction
    moves its speed by about 3e-7 rad/s.  The former 1e4 on 1 kg m^2 (the same time
    constant) let the ring give way by 3e-4 rad/s, which moved the phase after 1 s at
    600 rpm by 0.045 crank deg, and its step-to-step jitter under the gear constraints
    was a first-order error in dt (MuJoCo applies the servo's implicit damping after the
    constraint solve).  A compliant belt drive is a separate model (not the ring servo).
    """

    rpm: float = 1500.0
    ring_servo_gain: float = 1e7
    ring_armature: float = 1e3

    def __post_init__(self):
        s = "engine"
        _positive(s, self, "rpm", "ring_servo_gain", "ring_armature")
        if self.rpm > 20000:
            _fail(s, "rpm", self.rpm, "must be <= 20000 rpm")


@dataclass(frozen=True)
class BeltParams:
    """Timing belt (or chain) between the crank drive and the ring (beyond the paper,
    whose ring follows the crank exactly, Sec. 2.3).

    Parameters
    ----------
    stiffness : float
        Torsional stiffness of the belt drive seen at the cam pulley (the ring)
        [N m/rad, per cam radian]; 0 (the default) is a rigid drive: the ring itself is
        driven, exactly the paper's model.  With a belt a crank body (the crank drive
        seen at the cam pulley: ``engine.ring_armature``, ``engine.ring_servo_gain``)
        turns at half crank speed and the ring follows it through this spring.
    damping : float
        Viscous damping of the belt [N m s/rad]; needs a stiffness.

    A timing belt of EA 1e5-3e5 N with a 0.3 m span on a 60 mm cam pulley radius gives
    k = EA r^2 / L, about 1200-3600 N m/rad per span.  The ring's torsional mode on the belt (see
    :func:`evvt_mj.drivetrain.belt_mode`) must be resolved by the physics step: the
    simulator refuses dt above 0.5 / omega (:func:`evvt_mj.drivetrain.belt_max_timestep`).
    """

    stiffness: float = 0.0
    damping: float = 0.0

    def __post_init__(self):
        s = "belt"
        _nonneg(s, self, "stiffness", "damping")
        if self.damping > 0 and self.stiffness == 0:
            _fail(s, "damping", self.damping, "a belt damping needs a belt stiffness > 0 "
                  "(stiffness 0 is the rigid drive)")

    @property
    def rigid(self) -> bool:
        """True when the ring is driven directly (stiffness 0)."""
        return self.stiffness == 0.0


@dataclass(frozen=True)
class CamLoadParams:
    """Cam torque load on the sun (Fig. 5): friction + cam-profile sinusoid + valve-spring
    preload steps per valve event, N cylinders 720/N crank deg apart, intake and exhaust.

    Defaults are engineering estimates for a passenger-car camshaft, derived in
    ``evvt_mj/camtorque.py`` (valve-spring preload about 250 N, lift about 10 mm over a
    120 cam-deg lobe, camshaft friction about 1 N m); not measured values.

    Parameters
    ----------
    enabled : bool
        Apply the cam load.
    n_cylinders : int
        Number of cylinders [-], firing 720/N crank deg apart.
    friction_torque : float
        Constant friction torque of the whole camshaft [N m].
    lobe_amplitude : float
        Amplitude of the sinusoid across one valve event [N m].
    preload_torque : float
        Valve-spring preload torque step [N m]: +P while the valve opens, -P while it
        closes.
    lobe_duration_deg : float
        Valve-event duration [crank deg].
    intake_centre_deg, exhaust_centre_deg : float
        Lobe centre lines [crank deg after cylinder 1 firing TDC, camshaft at phase 0].
    valves_intake, valves_exhaust : int
        Valves per cylinder actuated by each lobe's event on this camshaft [-].
    """

    enabled: bool = True
    n_cylinders: int = 4
    friction_torque: float = 1.0
    lobe_amplitude: float = 2.5
    preload_torque: float = 2.0
    lobe_duration_deg: float = 240.0
    intake_centre_deg: float = 470.0
    exhaust_centre_deg: float = 250.0
    valves_intake: int = 1
    valves_exhaust: int = 1

    def __post_init__(self):
        s = "cam"
        _integer(s, self, "n_cylinders", 1)
        _integer(s, self, "valves_intake", 0)
        _integer(s, self, "valves_exhaust", 0)
        _nonneg(s, self, "friction_torque", "lobe_amplitude", "preload_torque")
        _positive(s, self, "lobe_duration_deg")
        if self.lobe_duration_deg >= 720:
            _fail(s, "lobe_duration_deg", self.lobe_duration_deg, "must be < 720 crank deg")
        if 2 * self.n_cylinders * max(self.valves_intake, self.valves_exhaust) > 64:
            _fail(s, "n_cylinders", self.n_cylinders, "at most 64 valve events per cycle")


@dataclass(frozen=True)
class OilParams:
    """Engine oil in the gear set (Sec. 7.4; ``evvt_mj.oil``).

    The viscosity follows from grade and temperature (ASTM D341); each oil film is a
    journal bearing whose Petroff damping b = 2 pi mu r^3 L / c acts on the relative
    motion across it: planet pins (planet vs carrier), camshaft nose in the ring hub
    (sun vs ring), carrier bearing in the ring (carrier vs ring).

    Parameters
    ----------
    enabled : bool
        Apply the oil damping.
    grade : str
        Oil grade, a key of ``evvt_mj.oil.GRADES``.
    temperature_c : float
        Oil temperature [deg C].
    pin_radius, pin_length, pin_clearance : float
        Planet pin journal [m].
    sun_radius, sun_length, sun_clearance : float
        Camshaft-nose journal in the ring hub [m].
    carrier_radius, carrier_length, carrier_clearance : float
        Carrier journal in the ring [m].
    drag_scale : float
        Multiplier on every Petroff coefficient [-] (the bench calibration).
    """

    enabled: bool = True
    grade: str = "5W-20"
    temperature_c: float = 25.0
    pin_radius: float = 4e-3
    pin_length: float = 8e-3
    pin_clearance: float = 10e-6
    sun_radius: float = 20e-3
    sun_length: float = 10e-3
    sun_clearance: float = 30e-6
    carrier_radius: float = 10e-3
    carrier_length: float = 8e-3
    carrier_clearance: float = 20e-6
    drag_scale: float = 1.0

    def __post_init__(self):
        from .oil import GRADES
        s = "oil"
        if self.grade not in GRADES:
            _fail(s, "grade", self.grade, f"must be one of {sorted(GRADES)}")
        _positive(s, self, "pin_radius", "pin_length", "pin_clearance", "sun_radius",
                  "sun_length", "sun_clearance", "carrier_radius", "carrier_length",
                  "carrier_clearance")
        _nonneg(s, self, "drag_scale")
        if not -40 <= self.temperature_c <= 200:
            _fail(s, "temperature_c", self.temperature_c,
                  "must be within -40 .. 200 deg C (range of ASTM D341 use here)")


@dataclass(frozen=True)
class SolverParams:
    """MuJoCo solver settings.

    Parameters
    ----------
    timestep : float
        Physics step dt [s]; 5e-5 from the convergence study
        (scripts/timestep_envelope.py: halving dt moves the phase after 1 s by at most
        1.3e-3 crank deg at every point of both presets' grid, 600-6000 rpm, oil
        -20/25/110 C, open and closed loop, and 4.2e-3 where the bench's sensor quantiser
        flips; at 1e-4 by at most 4.8e-3).  What keeps it at 5e-5: at 1e-4 the
        `evvt validate` row eq. (1) Willis with the cam load at 600 rpm fails (1.23e-4 of
        1e-4: the soft meshes, solref 2 dt, let the preload steps through as a brief
        slip).  Upper bound :func:`evvt_mj.governor.max_timestep` (3.7e-4 s on the paper
        preset), checked when a simulator is made.
    mesh_timeconst : float
        solref time constant of the gear-mesh equalities [s]; 0 means 2 dt (the
        refsafe floor).
    mesh_impedance : float
        solimp dmin = dmax of the mesh equalities [-], in (0, 1).
    stop_timeconst : float
        solref time constant of the end stops [s]; 0 means 2 dt.
    iterations : int
        Newton iterations per step.
    """

    timestep: float = 5e-5
    mesh_timeconst: float = 0.0
    mesh_impedance: float = 0.9999
    stop_timeconst: float = 0.0
    iterations: int = 50

    def __post_init__(self):
        s = "solver"
        _positive(s, self, "timestep")
        _nonneg(s, self, "mesh_timeconst", "stop_timeconst")
        if self.timestep > 5e-3:
            _fail(s, "timestep", self.timestep, "must be <= 5e-3 s (the 5 ms control period)")
        if not 0 < self.mesh_impedance < 1:
            _fail(s, "mesh_impedance", self.mesh_impedance, "must be in (0, 1)")
        _integer(s, self, "iterations", 1)


@dataclass(frozen=True)
class SensorParams:
    """Cam position sensor (Sec. 5 and 4): a hall sensor reading an N-slot disc on the
    camshaft.  A measurement is taken when a slot passes (an event in camshaft angle,
    located inside the physics step), so the feedback rate is N per engine cycle at any
    speed; its value is the cam phase at that instant, quantised by the crank encoder.

    Parameters
    ----------
    slots : int
        Slots on the disc = measurements per engine cycle [-] (the paper: 4; Table 3:
        8 and 16).
    resolution_deg : float
        Quantisation step [crank deg] (the bench: 1/64); 0 disables quantisation.
    offset_deg : float
        Alignment of the first measurement: the crank angle [crank deg] after the start
        of a run at which slot 0 passes if the phase stays at its initial value; later
        slots follow every 720/slots crank deg of camshaft angle.  The start of a run is
        crank angle 0, and the references of :mod:`evvt_mj.references` begin on whole
        engine cycles, so this is also the alignment relative to a transition.
    noise_deg : float
        Standard deviation of Gaussian measurement noise [crank deg] added before
        quantisation; 0 = none.
    seed : int
        Seed of the noise generator (numpy's default_rng), reset with every run.
    """

    slots: int = 4
    resolution_deg: float = 1.0 / 64.0
    offset_deg: float = 0.0
    noise_deg: float = 0.0
    seed: int = 0

    def __post_init__(self):
        s = "sensor"
        _integer(s, self, "slots", 1)
        if self.slots > 64:
            _fail(s, "slots", self.slots, "must be <= 64 (the C event ring holds 64 events)")
        _nonneg(s, self, "resolution_deg", "noise_deg")
        if not (isinstance(self.offset_deg, (int, float)) and math.isfinite(self.offset_deg)):
            _fail(s, "offset_deg", self.offset_deg, "must be a finite number")
        _integer(s, self, "seed", 0)

    @property
    def pitch_deg(self) -> float:
        """Camshaft angle between slots [crank deg] = 720 / slots."""
        return 720.0 / self.slots


@dataclass(frozen=True)
class EVVTParams:
    """All parameters of one EVVT model; see :func:`evvt_mj.presets.paper` for the nominal preset."""

    gears: GearParams = field(default_factory=GearParams)
    motor: MotorParams = field(default_factory=MotorParams)
    governor: GovernorParams = field(default_factory=GovernorParams)
    engine: EngineParams = field(default_factory=EngineParams)
    cam: CamLoadParams = field(default_factory=CamLoadParams)
    oil: OilParams = field(default_factory=OilParams)
    solver: SolverParams = field(default_factory=SolverParams)
    sensor: SensorParams = field(default_factory=SensorParams)
    belt: BeltParams = field(default_factory=BeltParams)

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, _GROUPS[f.name]):
                _fail("params", f.name, v, f"must be a {_GROUPS[f.name].__name__}")

    def replace(self, **groups) -> "EVVTParams":
        """Copy with whole groups, or fields as ``group__field=value``, replaced.

        >>> p = paper().replace(gears__n_planets=1, oil__temperature_c=90.0)
        """
        plain = {k: v for k, v in groups.items() if "__" not in k}
        nested: dict[str, dict] = {}
        for k, v in groups.items():
            if "__" in k:
                g, f = k.split("__", 1)
                nested.setdefault(g, {})[f] = v
        for g, kw in nested.items():
            if g not in _GROUPS:
                raise ValueError(f"params.{g}: unknown parameter group; one of {sorted(_GROUPS)}")
            base = plain.get(g, getattr(self, g))
            names = {f.name for f in fields(base)}
            for f in kw:
                if f not in names:
                    raise ValueError(f"{g}.{f}: unknown field; one of {sorted(names)}")
            plain[g] = replace(base, **kw)
        return dataclasses.replace(self, **plain)

    def as_dict(self) -> dict:
        """Nested plain dict of every field (for JSON reports)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d) -> "EVVTParams":
        """The inverse of :meth:`as_dict`: ``{group: {field: value}}`` -> EVVTParams.

        Groups and fields left out take the dataclass defaults (not a preset's: use
        ``preset.as_dict()`` updated with the changes, or :meth:`replace`, for that).
        Each value must have its field's type (an integer is accepted for a float field
        and converted); the groups then validate themselves as usual.

        Parameters
        ----------
        d : mapping
            Nested mapping as written by :meth:`as_dict` (e.g. a run's JSON
            ``params``, or ``Trajectory.meta["params"]``).

        Returns
        -------
        EVVTParams

        Raises
        ------
        ValueError
            An unknown group (``params.group: unknown parameter group; one of [...]``) or
            field (``group.field: unknown field; one of [...]``), a value of the wrong
            type, or a value its group rejects.

        Examples
        --------
        >>> EVVTParams.from_dict(bench().as_dict()) == bench()
        True
        """
        if not isinstance(d, Mapping):
            raise ValueError(f"params = {d!r}: must be a mapping of groups")
        groups = {}
        for g, values in d.items():
            if g not in _GROUPS:
                raise ValueError(f"params.{g}: unknown parameter group; one of {sorted(_GROUPS)}")
            if not isinstance(values, Mapping):
                raise ValueError(f"params.{g} = {values!r}: must be a mapping of fields")
            known = {f.name: f for f in fields(_GROUPS[g])}
            kw = {}
            for name, v in values.items():
                if name not in known:
                    raise ValueError(f"{g}.{name}: unknown field; one of {sorted(known)}")
                kw[name] = _typed(g, known[name], v)
            groups[g] = _GROUPS[g](**kw)
        return cls(**groups)


_GROUPS = {"gears": GearParams, "motor": MotorParams, "governor": GovernorParams,
           "engine": EngineParams, "cam": CamLoadParams, "oil": OilParams,
           "solver": SolverParams, "sensor": SensorParams, "belt": BeltParams}
