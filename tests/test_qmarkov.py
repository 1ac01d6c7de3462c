"""q-Markov COVER identification, multirate regression and indirect closed-loop
identification (eqs. (43)-(44), (53)-(54), Table 5)."""

import math

import control as ct
import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

from evvt_mj.ident import (
    balanced_truncation,
    covariance_parameters,
    identify,
    indirect_closed_loop,
    markov_from_data,
    markov_from_periodic,
    markov_parameters,
    output_covariance,
    qmarkov_cover,
    select_order,
)
from evvt_mj.ident.prbs import inverse_prbs, m_sequence

DT = 0.005  # the paper's 5 ms input sample


def _openblas_thread_controls():
    """(get, set) pairs of the OpenBLAS copies bundled with numpy and scipy, if found."""
    import ctypes
    import glob
    import os

    import scipy

    out = []
    for pkg in (np, scipy):
        libs = os.path.join(os.path.dirname(pkg.__file__), os.pardir, pkg.__name__ + ".libs")
        for path in glob.glob(os.path.join(libs, "*openblas*")):
            try:
                lib = ctypes.CDLL(path)
            except OSError:
                continue
            for pre, suf in (
                ("scipy_openblas_", "64_"),
                ("scipy_openblas_", ""),
                ("openblas_", "64_"),
                ("openblas_", ""),
            ):
                get = getattr(lib, f"{pre}get_num_threads{suf}", None)
                put = getattr(lib, f"{pre}set_num_threads{suf}", None)
                if get is not None and put is not None:
                    out.append((get, put))
                    break
    return out


@pytest.fixture(autouse=True, scope="module")
def _one_blas_thread():
    # This module makes hundreds of small LAPACK calls.  On a loaded 2-core machine
    # OpenBLAS's spinning worker threads made it 4x slower (measured 19 s against 5 s
    # with one thread), so run it on one BLAS thread and restore the setting afterwards;
    # without a recognisable OpenBLAS nothing changes.
    controls = _openblas_thread_controls()
    saved = [get() for get, _ in controls]
    for _, put in controls:
        put(1)
    yield
    for (_, put), n in zip(controls, saved):
        put(n)


few = settings(max_examples=25, deadline=None, derandomize=True)


def pair(r, th):
    return [r * np.exp(1j * th), r * np.exp(-1j * th)]


def tf_ss(num, poles):
    return ct.ss(ct.tf(num, np.real(np.poly(poles)), DT))


# Two lightly damped pole pairs: 19 Hz, zeta 0.21 and 48 Hz, zeta 0.11 at dt = 5 ms
# (|z| = 0.88 and 0.85, so the impulse response is below 1e-12 of its peak after
# 200 samples and 200 Markov parameters capture it exactly).
G4 = tf_ss(0.05 * np.real(np.poly([0.5, -0.7])), pair(0.88, 0.6) + pair(0.85, 1.5))
H4 = markov_parameters(G4, 400)
F = np.linspace(0.5, 90.0, 400)  # band [Hz]; Nyquist is 100 Hz
Z = np.exp(2j * np.pi * F * DT)


def sim(sys, u):
    return ct.forced_response(sys, U=np.asarray(u, dtype=float).T).outputs.T


def pole_error(sys, ref):
    """Largest distance from a pole of sys to the nearest pole of ref, relative to |z|."""
    pr = ref.poles()
    return max(np.abs(pr - p).min() / abs(p) for p in sys.poles())


def max_db(sys, ref, z=Z):
    return float(np.abs(20 * np.log10(np.abs(sys(z) / ref(z)))).max())


def inputs(name):
    rng = np.random.default_rng(7)
    if name == "pulse":
        return np.r_[1.0, np.zeros(999)]
    if name == "white":
        return rng.standard_normal(3000)
    return np.tile(inverse_prbs(9, 2.0), 3)  # order 9: period 1022, 3 periods


