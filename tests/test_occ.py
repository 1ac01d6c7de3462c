"""Tests of controllers.occ (OCC synthesis by LQG iteration) and evvt_mj.studies.occstudy.

Closed-form LQG cases (scalar plants in continuous and discrete time, the double
integrator), covariance against an independent Kronecker-product solve, the LQG cost
identity, OCC constraint satisfaction and KKT conditions, an inactive constraint,
infeasibility, input validation, and the reproduction of the paper's K(s) (42) / (59).
"""

import math
import subprocess
import sys
from pathlib import Path

import control as ct
import numpy as np
import pytest
from scipy.optimize import brentq

from controllers.occ import DEFAULT_EXPONENT, OCCError, closed_loop_covariance, lqg, occ_design
from evvt_mj.studies import occstudy

ROOT = Path(__file__).resolve().parents[1]
SQ2 = math.sqrt(2.0)

# double integrator x1' = x2, x2' = u (+ noise at the input), position measured
A_DI = np.array([[0.0, 1.0], [0.0, 0.0]])
B_DI = np.array([[0.0], [1.0]])
DI = ct.ss(A_DI, B_DI, [[1.0, 0.0]], 0)
DI2 = ct.ss(A_DI, B_DI, np.eye(2), 0)  # two performance outputs: position, velocity
T_DI = 0.1
DI_DT = ct.ss([[1.0, T_DI], [0.0, 1.0]], [[T_DI**2 / 2], [T_DI]], [[1.0, 0.0]], 0, T_DI)


@pytest.fixture(scope="module")
def p40():
    return occstudy.paper_plant_40()


@pytest.fixture(scope="module")
def occ40(p40):
    w = occstudy.PAPER_WEIGHTS
    return occ_design(p40, 5.0, w["Wp"], w["V"], w["R"])


def kron_covariance(Acl, Q, discrete):
    """Stationary covariance by vectorisation, independent of the Lyapunov solvers."""
    n = Acl.shape[0]
    eye = np.eye(n)
    if discrete:
        vec = np.linalg.solve(np.eye(n * n) - np.kron(Acl, Acl), Q.ravel())
    else:
        vec = np.linalg.solve(np.kron(Acl, eye) + np.kron(eye, Acl), -Q.ravel())
    return vec.reshape(n, n)


# --- LQG against closed forms ----------------------------------------------------------


def scalar_ct(q, a=0.5, b=2.0, R=0.5, W=2.0, V=0.1):
    """Hand-solved scalar LQG (c = d = 1): gains, Riccati solutions and covariances."""
    P = R * (a + math.sqrt(a * a + b * b * q / R)) / b**2
    G = -b * P / R
    S = V * (a + math.sqrt(a * a + W / V))
    F = S / V
    xhat = F**2 * V / (-2.0 * (a + b * G))
    return dict(P=P, G=G, S=S, F=F, Y=S + xhat, U=G**2 * xhat)


def scalar_dt(q, a=1.2, b=0.5, R=1.0, W=0.5, V=0.2):
    """Hand-solved scalar discrete LQG with the one-step predictor (c = d = 1)."""
    k = R * (1 - a * a) - q * b * b
    P = (-k + math.sqrt(k * k + 4 * b * b * q * R)) / (2 * b * b)
    G = -a * b * P / (R + b * b * P)
    k = V * (1 - a * a) - W
    S = (-k + math.sqrt(k * k + 4 * W * V)) / 2
    F = a * S / (V + S)
    xhat = F**2 * (S + V) / (1 - (a + b * G) ** 2)
    return dict(P=P, G=G, S=S, F=F, Y=S + xhat, U=G**2 * xhat)


