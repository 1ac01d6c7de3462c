# evvt_mj.trajectory: a recorded simulation, to numpy, CSV and NPZ.
"""A recorded run: columns with their units in their names."""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .fileio import atomic_write

__all__ = ["Trajectory", "COLUMNS"]

#: Column name -> unit and meaning.
COLUMNS = {
    "t_s": "time [s]",
    "crank_deg": "crank angle [crank deg], 2 x ring angle",
    "phase_deg": "cam phase [crank deg], 0 = most retarded stop, advance positive",
    "reference_deg": "phase reference [crank deg] (NaN if none)",
    "ring_speed_rad_s": "ring speed [rad/s] (half crank speed)",
    "carrier_speed_rad_s": "carrier (motor) speed [rad/s]",
    "sun_speed_rad_s": "sun (camshaft) speed [rad/s]",
    "command_deg_s": "carrier speed command [deg/s] (NaN with the governor off)",
    "motor_voltage_v": "motor terminal voltage [V]",
    "motor_current_a": "motor current [A]",
    "cam_torque_nm": "cam torque load on the sun [N m]",
}


@dataclass
class Trajectory:
    """Samples of one run; every array has the same length."""

    data: dict[str, np.ndarray]
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        missing = set(COLUMNS) - set(self.data)
        if missing:
            raise ValueError(f"trajectory: missing columns {sorted(missing)}")
        n = {len(v) for v in self.data.values()}
        if len(n) > 1:
            raise ValueError(f"trajectory: columns differ in length {sorted(n)}")
        self.data = {k: np.asarray(v, dtype=float) for k, v in self.data.items()}

    def __getattr__(self, name):
        try:
            return self.__dict__["data"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __len__(self):
        return len(self.data["t_s"])

    def to_npz(self, path) -> Path:
        """Write all columns (and ``meta`` as JSON) to an .npz, atomically."""
        import json
        return atomic_write(path, lambda f: np.savez(f, **self.data,
                                                _meta=np.array(json.dumps(self.meta))),
                       binary=True)

    def to_csv(self, path) -> Path:
        """Write the columns as CSV with a header row, atomically."""
        cols = list(COLUMNS) + [k for k in self.data if k not in COLUMNS]

        def write(f):
            w = csv.writer(f)
            w.writerow(cols)
            for row in zip(*(self.data[c] for c in cols)):
                w.writerow([repr(float(x)) for x in row])
        return atomic_write(path, write, binary=False)

    @classmethod
    def from_npz(cls, path) -> "Trajectory":
        import json
        with np.load(path) as z:
            data = {k: z[k] for k in z.files if k != "_meta"}
            meta = json.loads(str(z["_meta"])) if "_meta" in z.files else {}
        return cls(data, meta)
