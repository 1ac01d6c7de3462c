# examples/controllers/bang.py: a controller of your own, for `evvt simulate --controller`.
"""A bang-bang phase controller outside the package, named by import path::

    evvt simulate --controller examples.controllers.bang:Bang --plant analytic

(from the repository's root: ``evvt`` finds the module in the current directory).  A
class with no ``__init__`` is built with no arguments and samples at the default 5 ms.
"""

import numpy as np

from controllers import Controller


class Bang(Controller):
    """The ring speed (so the total carrier speed command [deg/s]) plus 30 deg/s towards
    the reference."""

    def update(self, reference_deg, measured_deg, ring_speed_deg_s):
        return ring_speed_deg_s + 30.0 * np.sign(reference_deg - measured_deg)