# ------------------------------------------------------------------ helpers
def test_markov_parameters_definition():
    A = np.array([[0.5, 0.2], [0.0, -0.3]])
    B = np.array([[1.0], [2.0]])
    C = np.array([[1.0, -1.0]])
    D = np.array([[0.25]])
    H = markov_parameters(ct.ss(A, B, C, D, DT), 4)
    assert H.shape == (4, 1, 1)
    assert H[0, 0, 0] == 0.25
    assert np.allclose(H[1], C @ B) and np.allclose(H[2], C @ A @ B)
    assert np.allclose(H[3], C @ A @ A @ B)


def test_select_order_rule():
    assert select_order([1.0, 0.5, 1e-10, 1e-11]) == 2
    assert select_order([1.0, 0.1, 0.01, 0.001]) == 1  # equal gaps: smallest n
    assert select_order([1.0, 0.5, 0.4, 1e-12, 0.0, -1e-3]) == 3  # negatives -> floor
    assert select_order([1.0, 1e-3, 1e-4, 1e-12], max_order=2) == 1
    with pytest.raises(ValueError, match="singular_values"):
        select_order([1.0])
    with pytest.raises(ValueError, match="no dynamics"):
        select_order([0.0, 0.0])


# --------------------------------------------------------- exact recovery
@pytest.mark.parametrize("name", ["pulse", "white", "inverse_prbs"])
def test_exact_recovery_noise_free(name):
    u = inputs(name)
    y = sim(G4, u)
    res = identify(u, y, DT, n_markov=200)
    assert res.order == 4 and res.order_rule == "gap" and res.method == "cover"
    assert res.sys.dt == DT
    assert pole_error(res.sys, G4) < 1e-8  # measured ~1e-13
    scale = np.abs(H4).max()
    assert np.abs(res.markov[:20] - H4[:20]).max() < 1e-8 * scale
    assert np.abs(markov_parameters(res.sys, 20) - H4[:20]).max() < 1e-8 * scale
    assert res.residual_ratio < 1e-9 and res.n_rows == len(u)
    # the singular values beyond the order are at the rounding level
    assert res.singular_values[4] < 1e-10 * res.singular_values[0]


@pytest.mark.parametrize("name", ["white", "inverse_prbs"])
@pytest.mark.parametrize("step", [4, 6])  # 20 ms / 30 ms output with a 5 ms input
def test_multirate_exact_recovery(name, step):
    u = inputs(name)
    y = sim(G4, u)
    idx = np.arange(0, len(u), step)
    res = identify(u, y[idx], DT, n_markov=200, y_index=idx)
    assert res.order == 4 and res.n_rows == len(idx)
    assert pole_error(res.sys, G4) < 1e-8
    assert np.abs(res.markov[:20] - H4[:20]).max() < 1e-8 * np.abs(H4).max()


def test_multirate_event_indices():
    # output at irregular events (3..7 fast samples apart, like a cam sensor at varying
    # speed): the same regression on the rows that exist
    rng = np.random.default_rng(3)
    u = rng.standard_normal(5000)
    y = sim(G4, u)
    idx = np.cumsum(rng.integers(3, 8, size=2000))
    idx = idx[idx < len(u)]
    H = markov_from_data(u, y[idx], 200, y_index=idx)
    assert np.abs(H[:20] - H4[:20]).max() < 1e-8 * np.abs(H4).max()


def test_single_pulse_at_slow_rate_is_ill_posed():
    # a pulse seen every 4th sample only shows H0, H4, H8, ...: rank 100/4 = 25
    u = np.r_[1.0, np.zeros(999)]
    idx = np.arange(0, 1000, 4)
    with pytest.raises(ValueError, match=r"ill-posed: regressor rank = 25 < 100"):
        markov_from_data(u, sim(G4, u)[idx], 100, y_index=idx)