def test_scalar_continuous_lqg_matches_hand_solution():
    plant = ct.ss([[0.5]], [[2.0]], [[1.0]], 0)
    des = lqg(plant, 3.0, 0.5, 2.0, 0.1, D=[[1.0]])
    ref = scalar_ct(3.0)
    for key in ("P", "G", "S", "F"):
        assert getattr(des, key).item() == pytest.approx(ref[key], rel=1e-10)
    cov = closed_loop_covariance(plant, des.controller_ss, 2.0, 0.1, D=[[1.0]])
    assert cov.Y.item() == pytest.approx(ref["Y"], rel=1e-10)
    assert cov.U.item() == pytest.approx(ref["U"], rel=1e-10)
    # LQG cost identity: q Y + R U = trace(Q S) + trace(P F V F')
    assert 3.0 * cov.Y.item() + 0.5 * cov.U.item() == pytest.approx(des.lqg_cost, rel=1e-10)


def test_scalar_discrete_lqg_matches_hand_solution():
    plant = ct.ss([[1.2]], [[0.5]], [[1.0]], 0, 0.05)
    des = lqg(plant, 2.0, 1.0, 0.5, 0.2, D=[[1.0]])
    ref = scalar_dt(2.0)
    for key in ("P", "G", "S", "F"):
        assert getattr(des, key).item() == pytest.approx(ref[key], rel=1e-10)
    cov = closed_loop_covariance(plant, des.controller_ss, 0.5, 0.2, D=[[1.0]])
    assert cov.Y.item() == pytest.approx(ref["Y"], rel=1e-10)
    assert cov.U.item() == pytest.approx(ref["U"], rel=1e-10)
    assert 2.0 * cov.Y.item() + cov.U.item() == pytest.approx(des.lqg_cost, rel=1e-10)
    assert des.controller_ss.dt == 0.05


def test_double_integrator_lqg_matches_hand_solution():
    q, w, v = 4.0, 1.0, 0.01
    des = lqg(DI, q, 1.0, w, v)
    P = [[SQ2 * q**0.75, q**0.5], [q**0.5, SQ2 * q**0.25]]
    s1, s2, s3 = SQ2 * v**0.75 * w**0.25, math.sqrt(w * v), SQ2 * v**0.25 * w**0.75
    np.testing.assert_allclose(des.P, P, rtol=1e-10)
    np.testing.assert_allclose(des.G, [[-(q**0.5), -SQ2 * q**0.25]], rtol=1e-10)
    np.testing.assert_allclose(des.S, [[s1, s2], [s2, s3]], rtol=1e-10)
    np.testing.assert_allclose(des.F, [[s1 / v], [s2 / v]], rtol=1e-10)
    # sign convention: controller_ss acts on e = r - z, measurement_ss on z
    np.testing.assert_allclose(des.controller_ss.B, -des.F)
    np.testing.assert_allclose(des.measurement_ss.B, des.F)
    np.testing.assert_allclose(des.controller_ss.A, A_DI + B_DI @ des.G - des.F @ [[1.0, 0.0]])


@pytest.mark.parametrize("plant", [DI, DI_DT], ids=["continuous", "discrete"])
def test_covariance_matches_kronecker_solution(plant):
    des = lqg(plant, 2.0, 1.0, 1.0, 0.01)
    cov = closed_loop_covariance(plant, des.controller_ss, 1.0, 0.01)
    Dcl = np.block(
        [[B_DI if plant.dt == 0 else plant.B, np.zeros((2, 1))], [np.zeros((2, 1)), des.F]]
    )
    X = kron_covariance(cov.A_cl, Dcl @ np.diag([1.0, 0.01]) @ Dcl.T, bool(plant.dt))
    np.testing.assert_allclose(cov.X, X, rtol=1e-8, atol=1e-12)
    same = closed_loop_covariance(plant, des.measurement_ss, 1.0, 0.01, feedback="measurement")
    np.testing.assert_allclose(same.X, cov.X, rtol=1e-12)
    assert 2.0 * cov.Y.item() + cov.U.item() == pytest.approx(des.lqg_cost, rel=1e-9)


# --- OCC: constraints, KKT, closed forms -------------------------------------------------


