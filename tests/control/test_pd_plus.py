"""The PD+ law of §3.3, its gains, and the bounds and conditions of Theorem 1."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm import Plant, TwoLinkArm, seed_reference, simulate
from robustarm.analysis import (
    christoffel_bound,
    configuration_samples,
    mismatch_bounds,
    robust_rho_design,
    theorem1,
    trajectory_bounds,
)
from robustarm.control import (
    ConstantGain,
    NonlinearDerivativeGain,
    NonlinearProportionalGain,
    PDPlus,
    gain_bounds,
)


def test_pd_plus_on_exact_model_with_constant_gains_converges() -> None:
    """With B_n = B, C_n = C, g_n = g, Δu = 0 in eq. 3.58: the error decays."""
    arm = TwoLinkArm().with_payload(1.0)
    c = PDPlus(arm, ConstantGain((4000.0, 1000.0)), ConstantGain((1500.0, 400.0)))
    r = simulate(Plant(arm), c, seed_reference(), t_final=8.0)
    early, late = np.abs(r.e[r.t < 1]).max(), np.abs(r.e[r.t > 6]).max()
    assert late < 1e-3 * early
    np.testing.assert_array_equal(r.signals["Kp"][0], np.diag([4000.0, 1000.0]))


def test_seed_gains_and_their_log() -> None:
    Kp, Kd = NonlinearProportionalGain(), NonlinearDerivativeGain()
    e, de = np.array([0.1, -0.3]), np.array([2.0, -1.0])
    np.testing.assert_allclose(np.diag(Kp(e, de)), [194.2 / 0.3, 74.3 / 0.5])
    np.testing.assert_allclose(np.diag(Kd(e, de)), [74.4 / (0.6 * 1.14), 7.6 / (0.4 * 1.07)])
    coupled = NonlinearProportionalGain(off_diagonal_terms=((0.0, 5.0), (5.0, 0.0)))
    assert coupled(e, de)[0, 1] == 5.0 == coupled(e, de)[1, 0]
    # K^m, K^M of eq. 3.56-3.57 over |q̃| <= 0.5: smallest at the range's edge, largest at 0.
    Km, KM = gain_bounds(coupled, 0.5, 5.0)
    np.testing.assert_allclose(np.diag(Km), [194.2 / 0.7, 74.3 / 0.7])
    np.testing.assert_allclose(np.diag(KM), [194.2 / 0.2, 74.3 / 0.2])
    assert Km[0, 1] == 5.0
    with pytest.raises(ValueError, match="off_diagonal"):
        NonlinearProportionalGain(off_diagonal_terms=((0.0, 1.0), (2.0, 0.0)))


def test_pd_plus_logs_gains_over_a_run() -> None:
    plant = Plant(TwoLinkArm().with_payload(1.0))
    r = simulate(plant, PDPlus(TwoLinkArm().with_payload(0.5)), seed_reference(), t_final=1.0)
    Kp = np.diagonal(r.signals["Kp"], axis1=1, axis2=2)
    np.testing.assert_allclose(Kp, np.array([194.2, 74.3]) / (0.2 + np.abs(r.e)))


def test_christoffel_constant_matches_a_direct_search(rng) -> None:
    """K_C from the symbols vs max ‖C(q, x) y‖ / (‖x‖‖y‖) from the model's own C."""
    arm = TwoLinkArm().with_payload(1.0)
    q = configuration_samples(2, 73)
    kc = christoffel_bound(arm, q)
    assert kc.samples == 73**2
    qs = rng.uniform(-np.pi, np.pi, (4000, 2))
    x, y = rng.standard_normal((2, 4000, 2))
    ratio = np.linalg.norm(np.einsum("sij,sj->si", arm.coriolis(qs, x), y), axis=-1) / (
        np.linalg.norm(x, axis=-1) * np.linalg.norm(y, axis=-1)
    )
    # Random search approaches K_C from below; the 5° grids bound the gap to ~1 − cos(2.5°)².
    assert ratio.max() <= kc.K_C * (1 + 2e-3)
    assert ratio.max() >= 0.97 * kc.K_C
    assert kc.K_C_symbols >= kc.K_C  # eq. 3.51 is sufficient, not tight
    # For the two-link, max |c_ijk| = |h| = (m_l2 l2 + m_p a2) a1 = 26.
    assert kc.max_symbol == pytest.approx(26.0, rel=1e-3)


