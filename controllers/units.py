# controllers.units: speed-unit conversions for the bench controllers (59)-(60).
"""Speed units.

This package commands carrier speed in deg/s.  The paper labels the bench plant (56)
and its controllers (59) and (60) "1000 rpm" per crank deg, but the bench's command
is a PWM frequency proportional to the speed command of the AC drive (Sec. 5), whose
scale the paper does not give.  Read literally,

    1000 rpm = 1000 rev/min * 360 deg/rev / (60 s/min) = 6000 deg/s

(:data:`DEG_S_PER_KRPM`), the gain 0.08 of eq. (60) would be 480 deg/s per crank
deg: about 1000 times more than (56)'s own gain, whose mid-band value, about 36 to 48
crank deg/s per unit, is the kinematics of (5), 6 deg/s of phase per deg/s of
carrier, for a unit of 6 to 8 deg/s.  The bench controllers therefore use
:data:`DEG_S_PER_BENCH_UNIT`, the carrier speed [deg/s] of one bench command unit,
fitted with the bench preset (``evvt_mj.params.bench``; tools/fit_bench_preset.py)
to Table 6 and to (56).
"""

from __future__ import annotations

__all__ = [
    "DEG_S_PER_BENCH_UNIT",
    "DEG_S_PER_KRPM",
    "krpm_to_deg_s",
    "deg_s_to_krpm",
    "engine_rpm_to_ring_deg_s",
]

#: Degrees per second in one 1000 rpm [deg/s per 1000 rpm] (the literal reading).
DEG_S_PER_KRPM = 1000.0 * 360.0 / 60.0

#: Carrier speed of one bench command unit [deg/s per unit] (the unit of (56), (59)
#: and (60)); fitted with the bench preset by tools/fit_bench_preset.py.
DEG_S_PER_BENCH_UNIT = 8.0904


def krpm_to_deg_s(x):
    """Convert a speed (or a gain per unit of anything) from 1000 rpm to deg/s.

    Parameters
    ----------
    x : float or numpy.ndarray
        Speed [1000 rpm] (or a gain [1000 rpm per unit]).

    Returns
    -------
    float or numpy.ndarray
        ``x * DEG_S_PER_KRPM`` [deg/s] (or [deg/s per unit]).
    """
    return x * DEG_S_PER_KRPM


def deg_s_to_krpm(x):
    """Convert a speed from deg/s to 1000 rpm (inverse of :func:`krpm_to_deg_s`).

    Parameters
    ----------
    x : float or numpy.ndarray
        Speed [deg/s].

    Returns
    -------
    float or numpy.ndarray
        ``x / DEG_S_PER_KRPM`` [1000 rpm].
    """
    return x / DEG_S_PER_KRPM


def engine_rpm_to_ring_deg_s(engine_rpm):
    """Ring-gear speed for an engine speed: half crank speed (Sec. 2.1).

    Parameters
    ----------
    engine_rpm : float or numpy.ndarray
        Crankshaft speed [rpm].

    Returns
    -------
    float or numpy.ndarray
        Ring speed [deg/s] = engine_rpm * 360 / 60 / 2 (4500 deg/s at 1500 rpm).
    """
    return engine_rpm * (360.0 / 60.0) / 2.0
