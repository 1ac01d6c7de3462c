# controllers: EVVT phase controllers (PD, feedforward, OCC), free of MuJoCo.
"""Controllers for the EVVT cam phase.  They depend on numpy, scipy and python-control
only, never on MuJoCo.  The controllers themselves arrive with the closed-loop issue;
this package exists now so that the layout is fixed."""
__all__: list[str] = []