@pytest.mark.parametrize("n", [2, 3, 7])
def test_the_pruned_norm_search_finds_the_largest_spectral_norm(n: int, rng) -> None:
    """_max_bilinear_norm solves only the matrices whose Frobenius norm could beat the best
    found: it must give the maximum of every matrix's SVD norm (the search it replaced)."""
    from robustarm.analysis import bounds

    directions = bounds._unit_directions(n)

    def every(c: np.ndarray) -> float:
        C = np.einsum("sijk,mk->smij", c, directions)
        return float(np.linalg.norm(C, ord=2, axis=(-2, -1)).max())

    c = rng.standard_normal((bounds.CHUNK + 7, n, n, n)) * rng.uniform(0.1, 3.0, (1, n, n, n))
    largest = every(c)  # the SVD of every matrix (seconds for n = 7: once)
    assert bounds._max_bilinear_norm(c) == pytest.approx(largest, rel=1e-12)
    # Thousands of matrices with a larger Frobenius norm than the maximizer's (C(v) = (Σv) I:
    # ‖·‖_F = √n ‖·‖₂) and, in the last block, one rank-one C(v) = 1.2 √n v₁ e₁e₁ᵀ whose
    # spectral norm beats theirs: a search that stopped at the largest Frobenius norms misses it.
    spread = np.broadcast_to(np.eye(n)[:, :, None], (2 * bounds.CHUNK, n, n, n)).copy()
    spread[-1] = 0.0
    spread[-1, 0, 0, 0] = 1.2 * np.sqrt(n)
    found = bounds._max_bilinear_norm(spread)
    assert found == pytest.approx(every(spread), rel=1e-12)
    assert found == pytest.approx(1.2 * np.sqrt(n), rel=1e-12)
    # tiny and huge symbols (the Gram matrices square them) and a broken model's
    for scale in (1e-170, 1e160):
        assert bounds._max_bilinear_norm(c * scale) == pytest.approx(largest * scale, rel=1e-12)
    assert bounds._max_bilinear_norm(np.zeros((3, n, n, n))) == 0.0
    broken = c.copy()
    broken[-1, 0, 0, 0] = np.nan  # in the last block: a block's other matrices must not hide it
    assert np.isnan(bounds._max_bilinear_norm(broken))
    broken[-1, 0, 0, 0] = np.inf
    assert np.isnan(bounds._max_bilinear_norm(broken))


@pytest.mark.slow
def test_mismatch_bounds_for_a_payload_error() -> None:
    plant, model = TwoLinkArm().with_payload(1.0), TwoLinkArm().with_payload(0.5)
    q = configuration_samples(2, 73)
    k_qd1, k_qd2 = trajectory_bounds(seed_reference(), 10.0, 1e-3)
    mm = mismatch_bounds(plant, model, q, k_qd1)
    # Δm = 0.5 kg at the tip: ΔB = Δm J_pᵀJ_p, largest at q2 = 0 where J_pᵀJ_p = [[4, 2], [2, 1]]
    # (eigenvalue 5); Δg = Δm g ∇(tip height), of norm Δm g √5 at q1 = q2 = 0.
    assert mm.delta_M == pytest.approx(0.5 * 5.0, rel=1e-3)
    assert mm.delta_g == pytest.approx(0.5 * 9.81 * np.sqrt(5.0), rel=1e-3)
    exact = mismatch_bounds(plant, plant, q, k_qd1)
    assert exact.delta_M == exact.delta_C == exact.delta_g == 0.0
    design = robust_rho_design(plant, model, q, Q_M=k_qd2, velocity_range=2.0, K_norm=80.0)
    assert 0 < design.alpha < 1 and design.rho0 > 0 and design.B_m < design.B_M
    assert design.alpha_constant == pytest.approx(
        (design.B_M - design.B_m) / (design.B_M + design.B_m)
    )


def _theorem(Kd, e_max=0.5):
    plant, model = TwoLinkArm().with_payload(1.0), TwoLinkArm().with_payload(0.5)
    q = configuration_samples(2, 37)
    k_qd1, k_qd2 = trajectory_bounds(seed_reference(), 10.0, 1e-3)
    mm = mismatch_bounds(plant, model, q, k_qd1)
    kc = christoffel_bound(plant, q)
    ref = seed_reference()(0.0)
    return theorem1(
        NonlinearProportionalGain(),
        Kd,
        mm,
        K_C=kc.K_C,
        k_qd1=k_qd1,
        k_qd2=k_qd2,
        e_max=e_max,
        de_max=5.0,
        e0=ref.q,
        de0=ref.dq,
        B0=plant.mass_matrix(np.zeros(2)),
    )


def test_theorem1_holds_for_the_seed_gains_and_gives_a_radius() -> None:
    report = _theorem(NonlinearDerivativeGain())
    assert report.failures == ()
    assert report.k_d1 > report.delta_C
    assert report.radius is not None and report.radius > 0


def test_theorem1_rejects_a_weak_derivative_gain_and_says_why() -> None:
    report = _theorem(ConstantGain((0.5, 0.5)))
    assert report.radius is None
    assert any("k_d1" in f and "δ_C" in f for f in report.failures)


def test_the_states_phi_is_searched_on_stay_bounded_for_a_seven_joint_arm() -> None:
    from robustarm.analysis.bounds import MAX_STATES, _state_samples, configuration_samples

    q = configuration_samples(7, 73)  # 20,000 random configurations: 5⁷ grid points each
    qs, dqs = _state_samples(q, 5.0)  # was 1.56e9 pairs (82 GB): `robustarm info` crashed
    assert qs.shape == dqs.shape == (MAX_STATES, 7)
    assert set(np.unique(dqs)) <= {-5.0, -2.5, 0.0, 2.5, 5.0}
    assert len(np.unique(qs, axis=0)) > 0.9 * len(q)  # the configurations are all met
    two = configuration_samples(2, 73)
    qs2, dqs2 = _state_samples(two, 2.0)  # the seed's arm: every pair of the product, as before
    assert len(qs2) == len(two) * 25 and len(
        np.unique(np.column_stack([qs2, dqs2]), axis=0)
    ) == len(qs2)
