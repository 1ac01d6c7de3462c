"""Oil viscosity (ASTM D341) against the worked numbers of shared/notes/oil.md (1 %)."""

import numpy as np
import pytest

from evvt_mj.physics import oil


@pytest.mark.parametrize(
    "grade, temp, mpas, rel",
    [
        ("5W-20", 25.0, 82.8, 6e-3),
        ("5W-20", 90.0, 8.4, 0.01),
        ("5W-20", -10.0, 864.0, 9e-3),
        ("SAE 30", 25.0, 212.0, 0.01),
        ("SAE 30", 90.0, 12.8, 0.01),
        ("SAE 30", -10.0, 4326.0, 1.2e-3),
    ],
)
def test_worked_numbers(grade, temp, mpas, rel):
    """Against the worked numbers of the oil notes (Walther x linear density).  Measured
    relative differences 5.9e-4, 6.1e-3, 8.7e-4, 1.5e-3, 2.6e-3, 4.0e-5; bars 10x those,
    but no wider than the former 1 % (8.4 is printed to 2 digits, +-6e-3) and no
    narrower than the printing of the figure (4326: +-1.2e-4)."""
    assert oil.dynamic_viscosity(grade, temp) * 1e3 == pytest.approx(mpas, rel=rel)


def test_grade_table_points_are_reproduced():
    for name, g in oil.GRADES.items():
        assert oil.kinematic_viscosity(name, 40.0) == pytest.approx(g.kv40, rel=1e-9)
        assert oil.kinematic_viscosity(name, 100.0) == pytest.approx(g.kv100, rel=1e-9)


def test_ratio_at_25c():
    r = oil.dynamic_viscosity("SAE 30", 25.0) / oil.dynamic_viscosity("5W-20", 25.0)
    assert r == pytest.approx(2.56, rel=0.01)


def test_petroff_units_and_scaling():
    b = oil.petroff_damping(0.1, 0.01, 0.01, 1e-5)  # Pa s, m, m, m
    assert b == pytest.approx(2 * 3.141592653589793 * 0.1 * 1e-6 * 0.01 / 1e-5)
    assert oil.petroff_damping(0.2, 0.01, 0.01, 1e-5) == pytest.approx(2 * b)
    with pytest.raises(ValueError, match="clearance"):
        oil.petroff_damping(0.1, 0.01, 0.01, 0.0)


def test_unknown_grade():
    with pytest.raises(ValueError, match="unknown oil grade"):
        oil.dynamic_viscosity("SAE 99", 25.0)


def test_kinematic_viscosity_solves_walther_to_rounding():
    """ASTM D341: Z(nu) = nu + 0.7 + exp(-1.47 - 1.84 nu - 0.51 nu^2) equals
    10**10**(A - B log10 T) at the returned nu, to rounding, from -40 to 160 deg C
    (measured: relative residual <= 2.2e-16)."""
    t = np.linspace(-40.0, 160.0, 81)
    for name in oil.GRADES:
        a, b = oil.walther_constants(name)
        z = 10.0 ** (10.0 ** (a - b * np.log10(t + 273.15)))
        nu = oil.kinematic_viscosity(name, t)
        zn = nu + 0.7 + np.exp(-1.47 - 1.84 * nu - 0.51 * nu * nu)
        assert np.max(np.abs(zn / z - 1.0)) < 2e-15, name
        assert np.all(np.diff(nu) < 0), name  # thinner when hotter