def test_transient_options():
    rng = np.random.default_rng(11)
    u_all = rng.standard_normal(6000)
    y_all = sim(G4, u_all)
    u, y = u_all[3000:], y_all[3000:]  # a window that does not start at rest
    scale = np.abs(H4).max()
    H_skip = markov_from_data(u, y, 300, transient="skip")
    assert np.abs(H_skip[:20] - H4[:20]).max() < 1e-8 * scale
    H_zero = markov_from_data(u, y, 200, transient="zero")
    assert np.abs(H_zero[:20] - H4[:20]).max() > 1e-6 * scale  # start-up error leaks in
    # a whole number of periods in periodic steady state: u(k < 0) = u(k + N)
    up = inverse_prbs(9)
    yp = sim(G4, np.tile(up, 3))[2 * len(up) :]
    H_per = markov_from_data(up, yp, 200, transient="periodic")
    assert np.abs(H_per[:20] - H4[:20]).max() < 1e-8 * scale


def test_mimo_recovery():
    A = sla.block_diag(
        *[
            np.array([[r * math.cos(t), -r * math.sin(t)], [r * math.sin(t), r * math.cos(t)]])
            for r, t in [(0.85, 0.5), (0.8, 1.3)]
        ]
    )
    B = np.array([[1.0, 0.0], [0.0, 0.5], [0.3, 1.0], [1.0, -0.2]])
    C = np.array([[1.0, 0.2, 0.0, 0.5], [0.0, 1.0, -0.4, 0.3]])
    sys = ct.ss(A, B, C, np.zeros((2, 2)), DT)
    rng = np.random.default_rng(5)
    u = rng.standard_normal((3000, 2))
    y = sim(sys, u)
    res = identify(u, y, DT, n_markov=150)
    assert res.markov.shape == (150, 2, 2)
    assert res.order == 4
    assert pole_error(res.sys, sys) < 1e-8
    assert np.abs(markov_parameters(res.sys, 20) - markov_parameters(sys, 20)).max() < 1e-9


# ----------------------------------------------------------- noisy data
# Bounds: Bode magnitude over 0.5-90 Hz and relative pole error of the order-4 model,
# inverse PRBS of order 10 (2 periods, 4092 samples), 100 Markov parameters (Table 5),
# output noise std = level * output std.  Measured over seeds 0..19 (relative poles):
#   level 1 %, every sample:   max 0.089 dB (median 0.026), poles 2.2e-4 (median 1.1e-4)
#   level 1 %, every 4th:      max 0.196 dB (median 0.061), poles 5.2e-4 (median 2.5e-4)
#   level 10 %, every sample:  max 0.87 dB (median 0.26),   poles 2.2e-3 (median 1.1e-3)
# (the error is linear in the noise level; order 4 was picked in all 60 runs).
# Asserted: 2.3-2.8x the 20-seed maximum, on seeds 0..4.
@pytest.mark.parametrize(
    "level, step, db_bound, pole_bound",
    [
        (0.01, 1, 0.25, 5e-4),
        (0.01, 4, 0.5, 1.2e-3),
        (0.10, 1, 2.0, 5e-3),
    ],
)
def test_noisy_identification_degrades_gracefully(level, step, db_bound, pole_bound):
    u = np.tile(inverse_prbs(10), 2)
    y0 = sim(G4, u)
    idx = np.arange(0, len(u), step)
    for seed in range(5):
        y = y0 + level * y0.std() * np.random.default_rng(seed).standard_normal(len(y0))
        res = identify(u, y[idx], DT, n_markov=100, y_index=idx)
        assert res.order == 4  # still found from the gap
        assert max_db(res.sys, G4) < db_bound
        assert pole_error(res.sys, G4) < pole_bound
        # the FIR residual is the noise less the n_markov fitted degrees of freedom:
        # rms = std sqrt(1 - n_markov / rows) (measured within 0.95..1.03 of that)
        dof = math.sqrt(1 - 100 / res.n_rows)
        assert res.residual_rms[0] == pytest.approx(level * y0.std() * dof, rel=0.1)


