# controllers.units: speed-unit conversions for the bench controllers (59)-(60).
"""Speed units.

The bench plant (56) and its controllers (59) and (60) take the motor speed in
1000 rpm, so the bench gains are in [1000 rpm per crank deg].  This package commands
carrier speed in deg/s, and

    1000 rpm = 1000 rev/min * 360 deg/rev / (60 s/min) = 6000 deg/s,

so a bench law's output is multiplied by :data:`DEG_S_PER_KRPM` = 6000: the
proportional gain 0.08 of eq. (60) becomes 480 deg/s per crank deg.
"""
from __future__ import annotations

__all__ = ["DEG_S_PER_KRPM", "krpm_to_deg_s", "deg_s_to_krpm", "engine_rpm_to_ring_deg_s"]

#: Degrees per second in one 1000 rpm [deg/s per 1000 rpm].
DEG_S_PER_KRPM = 1000.0 * 360.0 / 60.0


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