def test_occ_scalar_continuous_hits_the_bound_at_the_hand_solved_q():
    plant = ct.ss([[0.5]], [[2.0]], [[1.0]], 0)
    res = occ_design(plant, 0.6, 2.0, 0.1, 0.5, D=[[1.0]], tol=1e-9)
    q = brentq(lambda x: scalar_ct(x)["Y"] - 0.6, 1e-6, 1e6, xtol=1e-14, rtol=1e-14)
    assert res.converged and res.status == "converged"
    assert res.q[0] == pytest.approx(q, rel=1e-6)
    assert res.U.item() == pytest.approx(scalar_ct(q)["U"], rel=1e-6)


def test_occ_paper_plant_constraint_active_and_lqg(p40, occ40):
    w = occstudy.PAPER_WEIGHTS
    res = occ40
    assert res.converged and res.status == "converged", res.message
    assert res.Y[0] <= 5.0 * (1 + 1e-4) and abs(res.Y[0] / 5.0 - 1) <= 1e-4
    assert res.q[0] > 0
    assert len(res.history) == res.iterations <= 30
    # the returned controller is the LQG for Q = diag(q)
    des = lqg(p40, res.q, w["R"], w["Wp"], w["V"])
    np.testing.assert_allclose(res.controller_ss.A, des.controller_ss.A, rtol=1e-12)
    np.testing.assert_allclose(res.controller_ss.B, des.controller_ss.B, rtol=1e-12)
    np.testing.assert_allclose(res.controller_ss.C, des.controller_ss.C, rtol=1e-12)
    assert res.J == pytest.approx(res.U.item())
    # paper convention: positive gain from the error to the command, stable controller
    assert np.real(res.controller_tf(0.0)) > 0
    assert np.all(np.real(ct.poles(res.controller_ss)) < 0)
    with pytest.raises(ValueError):
        res.q[0] = 1.0  # frozen arrays


def test_occ_kkt_stationarity_paper_plant(p40, occ40):
    """q >= 0, complementary slackness, and no cheaper feasible LQG or nearby controller."""
    w = occstudy.PAPER_WEIGHTS
    res, q = occ40, float(occ40.q[0])
    assert q >= 0 and abs(q * (res.Y[0] - 5.0)) <= 1e-4 * q * 5.0
    for factor, feasible in ((1.02, True), (0.98, False)):
        des = lqg(p40, q * factor, w["R"], w["Wp"], w["V"])
        cov = closed_loop_covariance(p40, des.controller_ss, w["Wp"], w["V"])
        assert (cov.Y.item() <= 5.0) == feasible
        if feasible:
            assert cov.U.item() > res.J
    # the LQG minimises J + q Y over all controllers: perturbed observer-based ones do not beat it
    lag = res.J + q * res.Y[0]
    rng = np.random.default_rng(7)
    A, B, C = (np.asarray(m) for m in (p40.A, p40.B, p40.C))
    G, F = res.lqg.G, res.lqg.F
    checked = 0
    for _ in range(20):
        G2 = G * (1 + 0.05 * rng.standard_normal(G.shape))
        F2 = F * (1 + 0.05 * rng.standard_normal(F.shape))
        K = ct.ss(A + B @ G2 - F2 @ C, -F2, G2, 0)
        try:
            cov = closed_loop_covariance(p40, K, w["Wp"], w["V"])
        except ValueError:
            continue
        checked += 1
        assert cov.U.item() + q * cov.Y.item() >= lag * (1 - 1e-9)
        if cov.Y.item() <= 5.0:
            assert cov.U.item() >= res.J * (1 - 1e-9)
    assert checked >= 10