# ------------------------------------------------------------- errors
def test_errors_name_field_value_and_rule():
    u = np.random.default_rng(0).standard_normal(500)
    y = sim(G4, u)
    with pytest.raises(
        ValueError,
        match=r"data too short: 500 usable output rows .* "
        r"need at least 600 rows",
    ):
        markov_from_data(u, y, 600)
    with pytest.raises(
        ValueError,
        match=r"data too short: 201 usable output rows \(after "
        r"transient='skip'",
    ):
        markov_from_data(u, y, 300, transient="skip")
    # a constant input excites only the DC gain (with transient='zero' it is a step from
    # rest, which is informative, so use 'skip'; an all-zero input fails either way)
    with pytest.raises(ValueError, match=r"ill-posed: regressor rank = 1 < 50 .*u is constant"):
        markov_from_data(np.ones(500), y, 50, transient="skip")
    with pytest.raises(ValueError, match=r"ill-posed: regressor rank = 0 < 50 .*u is constant"):
        markov_from_data(np.zeros(500), y, 50)
    with pytest.raises(ValueError, match=r"len\(y\) = 499: must equal len\(u\) = 500"):
        markov_from_data(u, y[:-1], 50)
    with pytest.raises(ValueError, match=r"len\(y_index\) = 10: must equal len\(y\) = 125"):
        markov_from_data(u, y[::4], 50, y_index=np.arange(10))
    with pytest.raises(ValueError, match=r"y_index: values 0..500: must lie in 0..499"):
        markov_from_data(u, y[:2], 2, y_index=[0, 500])
    for bad in (1, 0, 2.5, True):
        with pytest.raises(ValueError, match=rf"n_markov = {bad!r}: must be an integer >= 2"):
            markov_from_data(u, y, bad)
    yn = y.copy()
    yn[[3, 7]] = np.nan
    with pytest.raises(ValueError, match=r"y: 2 non-finite value\(s\)"):
        markov_from_data(u, yn, 50)
    with pytest.raises(ValueError, match=r"transient = 'first': must be one of"):
        markov_from_data(u, y, 50, transient="first")
    with pytest.raises(ValueError, match=r"dt = -1.0: must be a finite number > 0"):
        identify(u, y, -1.0, n_markov=50)
    with pytest.raises(ValueError, match=r"n_states = 30: must be <= \(q - 1\) \* p = 9"):
        qmarkov_cover(H4[:50], n_states=30, q=10)
    with pytest.raises(ValueError, match=r"q = 60: must be <= len\(H\) = 50"):
        covariance_parameters(H4[:50], 1.0, 60)
    with pytest.raises(ValueError, match=r"method = 'svd'"):
        qmarkov_cover(H4[:50], method="svd")


# ------------------------------------------ covariance parameters, cover property
@st.composite
def stable_systems(draw, max_states=4, max_io=2):
    n = draw(st.integers(1, max_states))
    p = draw(st.integers(1, max_io))
    m = draw(st.integers(1, max_io))
    seed = draw(st.integers(0, 2**31 - 1))
    rho = draw(st.floats(0.1, 0.8))
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= rho / max(np.abs(np.linalg.eigvals(A)).max(), 1e-3)
    return ct.ss(
        A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m)), DT
    )


@few
@given(stable_systems(), st.floats(0.2, 5.0))
def test_covariance_parameters_match_lyapunov(sys, w):
    # spectral radius <= 0.8: 400 Markov parameters make the tail < 1e-38
    m = sys.ninputs
    W = w * (np.eye(m) + 0.3 * (np.ones((m, m)) - np.eye(m)))  # correlated inputs
    H = markov_parameters(sys, 400)
    R = covariance_parameters(H, W, 6)
    A, B, C, D = sys.A, sys.B, sys.C, sys.D
    Q = B @ W @ B.T
    X = ct.dlyap(A, 0.5 * (Q + Q.T))  # state covariance
    scale = np.abs(C @ X @ C.T + D @ W @ D.T).max()
    assert np.allclose(R[0], C @ X @ C.T + D @ W @ D.T, atol=1e-10 * scale, rtol=0)
    Ai = np.eye(A.shape[0])
    for i in range(1, 6):  # R_i = C A^i X C' + C A^(i-1) B W D'
        assert np.allclose(
            R[i], C @ (A @ Ai) @ X @ C.T + C @ Ai @ B @ W @ D.T, atol=1e-10 * scale, rtol=0
        )
        Ai = A @ Ai


