# evvt_mj.studies.benchdata: the paper's bench numbers (Sec. 5-7, Tables 5-6, eqs. (56)-(60)).
"""The bench's published numbers, restated once (Sec. 5-7).

The fit of the bench preset, the tests and the bench report all read them from here.
Units are the paper's: crank degrees for phase, rpm for engine speed, and the bench's
command unit (labelled "1000 rpm" in the paper; see ``controllers.units``).
"""

from __future__ import annotations

import control as ct
import numpy as np

__all__ = [
    "NUM_56",
    "DEN_56",
    "CP_57",
    "gevvt_56",
    "TABLE5",
    "TABLE6_HZ",
    "TABLE6",
    "table6_columns",
    "RISE_TIMES_S",
    "SATURATION_UNITS",
    "HALF_ENGINE_RPM_1500",
]

#: Eq. (56): Gevvt(s) = N/D [crank deg per bench unit], descending powers of s.
NUM_56 = (-9.7, 139.0, 5760.0, 5785.0)
DEN_56 = (1.0, 12.2, 159.0, -62.0, 11.0)
#: Eq. (57): the printed output row of (56)'s companion form (rounded differently).
CP_57 = (-9.6, 139.9, 5756.0, 5783.0)


def gevvt_56() -> ct.TransferFunction:
    """Eq. (56) as a transfer function [crank deg per bench unit]."""
    return ct.tf(list(NUM_56), list(DEN_56))


#: Table 5: identification experiments.
TABLE5 = {
    1000: {
        "input_sample_s": 0.005,
        "output_sample_s": 0.030,
        "prbs_order": 13,
        "length_s": 81.88,
        "markov": 100,
        "order": 4,
    },
    1500: {
        "input_sample_s": 0.005,
        "output_sample_s": 0.020,
        "prbs_order": 13,
        "length_s": 81.88,
        "markov": 100,
        "order": 4,
    },
}

#: Table 6 frequencies [Hz].
TABLE6_HZ = (0.01, 0.1, 0.2, 0.4, 0.8, 1.0, 1.5, 2.0)
#: Table 6: closed-loop magnitude [-] and phase lag [deg] per (rpm, controller), by row of
#: TABLE6_HZ; controllers "P" = (60), "OCC" = (59).
TABLE6 = {
    (1000, "P"): {
        "mag": (1, 0.98, 0.97, 0.95, 1.18, 1.33, 1.05, 0.70),
        "lag_deg": (6, 21, 30, 46, 74, 94, 161, 202),
    },
    (1000, "OCC"): {
        "mag": (1, 0.98, 0.96, 0.97, 1.18, 1.35, 1.04, 0.72),
        "lag_deg": (5, 16, 19, 30, 49, 58, 108, 137),
    },
    (1500, "P"): {
        "mag": (1, 0.97, 0.95, 0.93, 0.96, 0.95, 0.82, 0.60),
        "lag_deg": (4, 21, 33, 50, 66, 87, 119, 144),
    },
    (1500, "OCC"): {
        "mag": (1, 0.97, 0.96, 0.95, 1.02, 0.98, 0.78, 0.61),
        "lag_deg": (4, 9, 19, 21, 46, 58, 91, 115),
    },
}


def table6_columns():
    """(rpm, controller, magnitudes array, lags array [deg]) for each column pair."""
    return [
        (rpm, c, np.array(v["mag"], float), np.array(v["lag_deg"], float))
        for (rpm, c), v in TABLE6.items()
    ]


#: Sec. 7.4: 10-90 % rise times [s], 20 deg advance step, 1500 rpm, 25 C, OCC (59).
RISE_TIMES_S = {"5W-20": 0.30, "SAE 30": 0.48}
#: Sec. 7.4 / Fig. 15: the motor speed saturated this many "units" above half engine
#: speed (normalised, from the drive's PWM frequency; the unit is not given).
SATURATION_UNITS = {"5W-20": 50.0, "SAE 30": 30.0}
#: Half engine speed at 1500 rpm [rpm]: the ring speed of Fig. 15.
HALF_ENGINE_RPM_1500 = 750.0