def test_occ_discrete_time():
    res = occ_design(DI_DT, 0.1, 1.0, 0.01, 1.0)
    assert res.converged, res.message
    assert abs(res.Y[0] / 0.1 - 1) <= 1e-4
    assert res.controller_ss.dt == T_DI and res.controller_tf.dt == T_DI
    assert np.all(np.abs(res.covariance.poles) < 1)
    des = lqg(DI_DT, res.q, 1.0, 1.0, 0.01)
    assert res.J + res.q[0] * res.Y[0] == pytest.approx(des.lqg_cost, rel=1e-8)
    lag = des.lqg_cost
    for factor in (0.9, 1.1):  # neighbouring LQG in the q-family: Lagrangian not lower
        other = lqg(DI_DT, res.q * factor, 1.0, 1.0, 0.01)
        cov = closed_loop_covariance(DI_DT, other.controller_ss, 1.0, 0.01)
        assert cov.U.item() + res.q[0] * cov.Y.item() >= lag * (1 - 1e-12)


def test_scalar_discrete_occ_matches_hand_solution():
    plant = ct.ss([[1.2]], [[0.5]], [[1.0]], 0, 0.05)
    res = occ_design(plant, 2.0, 0.5, 0.2, 1.0, D=[[1.0]], tol=1e-9)
    q = brentq(lambda x: scalar_dt(x)["Y"] - 2.0, 1e-6, 1e6, xtol=1e-14, rtol=1e-14)
    assert res.converged and res.q[0] == pytest.approx(q, rel=1e-6)
    # the unstable plant needs control even with no output weight: Y(q -> 0) = 3.41, so a
    # bound of 5 is inactive, q -> 0 and the design tends to the least-control stabiliser
    loose = occ_design(plant, 5.0, 0.5, 0.2, 1.0, D=[[1.0]])
    assert loose.converged and loose.Y[0] < 5.0
    assert loose.q[0] * 5.0 <= 1e-4 * loose.J
    assert loose.J == pytest.approx(scalar_dt(1e-12)["U"], rel=1e-3)


@pytest.mark.slow
def test_two_outputs_one_inactive():
    """Velocity bound loose: its multiplier goes to ~0 and the design is the position-only one."""
    single = occ_design(DI, 1.0, 1.0, 0.01, 1.0, tol=1e-6)
    v2 = float(single.covariance.X[1, 1])  # velocity variance of the position-only design
    res = occ_design(DI2, [1.0, 2.0 * v2], 1.0, 0.01, 1.0, M=[[1.0, 0.0]], tol=1e-6)
    assert res.converged, res.message
    assert abs(res.Y[0] - 1.0) <= 1e-6 and res.Y[1] < 2.0 * v2
    assert res.q[1] * 2.0 * v2 <= 1e-6 * res.J  # negligible multiplier
    assert res.q[1] < 1e-5 * res.q[0]
    assert res.q[0] == pytest.approx(single.q[0], rel=1e-4)
    assert res.J == pytest.approx(single.J, rel=1e-5)


@pytest.mark.slow
def test_two_outputs_both_active_kkt():
    res = occ_design(DI2, [1.2, 0.6], 1.0, 0.01, 1.0, M=[[1.0, 0.0]])
    assert res.converged, res.message
    np.testing.assert_allclose(res.Y / res.ybar, 1.0, atol=1e-4)
    assert np.all(res.q > 0)
    lag = res.J + res.q @ res.Y
    rng = np.random.default_rng(3)
    G, F = res.lqg.G, res.lqg.F
    M = np.array([[1.0, 0.0]])
    for _ in range(10):
        G2 = G * (1 + 0.1 * rng.standard_normal(G.shape))
        F2 = F * (1 + 0.1 * rng.standard_normal(F.shape))
        K = ct.ss(A_DI + B_DI @ G2 - F2 @ M, -F2, G2, 0)
        try:
            cov = closed_loop_covariance(DI2, K, 1.0, 0.01, M=M)
        except ValueError:
            continue
        assert cov.U.item() + res.q @ np.diag(cov.Y) >= lag * (1 - 1e-9)