@few
@given(stable_systems(max_states=3, max_io=1), st.integers(4, 10))
def test_cover_matches_first_q_markov_and_covariance_parameters(sys, q):
    # the defining property (53)-(54): the realisation of order n reproduces H0..H(q-1)
    # and R0..R(q-1)
    H = markov_parameters(sys, 300)
    res = qmarkov_cover(H, n_states=sys.nstates, q=q, dt=DT)
    scale = np.abs(H).max()
    assert np.allclose(markov_parameters(res.sys, q), H[:q], atol=1e-7 * scale, rtol=0)
    Rm = covariance_parameters(markov_parameters(res.sys, 300), 1.0, q)
    R = covariance_parameters(H, 1.0, q)
    assert np.allclose(Rm, R, atol=1e-7 * np.abs(R).max(), rtol=0)


def test_data_covariances_make_dq_indefinite_and_fall_back_to_era():
    rng = np.random.default_rng(1)
    u = rng.standard_normal(4000)
    y = sim(G4, u)
    H = markov_from_data(u, y, 200)
    R = output_covariance(y, 100)  # sample covariance: not consistent
    res = qmarkov_cover(H, W=u.var(), R=R, dt=DT)
    assert res.psd_defect > 0.01 and res.method == "era"
    assert res.order == 4 and pole_error(res.sys, G4) < 1e-8
    forced = qmarkov_cover(H, W=u.var(), R=R, dt=DT, method="cover")
    assert forced.method == "cover"  # as asked, however poor
    assert math.isnan(qmarkov_cover(H, dt=DT, method="era").psd_defect)


# ------------------------------------------------ periodic (correlation) estimate
def test_periodic_estimate_matches_bias_corrected_formula():
    a = 2.0
    up = m_sequence(9, a)
    P = len(up)
    ys = sim(G4, np.tile(up, 3))[P:]  # two periods in steady state
    H = markov_from_periodic(up, ys, 150)
    assert np.abs(H[:, 0, 0] - H4[:150, 0, 0]).max() < 1e-12
    # algorithms.md: H_tau = N/((N+1) a^2) [Ryu(tau) + sum_tau' Ryu(tau')]
    y1 = ys[:P]
    Ryu = np.array([np.mean(np.roll(y1, -t) * up) for t in range(P)])
    Hf = P / ((P + 1) * a**2) * (Ryu + Ryu.sum())
    assert np.allclose(Hf[:150], H[:, 0, 0], atol=1e-12, rtol=0)


def test_periodic_estimate_inverse_prbs_and_errors():
    up = inverse_prbs(9)
    ys = sim(G4, np.tile(up, 2))[len(up) :]
    H = markov_from_periodic(up, ys, 200)
    assert np.abs(H[:, 0, 0] - H4[:200, 0, 0]).max() < 1e-12
    with pytest.raises(ValueError, match=r"n_markov = 600: must be <= half the period 511"):
        markov_from_periodic(up, ys, 600)
    with pytest.raises(ValueError, match=r"len\(y\) = 1021: must be a whole number"):
        markov_from_periodic(up, ys[:-1], 50)
    with pytest.raises(ValueError, match="DFT vanishes"):
        markov_from_periodic(np.r_[1.0, 1.0, -1.0, -1.0, 1.0, 1.0], np.zeros(6), 2)


