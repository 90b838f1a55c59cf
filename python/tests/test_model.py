"""ReducedModel: frequencies against the closed form, nondimensional parameters against the
scene, runs with changed run keys against scene files, a structure given as matrices."""

import json
import math

import numpy as np
import pytest

import flextrack
from conftest import EXAMPLE1, MODELS, small_beam_scene


def test_frequencies_and_nondimensional_parameters_of_example1():
    model = flextrack.ReducedModel(flextrack.load_scene(EXAMPLE1))
    assert model.m1 == 12 and model.m2 == 0 and model.rigid_modes == 0
    # Pinned-pinned Euler-Bernoulli beam: omega_n = (n pi / l)^2 sqrt(EI / (rho A)), l = 20 m,
    # EI = 2.1e9 N m^2, rho A = 1000 kg/m. Hermite cubic elements with consistent mass
    # overestimate omega_n by (k h)^4 / 1440 to leading order (k = n pi / l, h = l / 40): 2.6e-8
    # for n = 1, 6.8e-6 for n = 4. The bound is twice that leading term, mode by mode; it is
    # one-sided (the FE frequency is an upper bound, Rayleigh-Ritz).
    transverse = model.frequencies[[k == "transverse" for k in model.mode_kinds]]
    for n, w in enumerate(transverse[:4], start=1):
        exact = (n * math.pi / 20.0) ** 2 * math.sqrt(2.1e9 / 1000.0)
        lead = (n * math.pi / 40.0) ** 4 / 1440
        assert 0 < (w - exact) / exact <= 2 * lead, (n, w, exact)
    assert model.omega1 == model.frequencies[0]
    np.testing.assert_array_equal(model.frequencies, np.sqrt(np.maximum(model.eigenvalues, 0)))
    nd = model.nondimensional
    # The scene gives alpha = 0.25, mu = 0.2, gamma = 0.1; alpha is recomputed from the model's
    # omega_1 and the speed the reader derived from it: equal to round-off (3 operations).
    assert abs(nd["alpha"] - 0.25) <= 1e-14
    assert nd["mu"] == pytest.approx(0.2, rel=1e-15) and nd["gamma"] == pytest.approx(0.1, rel=1e-15)
    assert nd["m [kg]"] == pytest.approx(0.2 * 20000, rel=1e-15)
    assert model.modes.shape == (120, 12)


def test_run_with_changed_alpha_equals_the_scene_file_of_that_alpha():
    model = flextrack.ReducedModel(flextrack.load_scene(EXAMPLE1))
    a = model.run({"nondimensional": {"alpha": 0.5}})
    b = flextrack.run_scene(str(MODELS / "example1_alpha0.5_mu0.2_gamma0.1.json"))
    assert a["summary"]["scene_info"]["alpha"] == b["summary"]["scene_info"]["alpha"]
    for col in b["history"]:
        np.testing.assert_array_equal(a["history"][col], b["history"][col], err_msg=col)


def test_a_change_of_the_model_part_is_refused():
    model = flextrack.ReducedModel(flextrack.scene(small_beam_scene()))
    with pytest.raises(flextrack.InputError, match=r"<dict>:structure: a run may change only"):
        model.run({"structure": {"modes": 4}})
    with pytest.raises(flextrack.InputError, match=r"<dict>:nondimensional"):
        model.run({"nondimensional": {"mu": 0.3}})


def hermite_beam(length, elements, EI, rho_a):
    """Bending-only planar beam (Uy, Rz per node), consistent mass: an assembly independent of
    the library's makeBeam (the textbook element matrices)."""
    h = length / elements
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    m = rho_a * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                    [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    n = 2 * (elements + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(elements):
        idx = np.arange(2 * e, 2 * e + 4)
        K[np.ix_(idx, idx)] += k
        M[np.ix_(idx, idx)] += m
    mesh = {"dim": 2, "nodes": [[e * h, 0.0] for e in range(elements + 1)],
            "dofs": [[i, c, 2 * i + j] for i in range(elements + 1) for j, c in enumerate(["Uy", "Rz"])],
            "elements": [[e, e + 1, "beam"] for e in range(elements)]}
    return M, K, mesh


@pytest.mark.parametrize("sparse", [False, True])
def test_structure_from_matrices_matches_the_beam_type(tmp_dir, sparse):
    M, K, mesh = hermite_beam(10.0, 10, 2e11 * 1e-4, 7800 * 0.01)
    if sparse:
        scipy_sparse = pytest.importorskip("scipy.sparse")
        M, K = scipy_sparse.csr_matrix(M), scipy_sparse.csr_matrix(K)
    d = small_beam_scene()
    d["structure"] = flextrack.matrix_structure(
        tmp_dir / "beam", M, K, mesh, modes=4, damping={"modal_ratio": 0.01},
        supports=[{"node": 0, "fix": ["Uy"]}, {"node": 10, "fix": ["Uy"]}])
    d["rails"] = [{"nodes": [0, 10]}]
    from_matrices = flextrack.ReducedModel(flextrack.scene(d))
    beam = flextrack.ReducedModel(flextrack.scene(small_beam_scene()))
    w_beam = beam.frequencies[[k == "transverse" for k in beam.mode_kinds]][:4]
    # Same element matrices (makeBeam's bending part is this textbook element), different
    # assembly and a 17-digit Matrix Market round trip: the eigenvalues agree to the solver's
    # round-off, ~1e-13 relative on a 20-DOF problem; 1e-10 is the bound.
    np.testing.assert_allclose(from_matrices.frequencies, w_beam, rtol=1e-10)


def test_a_run_past_the_models_exit_track_names_the_exit_length():
    # Built for 20 m/s over 0.5 s, the model's rigid exit track is the reader's margin, 1 % of
    # the 10 m rail (0.1 m); at 40 m/s wheel 0 reaches s = 20 m, 10 m past the rail. The failed
    # run says so in the scene reader's words (rails[0].exit and the length it needs).
    model = flextrack.ReducedModel(flextrack.scene(small_beam_scene(time={"end": 0.5})))
    with pytest.raises(flextrack.RunFailed,
                       match=r"wheel 0 is beyond all track .*: rails\[0\]\.exit: found 0\.1, expected at least 10 m"):
        model.run({"motion": {"type": "constant_speed", "speed": 40}})
    assert model.run({"motion": {"type": "constant_speed", "speed": 20}})["summary"]["complete"]