def test_zero_controller_when_open_loop_meets_the_bound():
    plant = ct.ss([[-1.0]], [[1.0]], [[1.0]], 0)  # open-loop variance Wp / 2 = 0.5
    res = occ_design(plant, 1.0, 1.0, 0.01, 1.0)
    assert res.converged and res.J == 0 and res.q[0] == 0 and res.lqg is None
    assert res.Y[0] == pytest.approx(0.5)
    assert res.controller_ss.nstates == 0 and np.all(res.controller_ss.D == 0)


# --- infeasibility and iteration behaviour --------------------------------------------------


def test_infeasible_bound_is_reported_quickly(p40):
    w = occstudy.PAPER_WEIGHTS
    res = occ_design(p40, 0.5, w["Wp"], w["V"], w["R"])  # the floor is ~0.78 deg^2
    assert res.status == "infeasible" and not res.converged
    assert res.iterations <= 30
    assert "ybar = 0.5" in res.message and "infeasible" in res.message
    with pytest.raises(OCCError) as info:
        occ_design(p40, 0.5, w["Wp"], w["V"], w["R"], raise_on_failure=True)
    assert info.value.result.status == "infeasible"


def test_infeasible_discrete_and_at_q_max():
    res = occ_design(DI_DT, 1e-3, 1.0, 0.01, 1.0)
    assert res.status == "infeasible" and res.iterations <= 30
    # without the probe's extrapolation the cap q_max still ends it
    res = occ_design(DI_DT, 1e-3, 1.0, 0.01, 1.0, q_max=1e4, q0=1.0)
    assert res.status == "infeasible" and res.iterations < 100


@pytest.mark.slow
def test_exponent_behaviour(p40):
    """Measured: n = 1 (default) and 2 converge on plant (40); n = 16 oscillates."""
    w = occstudy.PAPER_WEIGHTS
    assert DEFAULT_EXPONENT == 1.0
    fast = occ_design(p40, 5.0, w["Wp"], w["V"], w["R"], exponent=2.0)
    assert fast.converged and fast.iterations <= 10
    wild = occ_design(p40, 5.0, w["Wp"], w["V"], w["R"], exponent=16.0, max_iter=60)
    assert wild.status == "max_iter" and len(wild.history) == 60


# --- validation -------------------------------------------------------------------------

GOOD = dict(ybar=1.0, Wp=1.0, V=0.01, R=1.0)


@pytest.mark.parametrize(
    "change, match",
    [
        (dict(ybar=-1.0), "ybar = -1.0: must be a finite number > 0"),
        (dict(ybar=[1.0, 2.0]), "ybar has 2 entries: must have 1"),
        (dict(ybar=float("nan")), "ybar = nan"),
        (dict(ybar=[-2.0]), "ybar[0] = -2.0: must be a finite number > 0"),
        (dict(Wp=0.0), "Wp = 0.0: must be > 0"),
        (dict(V=-0.01), "V = -0.01: must be > 0"),
        (dict(R=[[1.0, 2.0], [2.0, 1.0]]), "R has shape"),
        (dict(D=[[1.0, 0.0, 0.0]]), "D has shape"),
        (dict(Cy=[[1.0, 0.0, 0.0]]), "Cy has shape"),
        (dict(exponent=0.0), "exponent = 0.0: must be a finite number > 0"),
        (dict(tol=2.0), "tol = 2.0: must be < 1"),
        (dict(max_iter=0), "max_iter = 0: must be an integer >= 1"),
        (dict(q0=-1.0), "q0"),
        (dict(q0=1.0, q_max=0.5), "q_max"),
    ],
)
def test_occ_validation(change, match):
    kwargs = {**GOOD, **change}
    with pytest.raises(ValueError, match=match.replace("[", r"\[").replace("(", r"\(")):
        occ_design(DI, **kwargs)


def test_vector_rows_and_columns_are_accepted():
    a = lqg(DI2, [1.0, 2.0], 1.0, 1.0, 0.01, D=[0.0, 1.0], M=[1.0, 0.0])
    b = lqg(DI2, np.diag([1.0, 2.0]), 1.0, 1.0, 0.01, D=B_DI, M=[[1.0, 0.0]])
    np.testing.assert_allclose(a.G, b.G)
    np.testing.assert_allclose(a.F, b.F)