# --------------------------------------------------- balanced truncation
@pytest.mark.slow
@settings(max_examples=15, deadline=None, derandomize=True)
@given(stable_systems(max_states=6, max_io=2), st.integers(0, 5))
def test_balanced_truncation_error_bound(sys, r):
    # || G - G_r ||_inf <= 2 * sum of the discarded Hankel singular values
    full, hsv = balanced_truncation(sys)  # minimal realisation, all the HSVs
    assert full.nstates == len(hsv) == sys.nstates
    r = min(r, full.nstates)
    red, _ = balanced_truncation(sys, r)
    assert red.nstates == r
    z = np.exp(1j * np.linspace(0, np.pi, 200))
    err = max(np.linalg.norm(np.atleast_2d(sys(zk) - red(zk)), 2) for zk in z)
    bound = 2 * hsv[r:].sum()
    assert err <= bound * (1 + 1e-6) + 1e-9 * max(hsv[0], 1e-300)


def test_balanced_truncation_keeps_unstable_and_integrator_poles():
    slow = [1.0, 1.02]
    sys = tf_ss([1.0, -0.3, 0.1, 0.02], slow + pair(0.7, 0.8))
    red, hsv = balanced_truncation(sys)
    assert red.nstates == 4 and len(hsv) == 2
    assert np.abs(sys(Z) - red(Z)).max() < 1e-9 * np.abs(sys(Z)).max()
    for p in slow:
        assert np.abs(red.poles() - p).min() < 1e-10
    with pytest.raises(ValueError, match=r"order = 1: must be >= 2, the number of kept"):
        balanced_truncation(sys, 1)
    with pytest.raises(ValueError, match=r"order = 5: must be <= the minimal order 4"):
        balanced_truncation(sys, 5)


# ------------------------------------------------ indirect closed-loop identification
# plants: a stable 4th-order one (unit DC gain) and one with an integrator (pole at
# z = 1, as a phaser), closed with a proportional gain or a first-order lead-lag
G_STABLE = tf_ss(np.real(np.poly([0.3, -0.5])), pair(0.9, 0.5) + pair(0.8, 1.2))
G_STABLE = G_STABLE * (1.0 / G_STABLE(1).real)
G_INTEG = tf_ss([1.0, 0.6], [1.0, 0.7] + pair(0.85, 0.9))
LEADLAG = ct.tf([1.0, -0.9], [1.0, -0.5], DT)
PI = ct.tf([1.0, -0.99], [1.0, -1.0], DT)  # biproper PI: pole at z = 1
FI = np.geomspace(0.2, 90.0, 300)
ZI = np.exp(2j * np.pi * FI * DT)

CASES = {
    "stable-P": (G_STABLE, 0.2),
    "integrator-P": (G_INTEG, 0.01),
    "stable-leadlag": (G_STABLE, 0.1 * LEADLAG),
    "integrator-PI": (G_INTEG, 0.005 * PI),
}


def closed_loop(G, K):
    return ct.feedback(G * K, 1)


@pytest.mark.parametrize("case", sorted(CASES))
def test_indirect_formula_on_the_exact_closed_loop(case):
    # eq. (44) applied to the true H: G back to rounding, and the states added by
    # (I - H)^-1 and K^-1 cancel (also the PI pole at z = 1 against K^-1's zero there)
    G, K = CASES[case]
    Gr = indirect_closed_loop(closed_loop(G, K), K)
    assert Gr.nstates == 4
    assert np.abs(Gr(ZI) / G(ZI) - 1).max() < 1e-8
    assert pole_error(Gr, G) < 1e-7


