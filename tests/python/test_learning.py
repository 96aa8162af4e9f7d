"""The relay's network and integral concurrent learning from Python (_dwell.learning, issue 13):
the basis against an independent numpy computation, and the learner closing the loop of (5-26),
(5-27), (5-29) in numpy as tests/learning/learning_test_support.hpp does in C++."""

from __future__ import annotations

import numpy as np
import pytest

_dwell = pytest.importorskip("_dwell")
learning = _dwell.learning

NEURONS, DIM = 8, 3


def make_basis() -> "learning.TanhBasis":
    return learning.TanhBasis(learning.TanhBasisConfig(input_dim=DIM, neurons=NEURONS, seed=3, input_scale=3.0,
                                                       bias_scale=1.0))


def make_learner() -> "learning.Learner":
    gamma = np.diag([3.0 + i % 3 for i in range(NEURONS + 1)])  # lambda(Gamma) in [3, 5]
    gains = learning.NetworkGains(learning_rate=gamma, weight_bound=2.0, concurrent_learning_gain=0.7,
                                  projection_margin=0.01, substeps=1)
    stack = learning.HistoryStackConfig(capacity=20, window_s=0.5, excitation_threshold=0.02)
    return learning.Learner(learning.Network(make_basis(), gains), stack)


def sigma(basis, x: np.ndarray) -> np.ndarray:
    """(5-23)-(5-25) written out: [tanh(A x + b); 1]."""
    return np.append(np.tanh(basis.input_weights @ x + basis.biases), 1.0)


def test_the_basis_is_tanh_of_its_affine_map_with_a_bias_unit():
    basis = make_basis()
    assert basis.input_weights.shape == (NEURONS, DIM) and basis.size == NEURONS + 1
    rng = np.random.default_rng(5)
    for x in rng.uniform(-1.0, 1.0, size=(50, DIM)):
        np.testing.assert_allclose(basis.evaluate(x), sigma(basis, x), rtol=0, atol=1e-15)
    # c2 = Lip sigma = ||A||_2 and c3 = sup ||sigma|| <= sqrt(L + 1) of (5-40).
    assert basis.lipschitz_constant == pytest.approx(np.linalg.norm(basis.input_weights, 2), rel=1e-12)
    assert basis.sup_norm_bound <= np.sqrt(NEURONS + 1) + 1e-12


def test_the_network_estimate_is_the_weights_times_the_basis():
    learner = make_learner()
    W = np.random.default_rng(2).uniform(-0.2, 0.2, size=(NEURONS + 1, DIM))
    state = learner.network.make_state(W)
    x = np.array([0.3, -0.2, 0.1])
    np.testing.assert_allclose(learner.network.estimate(state, x), W.T @ sigma(learner.network.basis, x),
                               rtol=0, atol=1e-15)
    np.testing.assert_array_equal(learner.network.make_state().W_hat, np.zeros((NEURONS + 1, DIM)))


def auxiliary(t: float):
    """x_aux(t), its derivative: incommensurate sinusoids per axis (persistently exciting)."""
    j = np.arange(DIM)
    w1, w2, a1, a2 = 0.9 + 0.37 * j, 2.3 + 0.61 * j, 0.5, 0.25
    return (a1 * np.sin(w1 * t + j) + a2 * np.cos(w2 * t),
            a1 * w1 * np.cos(w1 * t + j) - a2 * w2 * np.sin(w2 * t))


def test_in_F_after_T_the_weights_converge_to_the_true_drift():
    """GIVEN x' = W^T sigma(x) + v with W in the span (5-26), the controller (5-27) along x_aux, feedback
    throughout WHEN the learner steps every tick THEN the stack excites (T latched, lambda_min never
    decreasing), case 3 of (5-29) runs after T, and ||W - W_hat||_F ends below 2 % of ||W||_F."""
    learner = make_learner()
    basis = learner.network.basis
    rng = np.random.default_rng(13)
    W = rng.uniform(-1.0, 1.0, size=(NEURONS + 1, DIM))
    W *= 1.0 / np.linalg.norm(W)
    dt, k_r = 0.01, 1.0
    state = learner.make_state()
    x, _ = auxiliary(0.0)
    v = np.zeros(DIM)
    lambda_min, cases = [], set()
    for k in range(12000):
        t = k * dt
        xa, xd = auxiliary(t)
        e = x - xa  # (5-6)
        W_start = state.network.W_hat
        status = learner.step(state, t, dt, x, True, e, v)
        assert status.accepted
        cases.add(status.update_case)
        lambda_min.append(state.stack.lambda_min)
        v = xd - W_start.T @ sigma(basis, x) - k_r * e  # (5-27), W_hat held over the tick
        h = dt / 4  # the plant: RK4, 4 steps, v held
        for _ in range(4):
            f = lambda y: W.T @ sigma(basis, y) + v  # noqa: E731
            k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)  # noqa: E702
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert state.stack.excited and state.stack.count == 20
    assert np.all(np.diff(lambda_min) >= 0.0), "lambda_min of the stack decreased"
    assert learning.UpdateCase.GRADIENT_CONCURRENT in cases and learning.UpdateCase.GRADIENT in cases
    assert np.linalg.norm(W - state.network.W_hat) < 0.02 * np.linalg.norm(W)


def test_a_stack_of_the_wrong_size_or_a_wrong_input_is_refused_in_one_line():
    learner = make_learner()
    state = learner.make_state()
    with pytest.raises(ValueError, match=r"^x_r"):
        learner.step(state, 0.0, 0.01, np.zeros(2), True, np.zeros(DIM), np.zeros(DIM))
    # A tick that is not a tick (dt <= 0) is refused by the learner itself: nothing changes.
    status = learner.step(state, 0.0, 0.0, np.zeros(DIM), True, np.zeros(DIM), np.zeros(DIM))
    assert not status.accepted and state.stack.windows_closed == 0
    with pytest.raises(ValueError):
        learning.TanhBasis(learning.TanhBasisConfig(neurons=0))