def test_weight_matrix_must_be_positive_definite():
    plant = ct.ss(A_DI, np.eye(2), [[1.0, 0.0]], 0)
    with pytest.raises(ValueError, match="R = .*positive definite"):
        occ_design(plant, 1.0, 1.0, 0.01, [[1.0, 2.0], [2.0, 1.0]], D=B_DI)


@pytest.mark.parametrize(
    "plant, match",
    [
        (
            ct.ss([[1.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]], [[1.0, 1.0]], 0),
            "plant.B: .*not stabilisable",
        ),
        (ct.ss([[1.0, 0.0], [0.0, -1.0]], [[1.0], [1.0]], [[0.0, 1.0]], 0), "M: .*not detectable"),
        (ct.ss([[-1.0]], [[1.0]], [[1.0]], [[1.0]]), "plant.D = "),
        ("not a plant", "plant = 'not a plant'"),
    ],
)
def test_structural_errors(plant, match):
    with pytest.raises(ValueError, match=match):
        occ_design(plant, 1.0, 1.0, 0.01, 1.0)


def test_noise_must_excite_marginal_modes():
    # the integrator x1 gets no process noise: the estimator ARE has no stabilising solution
    with pytest.raises(ValueError, match="D: "):
        occ_design(DI, 1.0, 1.0, 0.01, 1.0, D=[[0.0], [0.0]])


def test_closed_loop_covariance_errors():
    des = lqg(DI, 1.0, 1.0, 1.0, 0.01)
    with pytest.raises(ValueError, match="closed loop is unstable"):
        closed_loop_covariance(DI, -des.controller_ss, 1.0, 0.01)
    with pytest.raises(ValueError, match="controller.D = "):
        closed_loop_covariance(DI, ct.ss([], [], [], [[1.0]]), 1.0, 0.01)
    with pytest.raises(ValueError, match="controller.dt = "):
        closed_loop_covariance(DI_DT, des.controller_ss, 1.0, 0.01)
    with pytest.raises(ValueError, match="feedback = 'x'"):
        closed_loop_covariance(DI, des.controller_ss, 1.0, 0.01, feedback="x")


# --- the paper's controllers ----------------------------------------------------------------


@pytest.mark.slow
def test_paper_occ_42_reproduced(p40):
    fit = occstudy.paper_occ_fit()
    # measured: ybar = 5.027 crank deg^2, q = 1.893, 0.127 dB and 0.894 deg over 0.1-1000 rad/s
    assert fit.max_mag_db < 0.15
    assert fit.max_phase_deg < 1.0
    assert 4.9 < fit.ybar < 5.15 and not fit.at_bracket_edge
    assert np.all(np.real(ct.poles(fit.controller_tf)) < 0)
    assert fit.closed_loop_stable
    loop = ct.feedback(ct.series(ct.ss(fit.controller_tf), p40), 1)
    assert np.all(np.real(ct.poles(loop)) < 0)
    assert fit.occ.converged and fit.mag_db.shape == fit.omega.shape == fit.target_phase_deg.shape


@pytest.mark.slow
def test_bench_occ_59_reproduced():
    fit = occstudy.bench_occ_fit()
    # measured: ybar = 305.65 crank deg^2, q = 0.01326, 0.289 dB and 2.72 deg
    assert fit.max_mag_db < 0.32
    assert fit.max_phase_deg < 3.0
    assert 295.0 < fit.ybar < 315.0
    assert fit.closed_loop_stable  # the plant (56) itself is unstable (0.19 +- 0.17j)
    assert np.any(np.real(ct.poles(occstudy.bench_plant_56())) > 0)


@pytest.mark.slow
def test_occ_module_is_free_of_mujoco_and_evvt():
    code = (
        "import sys, controllers.occ; "
        "bad = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'evvt_mj')]; "
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, timeout=60)