@pytest.mark.parametrize("case", ["stable-P", "integrator-P", "stable-leadlag"])
def test_indirect_identification_noise_free(case):
    G, K = CASES[case]
    H = closed_loop(G, K)
    assert np.abs(H.poles()).max() < 0.91  # 250 Markov parameters suffice
    r = np.tile(inverse_prbs(10, 10.0), 2)  # amplitude 10 deg as in Sec. 7.1
    res = identify(r, sim(H, r), DT, n_markov=250)
    assert res.order == H.nstates  # 4, or 5 with the lead-lag
    Gr = indirect_closed_loop(res.sys, K, order=4)
    assert Gr.nstates == 4 and Gr.dt == DT
    assert np.abs(Gr(ZI) / G(ZI) - 1).max() < 1e-8
    assert pole_error(Gr, G) < 1e-8


def test_indirect_identification_with_noise():
    # 1 % output noise, stable plant, P gain: measured over seeds 0..19 max 0.21 dB
    # (median 0.05; 0.2-90 Hz, largest above 10 Hz where |H| is small) and relative
    # poles 5.6e-4 (median 2.9e-4); asserted 2.3x and 2.7x
    G, K = CASES["stable-P"]
    H = closed_loop(G, K)
    r = np.tile(inverse_prbs(10), 2)
    y0 = sim(H, r)
    y = y0 + 0.01 * y0.std() * np.random.default_rng(0).standard_normal(len(y0))
    Gr = indirect_closed_loop(identify(r, y, DT, n_markov=250).sys, K, order=4)
    assert max_db(Gr, G, ZI) < 0.5
    assert pole_error(Gr, G) < 1.5e-3


def test_indirect_errors():
    H = closed_loop(G_STABLE, 0.2)
    with pytest.raises(ValueError, match="K: D = .* singular"):
        indirect_closed_loop(H, ct.tf([1.0], [1.0, -0.5], DT))
    with pytest.raises(ValueError, match=r"K.dt = 0.01: must equal"):
        indirect_closed_loop(H, ct.tf([1.0, -0.9], [1.0, -0.5], 0.01))
    with pytest.raises(ValueError, match=r"H_sys.dt = 0"):
        indirect_closed_loop(ct.ss(-1.0, 1.0, 1.0, 0.0), 0.2)


def test_table5_setting_on_the_paper_plant():
    # Table 5 at 1000 rpm: 5 ms input, 30 ms output (every 6th sample), inverse PRBS of
    # order 13 (81.9 s), amplitude 10 deg, K_P = 0.07; plant (56) discretised (ZOH).
    # Its closed loop has a slow pole pair (s = -1.08 +- 1.30j, |z| = 0.9946), so the
    # impulse response lasts about 4 s: 100 Markov parameters on the 5 ms grid (0.5 s)
    # truncate it (measured: 5.1 dB error in H, 13.7 dB in G, order 2 picked), while
    # 900 (4.5 s) give 0.018 dB in H, 0.049 dB in G over 0.05-20 Hz (noise-free).
    Gc = ct.tf([-9.7, 139.0, 5760.0, 5785.0], [1.0, 12.2, 159.0, -62.0, 11.0])
    G = ct.ss(ct.c2d(ct.ss(Gc), DT, "zoh"))
    K = 0.07
    H = closed_loop(G, K)
    r = inverse_prbs(13, 10.0)
    y = sim(H, r)
    idx = np.arange(0, len(r), 6)
    z = np.exp(2j * np.pi * np.geomspace(0.05, 20.0, 200) * DT)
    res = identify(r, y[idx], DT, n_markov=900, y_index=idx)
    assert res.order == 4
    Gr = indirect_closed_loop(res.sys, K, order=4)
    assert max_db(res.sys, H, z) < 0.05
    assert max_db(Gr, G, z) < 0.15
    s_true = np.log(G.poles().astype(complex)) / DT
    s_id = np.log(Gr.poles().astype(complex)) / DT
    assert max(np.abs(s_true - s).min() for s in s_id) < 0.05  # [rad/s]; measured 0.016
    short = identify(r, y[idx], DT, n_markov=100, y_index=idx, n_states=4)
    assert max_db(short.sys, H, z) > 3.0  # the truncation pitfall
