"""pathfollow: Newton's convergence rule, the bracketed root, natural and
pseudo-arclength continuation with events, branch switching: on problems
whose answers are known in closed form."""
import math
import zlib

import numpy as np
import pytest

import pathfollow as pf


def _counting(F, J):
    calls = []

    def jac(x):
        calls.append(1)
        return J(x)
    return jac, calls


def _arctan(noise=lambda x: 0.0):
    """arctan x = 1/2 (plus ``noise(x)``), its Jacobian counting its calls."""
    F = lambda x: np.array([np.arctan(x[0]) - 0.5 + noise(x)])
    jac, calls = _counting(F, lambda x: np.array([[1 / (1 + x[0] ** 2)]]))
    return F, jac, calls


def _sqrt2(**kw):
    return pf.newton(lambda x: x ** 2 - 2, lambda x: np.array([[2 * x[0]]]), [1.0], **kw)


def test_newton_converges_quadratically_to_the_root():
    res = _sqrt2(tolerances=pf.Tolerances(tol=1e-14, floor=1e-7))
    assert res.converged and abs(res.x[0] - math.sqrt(2)) < 1e-15
    assert res.reason in ("update below tol", "rounding floor")
    assert 4 <= res.iterations <= 7 and res.residual < 1e-15


def test_newton_tolerances_are_what_stops_it():
    loose = _sqrt2(tolerances=pf.Tolerances(tol=1e-3, floor=1e-3))
    tight = _sqrt2(tolerances=pf.Tolerances(tol=1e-12, floor=1e-7))
    assert loose.iterations < tight.iterations and loose.update <= 1e-3
    assert abs(loose.x[0] - math.sqrt(2)) > abs(tight.x[0] - math.sqrt(2))


def test_newton_without_a_root_raises_with_the_last_iterate():
    with pytest.raises(pf.NewtonError, match="did not converge for x2 . 1") as err:
        pf.newton(lambda x: x ** 2 + 1, lambda x: np.array([[2 * x[0]]]), [0.5],
                  pf.Tolerances(max_iter=8), what="for x2 + 1")
    assert err.value.result is not None and not err.value.result.converged
    assert err.value.result.iterations == 8


def test_damping_halves_the_step_until_the_residual_decreases():
    """arctan from 3: the full Newton step and its half raise |F|, the
    quarter step lowers it, and that is the step taken."""
    seen = []

    def F(x):
        seen.append(float(x[0]))
        return np.arctan(x)
    pf.newton(F, lambda x: np.array([[1 / (1 + x[0] ** 2)]]), [3.0], damping=True,
              tolerances=pf.Tolerances(max_iter=40))
    dx = -np.arctan(3.0) * 10.0
    assert seen[0] == 3.0
    np.testing.assert_allclose(seen[1:4], [3.0 + dx, 3.0 + dx / 2, 3.0 + dx / 4], rtol=1e-14)
    assert abs(np.arctan(seen[3])) < np.arctan(3.0) < abs(np.arctan(seen[2]))


def _left_of(limit):
    """x - 2, defined only for x < limit (ValueError beyond)."""
    def F(x):
        if x[0] >= limit:
            raise ValueError("outside")
        return x - 2.0
    return F


def _nan_beyond(limit):
    return lambda x: np.array([np.nan]) if x[0] > limit else x - 2.0


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("F, J, kw, reason", [
    (lambda x: x ** 2 + 1, lambda x: np.array([[2 * x[0]]]), dict(x0=0.5),
     "the iterations ran out"),
    (lambda x: x - 2.0, lambda x: np.zeros((1, 1)), {}, "a singular Jacobian"),
    (lambda x: x + 1e10, lambda x: np.array([[1e-300]]), dict(equilibrate=False),
     "a non-finite update"),
    (_nan_beyond(1.5), lambda x: np.eye(1), {}, "a non-finite residual"),
    (_left_of(1.5), lambda x: np.eye(1), dict(damping=True), "an iterate outside the domain"),
    (lambda x: x - 2.0, lambda x: np.eye(1), dict(admissible=lambda x: x[0] < 1.5),
     "an iterate outside the domain"),
], ids=["ran out", "singular", "non-finite update", "non-finite residual", "domain (damping)",
        "domain (admissible)"])
def test_newton_says_why_it_did_not_converge(F, J, kw, reason):
    kw = dict(kw)
    x0 = kw.pop("x0", 1.0)
    with pytest.raises(pf.NewtonError) as err:
        pf.newton(F, J, [x0], pf.Tolerances(max_iter=20), what="for the test",
                  remedy="Raise nothing.", **kw)
    assert err.value.result.reason.startswith(reason) and not err.value.result.converged
    message = str(err.value)
    assert message.startswith(f"Newton did not converge for the test: {reason}")
    assert message.endswith(". Raise nothing.")


@pytest.mark.filterwarnings("ignore::RuntimeWarning")        # plain Newton overflows
def test_damping_reaches_the_root_of_arctan_where_plain_newton_diverges():
    F, J = (lambda x: np.arctan(x)), (lambda x: np.array([[1 / (1 + x[0] ** 2)]]))
    with pytest.raises(pf.NewtonError):
        pf.newton(F, J, [3.0])
    res = pf.newton(F, J, [3.0], damping=True, tolerances=pf.Tolerances(max_iter=40))
    assert res.converged and abs(res.x[0]) < 1e-12


def test_chord_steps_reuse_the_factors_and_reach_the_same_root():
    calls = []
    F = lambda x: np.array([x[0] ** 3 - 8.0, x[1] - x[0]])

    def J(x):
        calls.append(1)
        return np.array([[3 * x[0] ** 2, 0.0], [-1.0, 1.0]])
    res = pf.newton(F, J, [2.05, 2.0], chord=True, damping=True,
                    tolerances=pf.Tolerances(tol=1e-13, floor=1e-8, max_iter=40))
    assert res.converged and np.allclose(res.x, 2.0, atol=1e-12)
    assert len(calls) < res.iterations


def test_an_inadmissible_iterate_is_refused():
    # x^2 = 4 from x0 = 0.5 jumps to x = 4.25 first; the domain x < 3 refuses it
    F, J = (lambda x: x ** 2 - 4), (lambda x: np.array([[2 * x[0]]]))
    res = pf.newton(F, J, [0.5], damping=True, admissible=lambda x: x[0] < 3,
                    tolerances=pf.Tolerances(max_iter=40))
    assert res.converged and abs(res.x[0] - 2) < 1e-12


@pytest.mark.parametrize("kw", [dict(tol=0.0), dict(tol=1e-6, floor=1e-8), dict(max_iter=0),
                                dict(max_iter=True)])
def test_tolerances_are_validated(kw):
    with pytest.raises(ValueError):
        pf.Tolerances(**kw)


def test_equilibrated_factors_solve_a_badly_scaled_system():
    """Rows and columns scaled over 16 and 12 decades: the solution is accurate
    in the scaled unknowns, as for the unscaled matrix."""
    rng = np.random.default_rng(1)
    A = rng.standard_normal((30, 30))
    rows, cols = 10.0 ** rng.uniform(-8, 8, 30), 10.0 ** rng.uniform(-6, 6, 30)
    M = rows[:, None] * A * cols[None, :]
    y = rng.standard_normal(30)
    got = pf.Factors.of(M).solve(M @ (y / cols)) * cols
    assert np.max(np.abs(got - y)) < 1e-12 * np.linalg.cond(A)
    with pytest.raises(pf.SingularMatrix):
        pf.Factors.of(np.zeros((3, 3)))
    with pytest.raises(pf.SingularMatrix):
        pf.Factors.of(np.array([[1.0, np.nan], [0.0, 1.0]]))
    with pytest.raises(pf.SingularMatrix, match="pivot"):     # rank one: a zero pivot
        pf.Factors.of(np.array([[1.0, 2.0], [2.0, 4.0]]))


def test_equilibration_makes_every_row_and_column_peak_at_one():
    """D_r A D_c has largest entry 1 in every row and every column (rows
    first); without equilibration the scalings are 1 and the solve the same."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((12, 12)) * 10.0 ** rng.uniform(-5, 5, (12, 1))
    F = pf.Factors.of(A)
    scaled = F.r[:, None] * A * F.c[None, :]
    assert np.allclose(np.abs(scaled).max(axis=0), 1.0, rtol=1e-14)
    assert np.abs(scaled).max(axis=1).max() <= 1.0 + 1e-14
    assert np.allclose(np.abs(F.r[:, None] * A).max(axis=1), 1.0, rtol=1e-14)
    plain = pf.Factors.of(A, equilibrate=False)
    assert np.array_equal(plain.r, np.ones(12)) and np.array_equal(plain.c, np.ones(12))
    b = rng.standard_normal(12)
    assert np.allclose(plain.solve(b), F.solve(b), rtol=1e-9, atol=0)


@pytest.mark.parametrize("dtype", [float, complex])
def test_factors_leave_the_matrix_alone_unless_told_to_overwrite_it(dtype):
    """Without ``overwrite`` A is untouched (C or Fortran order); with it a
    Fortran-ordered A becomes the factors' storage (no copy) and the factors
    are those of the copy, bit for bit; a C-ordered A is copied all the same."""
    rng = np.random.default_rng(4)
    A = (rng.standard_normal((25, 25)) * 10.0 ** rng.uniform(-6, 6, (25, 1))).astype(dtype)
    if dtype is complex:
        A += 1j * rng.standard_normal((25, 25))
    kept = A.copy()
    F = pf.Factors.of(A)
    assert np.array_equal(A, kept)
    AF = np.asfortranarray(A)
    G = pf.Factors.of(AF, overwrite=True)
    assert np.shares_memory(G.lu[0], AF) and not np.array_equal(AF, kept)
    assert np.array_equal(G.lu[0], F.lu[0]) and np.array_equal(G.lu[1], F.lu[1])
    C = A.copy()
    H = pf.Factors.of(C, overwrite=True)
    assert np.array_equal(C, kept) and np.array_equal(H.lu[0], F.lu[0])
    b = rng.standard_normal(25)
    assert np.allclose(G.solve(b), np.linalg.solve(kept, b), rtol=1e-8, atol=0)


def test_real_factors_solve_a_complex_right_hand_side_as_its_parts(monkeypatch):
    """A complex b (a vector or columns) against real factors: the complex
    solution of A x = b, through the real LU (LAPACK sees only real
    right-hand sides, so it never converts the factors to complex)."""
    import pathfollow.linalg as linalg
    seen = []
    real_solve = linalg.sla.lu_solve
    monkeypatch.setattr(linalg.sla, "lu_solve",
                        lambda lu, b, **kw: seen.append(np.iscomplexobj(b)) or
                        real_solve(lu, b, **kw))
    rng = np.random.default_rng(2)
    A = rng.standard_normal((20, 20))
    F = pf.Factors.of(A)
    for shape in ((20,), (20, 3)):
        b = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
        x = F.solve(b)
        assert x.shape == shape and np.iscomplexobj(x)
        assert np.max(np.abs(A @ x - b)) < 1e-12 * np.linalg.cond(A)
        assert np.max(np.abs(x.imag - F.solve(b.imag))) < 1e-15 * np.abs(x).max()
    assert not np.iscomplexobj(F.lu[0])
    assert seen and not any(seen)
    C = A + 1j * rng.standard_normal((20, 20))          # complex factors: solved directly
    b = rng.standard_normal(20) + 1j * rng.standard_normal(20)
    assert np.max(np.abs(C @ pf.Factors.of(C).solve(b) - b)) < 1e-12 * np.linalg.cond(C)


def test_bracketed_root_and_narrow():
    r = pf.bracketed_root(lambda x: (math.cos(x), "state"), 1.0, 2.0, xtol=1e-14,
                          value=lambda v: v[0])
    assert abs(r.x - math.pi / 2) < 1e-13 and r.at_root[1] == "state"
    lo, hi = pf.narrow(lambda x: x > 0.3, 0.0, 1.0, 1e-3)
    assert hi - lo <= 1e-3 and lo <= 0.3 <= hi
    with pytest.raises(ValueError, match="no sign change"):
        pf.bracketed_root(lambda x: x * x + 1, -1.0, 1.0, xtol=1e-12)
    with pytest.raises(ValueError, match="no sign change"):
        pf.narrow(lambda x: True, 0.0, 1.0, 1e-3)


def _cubic_solver(calls=None, fail_above=None):
    """x^3 + x = p: one real root for every p, dx/dp = 1 / (3 x^2 + 1)."""
    def solve(guess, p):
        if calls is not None:
            calls.append(p)
        if fail_above is not None and abs(math.log(p) - math.log(solve.last)) > fail_above:
            raise pf.NewtonError("step too long (mocked)")
        res = pf.newton(lambda x: x ** 3 + x - p, lambda x: np.array([[3 * x[0] ** 2 + 1]]),
                        guess, pf.Tolerances(tol=1e-13, floor=1e-8))
        solve.last = p
        return pf.Point(p, res.x, res)
    solve.last = 0.1
    return solve


def _root(p):
    return float(np.real(np.roots([1, 0, 1, -p])[np.isreal(np.roots([1, 0, 1, -p]))][0]))


def test_natural_continuation_lands_every_target():
    solve = _cubic_solver()
    start = solve(np.array([0.1]), 0.1)
    out = pf.natural(solve, start, [0.1, 0.5, 3.0, 40.0], max_ratio=1.5,
                     tangent=lambda pt: np.array([1 / (3 * pt.x[0] ** 2 + 1)]))
    assert [pt.p for pt in out] == [0.1, 0.5, 3.0, 40.0]
    for pt in out:
        assert abs(pt.x[0] - _root(pt.p)) < 1e-12


def test_natural_continuation_shortens_a_failed_step():
    calls = []
    solve = _cubic_solver(calls, fail_above=math.log(1.2))
    start = solve(np.array([0.1]), 0.1)
    out = pf.natural(solve, start, [1.0], max_ratio=2.0)
    assert abs(out[-1].x[0] - _root(1.0)) < 1e-12
    ratios = [b / a for a, b in zip(calls, calls[1:])]
    assert max(ratios) > 1.2 and any(r < 1.2 for r in ratios)     # 2 refused, sqrt(2) taken


def test_natural_continuation_goes_down_as_well_as_up():
    solve = _cubic_solver()
    start = solve(np.array([1.0]), 2.0)
    down = pf.natural(solve, start, [1.5, 0.2], max_ratio=1.5)
    assert [pt.p for pt in down] == [1.5, 0.2]
    assert all(abs(pt.x[0] - _root(pt.p)) < 1e-12 for pt in down)
    with pytest.raises(ValueError, match="decrease strictly"):
        pf.natural(solve, start, [1.0, 3.0], max_ratio=1.5)
    with pytest.raises(ValueError, match="increase strictly"):
        pf.natural(solve, start, [3.0, 2.5], max_ratio=1.5)


def test_natural_path_checks_events_on_every_step_and_stops_before_the_step():
    """x^3 + x - p changes sign of x - 1 at p = 2: a SignChange without
    location reports the step that brackets it and ends the path there."""
    solve = _cubic_solver()
    start = solve(np.array([0.1]), 0.1)
    seen = []
    change = pf.SignChange("x = 1", lambda pt: pt.x[0] - 1.0, None, stop=True)
    path = pf.natural_path(solve, start, [0.5, 10.0], max_ratio=1.5, events=[change],
                           on_point=seen.append)
    assert path.complete is False and path.error is None and path.found[-1].name == "x = 1"
    assert path.message == path.found[-1].message and path.steps == len(path.points) - 1
    a, b = path.found[-1].bracket
    assert a.p < 2.0 < b.p and b.p / a.p <= 1.5 + 1e-12
    assert path.points[-1] is a and seen[-1] is a           # b refused, a the last accepted
    assert [pt.p for pt in path.points][:2] == [0.1, 0.15000000000000002]
    assert all(q.p / p.p <= 1.5 + 1e-12 for p, q in zip(path.points, path.points[1:]))


def test_natural_path_reports_a_corrector_that_fails_with_its_error():
    def solve(guess, p):
        if p > 1.0:
            raise pf.NewtonError("no state beyond p = 1 (mocked)")
        return pf.Point(p, guess)
    path = pf.natural_path(solve, pf.Point(0.5, np.zeros(1)), [2.0], max_ratio=1.5)
    assert path.complete is False and isinstance(path.error, pf.NewtonError)
    assert path.found == () and path.steps == len(path.points) - 1
    assert path.message.startswith("no converged state at p = ")
    assert path.message.endswith("shortened to the ratio 1 + 0.0001): no state beyond p = 1 "
                                 "(mocked)")
    assert 1.0 / (1 + 2e-4) < path.points[-1].p <= 1.0     # shortened up to the last step
    with pytest.raises(pf.NewtonError, match="mocked"):
        pf.natural(solve, pf.Point(0.5, np.zeros(1)), [2.0], max_ratio=1.5)


def test_natural_predicts_the_first_step_by_the_tangent_and_shortens_to_shortest():
    """The first guess is start.x + (p - start.p) dx/dp; a corrector that fails
    past p = 1 has its step square-rooted until the ratio is below 1 + shortest."""
    guesses = []

    def solve(guess, p):
        guesses.append((p, guess[0]))
        if p > 1.0:
            raise pf.NewtonError("no state beyond p = 1 (mocked)")
        return pf.Point(p, guess)
    pf.natural(solve, pf.Point(0.5, np.array([1.0])), [0.6], max_ratio=1.5,
               tangent=lambda pt: np.array([3.0]))
    assert guesses[0] == (0.6, pytest.approx(1.0 + 0.1 * 3.0, rel=1e-14))
    for shortest in (1e-4, 0.3):
        guesses.clear()
        with pytest.raises(pf.NewtonError):
            pf.natural(solve, pf.Point(1.0, np.array([1.0])), [2.0], max_ratio=1.5,
                       shortest=shortest)
        ratios = [p for p, _ in guesses]
        assert all(b == pytest.approx(math.sqrt(a)) for a, b in zip(ratios, ratios[1:]))
        assert math.log(ratios[-1]) < math.log1p(shortest) <= math.log(ratios[-2])


def test_secant_predictor_is_exact_on_a_line():
    a, b = pf.Point(1.0, np.array([2.0])), pf.Point(2.0, np.array([4.0]))
    assert pf.secant(3.0, b, a, log=False)[0] == pytest.approx(6.0)
    assert pf.secant(4.0, b, a)[0] == pytest.approx(6.0)      # linear in log p


# the circle x^2 + p^2 = 1: a fold in p at p = 1 (x = 0)
CIRCLE = dict(residual=lambda x, p: np.array([x[0] ** 2 + p ** 2 - 1]),
              jacobian=lambda x, p: np.array([[2 * x[0]]]),
              dp=lambda x, p: np.array([2 * p]))


def _circle_start():
    a = pf.Point(0.0, np.array([-1.0]))
    p = 0.05
    b = pf.Point(p, np.array([-math.sqrt(1 - p * p)]))
    return a, b


def test_arclength_passes_a_fold_and_reports_both_crossings():
    correct = pf.bordered(**CIRCLE, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    fixed = lambda guess, p: pf.Point(p, pf.newton(lambda x: CIRCLE["residual"](x, p),
                                                   lambda x: CIRCLE["jacobian"](x, p), guess).x)
    got = []
    crossings = pf.Crossings([0.5, 0.5 + 1e-9], fixed, got.append)
    crossings.pending = [0.5]            # one value, crossed twice: on the way up and down
    seen = []

    def on_the_way_back(a, b):
        if b.x[0] > 0.5 and not seen:
            seen.append(b)
            crossings.pending.append(0.5)
        return None
    a, b = _circle_start()
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-6, max_steps=200,
                        events=[on_the_way_back, crossings], done=lambda: len(got) == 2)
    assert path.complete
    assert [pt.p for pt in got] == [0.5, 0.5]
    assert got[0].x[0] == pytest.approx(-math.sqrt(0.75), abs=1e-10)
    assert got[1].x[0] == pytest.approx(math.sqrt(0.75), abs=1e-10)
    assert max(pt.p for pt in path.points) <= 1.0 + 1e-12       # stayed on the circle


def test_sign_change_event_locates_the_fold():
    correct = pf.bordered(**CIRCLE, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))

    def between(a, b, w):
        ca, cb = proj(a.x, a.p), proj(b.x, b.p)
        t = (cb - ca) / np.linalg.norm(cb - ca)
        c = ca + w * (cb - ca)
        return correct(a.x + w * (b.x - a.x), a.p + w * (b.p - a.p), t @ proj.C,
                       float(t @ proj.c), float(t @ c))
    fold = pf.SignChange("fold", lambda pt: pt.x[0], between, stop=True, xtol=1e-14)
    a, b = _circle_start()
    path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-6, max_steps=200,
                        events=[fold])
    _ended(path)
    assert path.found[-1].name == "fold"
    assert path.found[-1].p == pytest.approx(1.0, abs=1e-10)
    assert abs(path.found[-1].point.x[0]) < 1e-8


def test_an_event_whose_solve_fails_inside_a_long_step_halves_the_step():
    """The fold's SignChange corrects points inside the step; where that solve
    fails on a long step (mocked: inside steps longer than 0.02) the
    step is refused and halved, the fold still located, nothing raised and
    nothing found twice."""
    correct = pf.bordered(**CIRCLE, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    failed = []

    def between(a, b, w):
        if math.hypot(b.x[0] - a.x[0], b.p - a.p) > 0.02:
            failed.append(b.p)
            raise pf.NewtonError("no convergence inside the step (mocked)")
        ca, cb = proj(a.x, a.p), proj(b.x, b.p)
        t = (cb - ca) / np.linalg.norm(cb - ca)
        c = ca + w * (cb - ca)
        return correct(a.x + w * (b.x - a.x), a.p + w * (b.p - a.p), t @ proj.C,
                       float(t @ proj.c), float(t @ c))
    seen = pf.SignChange("seen", lambda pt: pt.x[0], None)     # found before the fold's
    fold = pf.SignChange("fold", lambda pt: pt.x[0], between, stop=True, xtol=1e-14)
    a, b = _circle_start()
    path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-6, max_steps=400,
                        events=[seen, fold])
    assert failed                                         # the long step was refused
    assert [f.name for f in path.found] == ["seen", "fold"]
    assert path.found[-1].p == pytest.approx(1.0, abs=1e-10)
    # and where the step cannot get short enough, the path stops by name
    a, b = _circle_start()
    short = pf.arclength(correct, a, b, proj, step=0.1, min_step=0.05, max_steps=400,
                         events=[seen, fold])
    _ended(short)
    assert "locating an event inside the step" in short.message
    assert short.found == ()


def _ended(path):
    """An arclength path that ended before it was done: every field says so
    (the points and events as tuples, a reason, the accepted steps counted
    from the two starting points)."""
    assert path.complete is False and path.message and isinstance(path.message, str)
    assert isinstance(path.points, tuple) and isinstance(path.found, tuple)
    assert path.steps == len(path.points) - 2


#: a fold the observables do not see: u = p rises with the path, and the lift
#: p = 1 - v^2 turns at v = 0, where the null vector (0, 1) moves v alone
HIDDEN = dict(residual=lambda x, p: np.array([x[0] - p, x[1] ** 2 + p - 1]),
              jacobian=lambda x, p: np.array([[1.0, 0.0], [0.0, 2 * x[1]]]),
              dp=lambda x, p: np.array([-1.0, 1.0]))


def _hidden_start():
    return tuple(pf.Point(p, np.array([p, -math.sqrt(1 - p)])) for p in (0.0, 0.05))


def test_projection_rows_are_the_gradient_of_t_dot_c():
    """t . c(x, p) is linear in (x, p): its gradient is (row_x, row_p), with
    and without the state's weight."""
    rng = np.random.default_rng(3)
    C, c, w = rng.normal(size=(2, 5)), rng.normal(size=2), rng.uniform(0.1, 2, size=5)
    for proj, k in ((pf.Projection(C, c), 2), (pf.Projection(C, c, w), 7)):
        t, x, p = rng.normal(size=k), rng.normal(size=5), 0.7
        row_x, row_p = proj.rows(t)
        assert t @ proj(x, p) == pytest.approx(row_x @ x + row_p * p, rel=1e-13)
    assert len(pf.Projection(C, c, w)(np.ones(5), 1.0)) == 7
    np.testing.assert_allclose(pf.Projection(C, c, w)(np.ones(5), 0.0)[2:], w)


def test_arclength_turns_at_a_fold_only_the_state_sees():
    """Measured in (p, u) alone the path cannot pass p = 1: both are
    stationary there, the constraint is tangent to the path and the step
    falls below min_step.  With the state in the metric it turns, p falls
    again on the far side (v > 0), and a test on dp/ds locates the turn."""
    correct = pf.bordered(**HIDDEN, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    C, c = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([1.0, 0.0])
    blind = pf.arclength(correct, *_hidden_start(), pf.Projection(C, c), step=0.05,
                         min_step=1e-6, max_steps=400, done=lambda: False)
    _ended(blind)
    assert "min_step" in blind.message
    assert max(pt.p for pt in blind.points) == pytest.approx(1.0, abs=1e-3)
    assert all(pt.x[1] < 1e-3 for pt in blind.points)        # never past the turn
    proj = pf.Projection(C, c, np.array([0.5, 0.5]))
    far = []
    path = pf.arclength(correct, *_hidden_start(), proj, step=0.05, min_step=1e-6,
                        max_steps=400, done=lambda: bool(far),
                        on_point=lambda pt: far.append(pt) if pt.x[1] > 0.7 else None)
    assert path.complete
    ps = [pt.p for pt in path.points]
    top = int(np.argmax(ps))
    assert 0 < top < len(ps) - 1 and ps[top] == pytest.approx(1.0, abs=1e-2)
    assert np.all(np.diff(ps[:top + 1]) > 0) and np.all(np.diff(ps[top:]) < 0)
    assert far[0].p < 0.51 and far[0].x[0] == pytest.approx(far[0].p, abs=1e-12)


def test_stop_event_ends_the_path_with_its_reason():
    correct = pf.bordered(**CIRCLE)
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    a, b = _circle_start()
    path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-6, max_steps=200,
                        events=[pf.Stop(lambda pt: "p passed 0.7" if pt.p > 0.7 else "")])
    _ended(path)
    assert path.message == "p passed 0.7"
    assert all(pt.p <= 0.7 for pt in path.points)


def test_arclength_gives_up_below_min_step():
    def correct(*args):
        raise pf.NewtonError("never (mocked)")
    a, b = _circle_start()
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-3, max_steps=10)
    _ended(path)
    assert "min_step" in path.message and path.steps == 0
    assert isinstance(path.error, pf.NewtonError) and "mocked" in path.message


def test_arclength_stops_after_max_steps_saying_so():
    correct = pf.bordered(**CIRCLE)
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    a, b = _circle_start()
    path = pf.arclength(correct, a, b, proj, step=0.05, min_step=1e-6, max_steps=3)
    _ended(path)
    assert path.steps == 3 and path.error is None
    assert path.message == "max_steps = 3 arclength steps were not enough"


def test_switch_follows_the_pitchfork():
    """(p - 1) x - x^3 = 0: the branch x^2 = p - 1 leaves x = 0 at p = 1."""
    correct = pf.bordered(lambda x, p: (p - 1) * x - x ** 3,
                          lambda x, p: np.array([[p - 1 - 3 * x[0] ** 2]]),
                          lambda x, p: x, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    pts = pf.switch(correct, np.array([0.0]), 1.0, np.array([1.0]), np.array([1.0]),
                    [0.1, 0.2])
    for pt, eps in zip(pts, (0.1, 0.2)):
        assert pt.x[0] == pytest.approx(eps, abs=1e-13)
        assert pt.p == pytest.approx(1 + eps ** 2, abs=1e-12)


def test_switch_guesses_along_the_null_vector_then_by_scaling_the_last_point():
    """The docstring's predictor: the first guess is x_b + eps_1 v, the next
    x_b + (eps_2 / eps_1) (x_1 - x_b) from the corrected x_1 (a square-root
    branch's points scale with its amplitude); p starts at p_b."""
    from types import SimpleNamespace
    seen = []

    def correct(guess, p, row, dp, eps):
        seen.append((np.array(guess), p, eps))
        return SimpleNamespace(x=np.array(guess) + np.array([0.0, 0.05]), p=p + eps ** 2)

    x_b, v = np.array([1.0, 2.0]), np.array([0.6, -0.8])
    pts = pf.switch(correct, x_b, 3.0, v, np.array([1.0, 0.0]), [0.1, 0.3])
    np.testing.assert_allclose(seen[0][0], x_b + 0.1 * v, atol=1e-15)
    np.testing.assert_allclose(seen[1][0], x_b + 3.0 * (pts[0].x - x_b), atol=1e-14)
    assert [s[1] for s in seen] == [3.0, 3.0] and [s[2] for s in seen] == [0.1, 0.3]


def test_a_jump_to_another_branch_is_refused_and_reported_as_a_snap():
    """x^3 - x = p followed in p alone (the projection sees only p): at the
    fold p = 2 / (3 sqrt 3) the corrector can only land on the far branch; the
    path refuses that jump, halves its step down to min_step, and stops with a
    'snap' event at the fold instead of continuing on the other branch."""
    def correct(guess, p_guess, row_x, row_p, target):      # exact: the real root nearest
        p = target / row_p                                   # the guess (the far one only,
        return pf.Point(p, np.array([_real_root(p, guess[0])]))   # past the fold)
    a = pf.Point(-0.2, np.array([_real_root(-0.2, -1.2)]))
    b = pf.Point(-0.1, np.array([_real_root(-0.1, -1.2)]))
    proj = pf.Projection(np.array([[0.0]]), np.array([1.0]))
    path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-4, max_steps=500)
    fold = 2 / (3 * math.sqrt(3))
    _ended(path)
    assert path.found[-1].name == "snap" and "snap near p" in path.message
    assert abs(path.points[-1].p - fold) < 1e-2
    assert all(pt.x[0] < -1 / math.sqrt(3) for pt in path.points)   # never left the branch
    assert path.found[-1].point.x[0] > 0                             # what it would jump to


def _real_root(p, near):
    roots = np.roots([1, 0, -1, -p])
    roots = roots[np.abs(roots.imag) < 1e-12].real
    return float(roots[np.argmin(np.abs(roots - near))])


# safeguarded Newton on g(x) = 1 - x^2 / 4 (root 2, decreasing for x > 0)

def _parabola(calls):
    def g(x, previous):
        calls.append(x)
        value, slope = 1 - x * x / 4, -x / 2
        return value, -value / slope, x
    return g


def test_safeguarded_newton_converges_from_far_below_in_limited_steps():
    calls = []
    root = pf.safeguarded_newton(_parabola(calls), 0.01, xtol=1e-12, max_ratio=3.0, upper=100.0)
    assert abs(root.x - 2.0) < 1e-12 and root.data == root.at
    assert all(b / a <= 3.0 + 1e-12 for a, b in zip(calls, calls[1:]) if b > a)
    assert root.iterations == len(calls)


def test_safeguarded_newton_keeps_the_bracket():
    """A step that would leave the bracket lands in its geometric middle."""
    assert pf.safeguard(1.0, 10.0, 1.0, 2.0, 5.0) == pytest.approx(math.sqrt(2.0))
    assert pf.safeguard(1.0, 10.0, None, None, 5.0) == 5.0
    assert pf.safeguard(1.0, -1.0, None, None, 5.0) == 5.0          # refused: x * max_ratio
    assert pf.safeguard(1.0, 0.01, None, None, 5.0) == 0.2
    assert pf.safeguard(1.0, 3.0, None, 2.0, 5.0) == pytest.approx(math.sqrt(2.0))


def test_safeguarded_newton_says_which_bound_holds_no_root():
    with pytest.raises(pf.NoRoot) as up:
        pf.safeguarded_newton(_parabola([]), 0.1, xtol=1e-12, max_ratio=2.0, upper=1.5)
    assert up.value.side == "upper" and up.value.x == 1.5
    assert "still > 0 at the upper bound 1.5" in str(up.value) and up.value.data == 1.5
    with pytest.raises(pf.NoRoot) as low:
        pf.safeguarded_newton(_parabola([]), 3.0, xtol=1e-12, max_ratio=2.0, upper=10.0,
                              lower=3.0)
    assert low.value.side == "lower"
    assert "already <= 0 at the lower bound 3" in str(low.value)
    assert low.value.x == 3.0 and low.value.data == 3.0
    with pytest.raises(pf.NewtonError, match="did not converge"):
        pf.safeguarded_newton(lambda x, prev: (1.0, 1e-3 * x, None), 1.0, xtol=1e-12,
                              max_ratio=2.0, upper=10.0, max_iter=5)


def test_safeguarded_newton_stops_on_xtol_at_once_and_on_the_quadratic_test_after_one():
    """|step| <= xtol x ends at the first evaluation, and the root is that
    iterate (no correction added); a step only quadratic-small does not end
    the first evaluation (no previous one), so the next one does."""
    def line(x, previous):
        return 100.0 - x, 100.0 - x, x
    root = pf.safeguarded_newton(line, 100.0 + 1e-11, xtol=1e-12, max_ratio=2.0, upper=1e3)
    assert root.iterations == 1 and root.x == root.at == 100.0 + 1e-11
    root = pf.safeguarded_newton(line, 100.0 + 1e-6, xtol=1e-12, max_ratio=2.0, upper=1e3)
    assert root.iterations == 2 and root.x == pytest.approx(100.0, abs=1e-12)


def test_safeguarded_newton_keeps_its_iterates_above_the_lower_bound():
    root = pf.safeguarded_newton(_parabola([]), 3.0, xtol=1e-12, max_ratio=2.0, upper=10.0,
                                 lower=1.0)
    assert root.x == pytest.approx(2.0, abs=1e-12)
    # from 6 Newton's step goes to 3.33 < lower = 3.5: clamped to the bound,
    # where the function is already negative
    with pytest.raises(pf.NoRoot) as low:
        pf.safeguarded_newton(_parabola([]), 6.0, xtol=1e-12, max_ratio=2.0, upper=10.0,
                              lower=3.5)
    assert low.value.side == "lower" and low.value.x == 3.5


def test_quadratic_enough_is_relative_to_the_iterate():
    """|step| <= x sqrt(xtol) / 10: the same step is small at a large x and
    not at a small one."""
    assert pf.quadratic_enough(3e-4, 4.0, 1e-6)
    assert not pf.quadratic_enough(3e-4, 1.0, 1e-6)
    assert pf.quadratic_enough(-3e-4, 4.0, 1e-6)
    assert not pf.quadratic_enough(5e-4, 4.0, 1e-6)


def test_safeguard_keeps_a_step_inside_the_bracket_and_refuses_nonpositive():
    assert pf.safeguard(1.5, 1.8, 1.0, 2.0, 5.0) == 1.8            # inside: kept
    assert pf.safeguard(1.5, 10.0, 1.0, 2.0, 5.0) == pytest.approx(math.sqrt(2.0))
    assert pf.safeguard(1.0, 0.0, None, None, 5.0) == 5.0           # 0 is no iterate
    assert pf.safeguard(1.0, 2.0, None, 2.0, 5.0) == pytest.approx(math.sqrt(2.0))  # at hi
    assert pf.safeguard(3.0, 4.0, None, 2.0, 5.0) == 2.5            # above hi: halfway down
    assert pf.safeguard(2.0, 4.0, None, 2.0, 5.0) == 2.0


def test_safeguarded_newton_hands_each_evaluation_the_previous_data_and_counts():
    seen = []

    def g(x, previous):
        seen.append(previous)
        return 1.0, 1e-3 * x, ("data", x)
    with pytest.raises(pf.NewtonError):
        pf.safeguarded_newton(g, 1.0, xtol=1e-12, max_ratio=2.0, upper=10.0, max_iter=5)
    assert len(seen) == 5 and seen[0] is None
    assert all(p == ("data", pytest.approx(x)) for p, x in
               zip(seen[1:], [1.0, 1.001, 1.001 ** 2, 1.001 ** 3]))


def test_bracketed_root_returns_an_end_where_g_vanishes():
    assert pf.bracketed_root(lambda x: x - 1.0, 1.0, 3.0, xtol=1e-12).x == 1.0
    assert pf.bracketed_root(lambda x: x - 3.0, 1.0, 3.0, xtol=1e-12).x == 3.0


def test_safeguarded_newton_converges_by_its_bracket_where_newton_cycles():
    """g = cbrt(2 - x): Newton's step x -> x + 3 (2 - x) jumps to the mirror
    point twice as far each time; once the signs bracket the root the
    safeguard's geometric middles converge (without the bracket: no root)."""
    def g(x, previous):
        v = math.copysign(abs(2 - x) ** (1 / 3), 2 - x)
        return v, 3 * (2 - x), x
    root = pf.safeguarded_newton(g, 1.5, xtol=1e-10, max_ratio=10.0, upper=100.0)
    # accepted by the quadratic rule, which overstates the accuracy at this
    # singular root (the step is 3 |x - 2|, not |x - 2|^2): 1e-6, not 1e-12
    assert abs(root.x - 2.0) < 1e-5 and 10 < root.iterations <= 60
    assert root.data == root.at and abs(root.at - 2.0) < 1e-5


def test_lagrange_weights_reproduce_a_quadratic_and_extrapolate_it():
    nodes, f = (-0.7, 0.0, 0.4), (lambda s: 3 - 2 * s + 5 * s ** 2)
    for at in (0.2, 0.9, -1.3):
        w = pf.lagrange_weights(nodes, at)
        assert w @ [f(s) for s in nodes] == pytest.approx(f(at), rel=1e-13)
        assert w.sum() == pytest.approx(1.0, rel=1e-13)


def test_the_quadratic_predictor_is_third_order_and_the_secant_second():
    """On the circle (x, p) = (-cos s, sin s) with unequal chord lengths: the
    predictor's error a chord ds past the last point falls like ds^3 from
    three points and like ds^2 from two (the first step of a path)."""
    from pathfollow.continuation import _predict
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))    # the (p, x) plane
    errors = {2: [], 3: []}
    for h in (0.08, 0.04, 0.02):
        s = np.array([0.3 - 1.5 * h, 0.3 - h, 0.3])
        pts = [pf.Point(math.sin(t), np.array([-math.cos(t)])) for t in s]
        # the exact point a chord ds = h past the last one on the circle
        ds = h
        t_new = s[-1] + 2 * math.asin(ds / 2)
        exact = np.array([math.sin(t_new), -math.cos(t_new)])
        for k in (2, 3):
            x, p = _predict(pts[-k:], proj, ds)
            errors[k].append(float(np.hypot(p - exact[0], x[0] - exact[1])))
    for k, order in ((2, 2), (3, 3)):
        rates = np.log2(np.array(errors[k][:-1]) / np.array(errors[k][1:]))
        assert np.all(np.abs(rates - order) < 0.3), (k, rates)
    assert errors[3][-1] < 0.1 * errors[2][-1]


def test_a_crossing_is_guessed_on_the_quadratic_through_the_point_before():
    """On the parabola x = p^2 the guess at a crossing is exact once the
    previous step's start is known (three points), linear before."""
    guesses = []
    crossings = pf.Crossings([1.5, 2.5], lambda g, p: guesses.append((p, g[0])) or
                             pf.Point(p, np.array([p * p])), lambda point: None)
    pts = [pf.Point(p, np.array([p * p])) for p in (1.0, 2.0, 3.0)]
    crossings(pts[0], pts[1])
    crossings(pts[1], pts[2])
    assert guesses[0] == (1.5, pytest.approx(2.5))           # linear: 1 + 0.5 (4 - 1)
    assert guesses[1] == (2.5, pytest.approx(6.25, rel=1e-13))


def test_settle_reuses_the_factors_near_the_root_and_reaches_the_same_root():
    calls = []
    F = lambda x: np.array([x[0] ** 3 - 8.0 + 0.1 * x[1] ** 2, x[1] - x[0] ** 2])

    def J(x):
        calls.append(1)
        return np.array([[3 * x[0] ** 2, 0.2 * x[1]], [-2 * x[0], 1.0]])
    tol = pf.Tolerances(tol=1e-13, floor=1e-8, max_iter=40)
    plain = pf.newton(F, J, [2.3, 4.4], tol)
    n_plain = len(calls)
    calls.clear()
    settled = pf.newton(F, J, [2.3, 4.4], tol, settle=1e-2)
    assert settled.converged and np.allclose(settled.x, plain.x, rtol=1e-12)
    assert len(calls) < n_plain and settled.jacobian_age > 1 and plain.jacobian_age == 1


def test_a_settle_chord_step_that_does_not_shrink_is_refused_for_a_fresh_jacobian():
    """A chord step whose update is not a tenth of the last is not taken: the
    solve never costs more Jacobians than plain Newton (here settle applies
    from the first step, where the chord steps cannot contract tenfold)."""
    F, J, calls = _arctan()
    tol = pf.Tolerances(tol=1e-13, floor=1e-8, max_iter=40)
    plain = pf.newton(F, J, [1.0], tol)
    n_plain = len(calls)
    calls.clear()
    settled = pf.newton(F, J, [1.0], tol, settle=1.0)
    assert settled.x[0] == pytest.approx(math.tan(0.5), rel=1e-13)
    assert len(calls) <= n_plain


def test_a_settled_solve_ends_on_the_chord_step_that_stalls_at_the_rounding_floor():
    """A residual with a rounding floor (noise of 1e-11, a hash of x): once
    a chord step has shrunk the update tenfold on the kept factors, a chord
    step that stalls below the floor is rounding, and the solve ends there
    (no fresh Jacobian to confirm it: jacobian_age > 1), at the root to the
    floor's accuracy and with fewer Jacobians than plain Newton."""
    F, J, calls = _arctan(lambda x: 1e-11 * (zlib.crc32(np.asarray(x, float).tobytes())
                                             / 2 ** 31 - 1))
    tol = pf.Tolerances(tol=1e-15, floor=1e-8, max_iter=40)
    plain = pf.newton(F, J, [0.6], tol)
    n_plain = len(calls)
    calls.clear()
    settled = pf.newton(F, J, [0.6], tol, settle=1e-1)
    assert settled.converged and settled.reason == "rounding floor"
    assert settled.x[0] == pytest.approx(math.tan(0.5), abs=1e-9)
    assert settled.jacobian_age > 1 and len(calls) < n_plain
    assert plain.reason == "rounding floor" and plain.jacobian_age == 1


def test_given_factors_start_the_solve_and_a_fresh_jacobian_follows_when_they_do_not_contract():
    """factors=: the first step is a chord step on them.  The factors of the
    Jacobian at a nearby root (arctan x = 0.5 from that of 0.5 + 1e-4) carry
    the solve with no Jacobian at all; the factors of a matrix ten times too
    large do not contract (each step a tenth of the distance), so the solve
    takes a fresh Jacobian, and reaches the same root."""
    F, J, calls = _arctan()
    tol = pf.Tolerances(tol=1e-14, floor=1e-8, max_iter=20)
    near = math.tan(0.5 + 1e-4)
    good = pf.Factors.of(J([near]))
    calls.clear()
    res = pf.newton(F, J, [near], tol, settle=1e-2, factors=good)
    assert res.x[0] == pytest.approx(math.tan(0.5), rel=1e-14) and calls == []
    bad = pf.Factors.of(10 * J([near]))
    calls.clear()
    res = pf.newton(F, J, [near], tol, settle=1e-2, factors=bad)
    assert res.x[0] == pytest.approx(math.tan(0.5), rel=1e-14) and len(calls) >= 1


def test_broyden_updates_correct_factors_that_are_wrong_along_one_direction():
    """Factors of the identity for F = (2 x + x^2 / 10 - 1, x_1 - 2), whose
    Jacobian is 2 + x / 5 along x_0: the chord steps overshoot by a factor
    two there and do not contract (a fresh Jacobian is needed), while one
    secant (broyden > 0) corrects the factors and the solve converges on
    them alone, to the same root."""
    calls = []
    F = lambda x: np.array([2 * x[0] + 0.1 * x[0] ** 2 - 1, x[1] - 2.0])

    def J(x):
        calls.append(1)
        return np.array([[2 + 0.2 * x[0], 0.0], [0.0, 1.0]])
    root = (-2 + math.sqrt(4.4)) / 0.2
    tol = pf.Tolerances(tol=1e-14, floor=1e-9, max_iter=20)
    eye = pf.Factors.of(np.eye(2))
    plain = pf.newton(F, J, [0.47, 2.0], tol, settle=1.0, factors=eye)
    assert plain.x[0] == pytest.approx(root, rel=1e-13) and len(calls) >= 1
    calls.clear()
    res = pf.newton(F, J, [0.47, 2.0], tol, settle=1.0, factors=eye, broyden=3)
    assert res.x[0] == pytest.approx(root, rel=1e-13) and res.x[1] == 2.0
    assert calls == [] and res.jacobian is None


def test_the_broyden_factors_are_the_secant_on_their_step():
    """B_1 = B_0 + (y - B_0 s) w^T / (w . s): H_1 y = s (the secant), and on
    a vector orthogonal to w, H_1 = H_0 (Sherman-Morrison)."""
    rng = np.random.default_rng(1)
    A = rng.standard_normal((5, 5)) + 5 * np.eye(5)
    s, y, w = rng.standard_normal(5), rng.standard_normal(5), rng.standard_normal(5)
    b0 = pf.Broyden(pf.Factors.of(A))
    b1 = b0.updated(s, y, w)
    assert b1.solve(y) == pytest.approx(s, rel=1e-12)
    B1 = A + np.outer(y - A @ s, w) / (w @ s)
    v = rng.standard_normal(5)
    assert b1.solve(v) == pytest.approx(np.linalg.solve(B1, v), rel=1e-10)
    assert b0.updated(s, A @ s, np.zeros(5)) is b0          # w . H y = 0: no update
    small = b0.updated(s, 0.1 * (A @ s), w)                 # w . H y = w . s / 10: updated
    assert small is not b0 and small.solve(0.1 * (A @ s)) == pytest.approx(s, rel=1e-12)


def test_a_stall_below_the_floor_on_factors_that_never_contracted_takes_a_fresh_jacobian():
    """Factors ten times too large, from a start 1e-9 off the root: each chord
    step is nine tenths of the one before, below the floor; no step has
    shown that the factors contract, so the stall is not taken for
    rounding: a fresh Jacobian, and the root to 1e-15."""
    F, J, _ = _arctan()
    root = math.tan(0.5)
    bad = pf.Factors.of(10 * J([root]))
    tol = pf.Tolerances(tol=1e-15, floor=1e-8, max_iter=20)
    res = pf.newton(F, J, [root + 1e-9], tol, settle=1.0, factors=bad)
    assert res.x[0] == pytest.approx(root, abs=1e-15) and res.jacobian is not None


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_factors_give_numpys_log_determinant_after_equilibration(seed):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((25, 25)) * 10.0 ** rng.uniform(-6, 6, (25, 1))
    sign, log = np.linalg.slogdet(A)
    got = pf.Factors.of(A).slogdet()
    assert got[0] == sign and got[1] == pytest.approx(log, rel=1e-12, abs=1e-9)
    swapped = A[[1, 0] + list(range(2, 25))]                 # one row swap flips the sign
    assert pf.Factors.of(swapped).slogdet()[0] == -sign


def test_arclength_lands_its_steps_on_the_crossings_it_aims_at():
    """With aim = Crossings.aim, the steps that would pass a pending value
    end on it (a natural step, p exact): the crossing is that path point,
    with no second solve, and the values are the same as landed afterwards."""
    correct = pf.bordered(**CIRCLE, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    solves = []

    def fixed(guess, p):
        solves.append(p)
        return pf.Point(p, pf.newton(lambda x: CIRCLE["residual"](x, p),
                                     lambda x: CIRCLE["jacobian"](x, p), guess).x)
    values = [0.2, 0.35, 0.5, 0.65]
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    runs = {}
    for aiming in (False, True):
        got = []
        crossings = pf.Crossings(values, fixed, got.append)
        a, b = _circle_start()
        path = pf.arclength(correct, a, b, proj, step=0.1, min_step=1e-6, max_steps=200,
                            events=[crossings], done=lambda: crossings.done,
                            aim=crossings.aim if aiming else None)
        assert path.complete
        runs[aiming] = (got, path, list(solves))
        solves.clear()
    got, path, n_solves = runs[True]
    assert [pt.p for pt in got] == values and n_solves == []
    assert all(any(pt.p == v for pt in path.points) for v in values)
    for x, y in zip(runs[False][0], got):
        assert x.p == y.p and y.x[0] == pytest.approx(x.x[0], abs=1e-12)
        assert y.x[0] == pytest.approx(-math.sqrt(1 - y.p ** 2), abs=1e-12)
    assert len(runs[False][2]) == len(values)


def test_a_bordered_row_on_p_alone_is_the_natural_corrector():
    correct = pf.bordered(**CIRCLE, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    pt = correct(np.array([-0.9]), 0.4, np.zeros(1), 2.0, 0.8)
    assert pt.p == 0.4 and pt.x[0] == pytest.approx(-math.sqrt(0.84), abs=1e-13)
    assert pt.result.jacobian.shape == (1, 1)            # on x alone: p is not an unknown


def test_settle_costs_no_iterations_of_its_own():
    """A refused chord step is not an iteration: where plain Newton converges
    within max_iter, so does settle (x^3 + x/2 = 1 from 3, settle = 0.5,
    where chord steps are tried early and refused), and near the root the
    chord steps do not lengthen the solve by more than their count."""
    F = lambda x: x ** 3 + 0.5 * x - 1
    jac, calls = _counting(F, lambda x: np.array([[3 * x[0] ** 2 + 0.5]]))
    tol = pf.Tolerances(tol=1e-13, floor=1e-8, max_iter=12)
    plain = pf.newton(F, jac, [3.0], tol)
    n_plain, calls[:] = len(calls), []
    settled = pf.newton(F, jac, [3.0], tol, settle=0.5)
    assert settled.converged and settled.x[0] == pytest.approx(plain.x[0], abs=1e-13)
    assert len(calls) <= n_plain and settled.iterations > plain.iterations   # chord steps
    F2 = lambda x: x ** 2 - 2
    jac, calls = _counting(F2, lambda x: np.array([[2 * x[0]]]))
    plain = pf.newton(F2, jac, [10.0], tol)
    n_plain, calls[:] = len(calls), []
    settled = pf.newton(F2, jac, [10.0], tol, settle=1e-3)
    assert settled.x[0] == pytest.approx(math.sqrt(2), abs=1e-14)
    assert len(calls) < n_plain and settled.iterations <= plain.iterations + 2


def test_the_natural_corrector_keeps_the_solve_options():
    """bordered's row on p alone passes its tolerances, scale and settle to
    Newton: a loose tolerance stops earlier, max_iter is enforced, settle
    saves Jacobians."""
    G = dict(residual=lambda x, p: np.array([x[0] ** 3 + p * x[0] - 1]),
             jacobian=lambda x, p: np.array([[3 * x[0] ** 2 + p]]),
             dp=lambda x, p: np.array([x[0]]))
    tight = pf.bordered(**G, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))
    loose = pf.bordered(**G, tolerances=pf.Tolerances(tol=1e-3, floor=1e-3))
    a = tight(np.array([3.0]), 0.5, np.zeros(1), 1.0, 0.5)
    b = loose(np.array([3.0]), 0.5, np.zeros(1), 1.0, 0.5)
    assert b.result.iterations < a.result.iterations and a.p == b.p == 0.5
    with pytest.raises(pf.NewtonError):
        pf.bordered(**G, tolerances=pf.Tolerances(max_iter=3))(np.array([3.0]), 0.5,
                                                              np.zeros(1), 1.0, 0.5)
    big = pf.bordered(**G, tolerances=pf.Tolerances(tol=1e-3, floor=1e-3),
                      scale=lambda x: 1e6)        # updates measured against 1e6: at once
    assert big(np.array([3.0]), 0.5, np.zeros(1), 1.0, 0.5).result.iterations == 1
    calls = []
    counted = dict(G, jacobian=lambda x, p: calls.append(1) or G["jacobian"](x, p))
    pf.bordered(**counted, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8))(
        np.array([3.0]), 0.5, np.zeros(1), 1.0, 0.5)
    n_plain, calls[:] = len(calls), []
    pf.bordered(**counted, tolerances=pf.Tolerances(tol=1e-13, floor=1e-8), settle=1e-2)(
        np.array([3.0]), 0.5, np.zeros(1), 1.0, 0.5)
    assert len(calls) < n_plain


@pytest.mark.parametrize("p_from, p_to, expect", [
    (1.0, 2.0, 1.5), (1.0, 1.5, 1.5), (1.5, 2.0, 1.8), (2.0, 1.0, 1.8), (1.8, 0.0, 1.5),
    (1.0, 1.2, None), (0.5, 0.2, None), (2.0, 3.0, None)])
def test_aim_is_the_first_pending_value_ahead(p_from, p_to, expect):
    crossings = pf.Crossings([0.5, 1.0, 1.5, 1.8], None, None)
    crossings.pending = [0.5, 1.0, 1.5, 1.8]
    assert crossings.aim(p_from, p_to) == expect


def test_landed_values_are_emitted_in_the_path_order_without_a_solve():
    """Descending: a step that lands on a value emits that point; one that
    passes two emits them high to low, each solved."""
    got, solved = [], []
    crossings = pf.Crossings([0.8, 1.2, 1.5], lambda g, p: solved.append(p) or pf.Point(p, g),
                             got.append)
    b = pf.Point(1.5, np.array([7.0]))
    crossings(pf.Point(2.0, np.array([8.0])), b)
    assert got == [b] and solved == []
    crossings(b, pf.Point(0.5, np.array([5.0])))
    assert [pt.p for pt in got] == [1.5, 1.2, 0.8] and solved == [1.2, 0.8]
    assert crossings.done


def test_the_crossing_guess_is_quadratic_for_any_spacing():
    """x = p^2 through p = 2, 2.5, 3.5 (unequal steps, x far from 1): the
    guess at 3 is exact."""
    guesses = []
    crossings = pf.Crossings([3.0], lambda g, p: guesses.append(g[0]) or pf.Point(p, g),
                             lambda point: None)
    pts = [pf.Point(p, np.array([p * p])) for p in (2.0, 2.5, 3.5)]
    crossings(pts[0], pts[1])
    crossings(pts[1], pts[2])
    assert guesses == [pytest.approx(9.0, rel=1e-13)]


def test_the_crossing_guess_is_linear_without_a_usable_point_before():
    """No point before, or one at the same p as the step's start (not monotone):
    the linear interpolation of the step, not a quadratic through a repeated p."""
    a, b = pf.Point(1.0, np.array([1.0])), pf.Point(3.0, np.array([5.0]))
    guess = pf.Crossings._guess
    assert guess(None, a, b, 1.5)[0] == pytest.approx(2.0, rel=1e-15)
    same = pf.Point(1.0, np.array([4.0]))
    assert guess(same, a, b, 1.5)[0] == pytest.approx(2.0, rel=1e-15)


def test_a_crossing_that_does_not_converge_stops_the_path_naming_the_value():
    def fail(guess, p):
        raise pf.NewtonError("the iterations ran out (mocked)")
    got = []
    crossings = pf.Crossings([1.5, 1.7], fail, got.append, label="d/h")
    found = crossings(pf.Point(1.0, np.array([1.0])), pf.Point(2.0, np.array([2.0])))
    assert (found.name, found.p, found.point, found.stop) == ("stop", 1.5, None, True)
    assert found.message == "no converged state at d/h = 1.5: the iterations ran out (mocked)"
    assert got == [] and crossings.pending == [1.5, 1.7]


def test_a_stop_event_is_found_at_the_steps_end():
    stop = pf.Stop(lambda pt: "too far" if pt.p > 1 else "")
    assert stop(pf.Point(0.5, np.zeros(1)), pf.Point(0.9, np.zeros(1))) is None
    found = stop(pf.Point(0.9, np.zeros(1)), pf.Point(1.2, np.zeros(1)))
    assert (found.name, found.p, found.point, found.message, found.stop) == \
        ("stop", 1.2, None, "too far", True)


def test_a_repeated_point_gives_the_secant_predictor_not_a_nan():
    from pathfollow.continuation import _predict
    proj = pf.Projection(np.array([[0.0], [1.0]]), np.array([1.0, 0.0]))
    a = pf.Point(0.0, np.array([-1.0]))
    b = pf.Point(0.1, np.array([-0.99]))
    x, p = _predict([a, a, b], proj, 0.05)
    xs, ps = _predict([a, b], proj, 0.05)
    assert np.all(np.isfinite(x)) and x == pytest.approx(xs) and p == pytest.approx(ps)


# ---- inputs mutmut showed untested (helper run of 2026-12-20) ----

@pytest.mark.parametrize("kw, ok", [(dict(floor=1.0), False), (dict(floor=0.999), True),
                                    (dict(max_iter=1), True), (dict(max_iter=0), False)])
def test_tolerances_bounds_are_the_documented_ones(kw, ok):
    if ok:
        pf.Tolerances(**kw)
    else:
        with pytest.raises(ValueError):
            pf.Tolerances(**kw)


def test_secant_off_unit_values():
    near, far = pf.Point(2.0, np.array([5.0])), pf.Point(1.5, np.array([4.0]))
    assert pf.secant(3.0, near, far, log=False)[0] == pytest.approx(5.0 + 2.0)
    w = math.log(3.0 / 2.0) / math.log(2.0 / 1.5)
    assert pf.secant(3.0, near, far)[0] == pytest.approx(5.0 + w)


@pytest.mark.parametrize("kw, match", [
    (dict(max_ratio=1.0), "max_ratio"), (dict(targets=[-1.0]), "finite and > 0"),
    (dict(targets=[math.inf]), "finite and > 0"), (dict(targets=[0.0]), "finite and > 0"),
    (dict(targets=[2.0, 2.0]), "increase strictly"),
    (dict(targets=[0.5, 0.5]), "decrease strictly")])
def test_natural_path_refuses_bad_targets_and_ratios(kw, match):
    args = dict(max_ratio=1.5, targets=[2.0])
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        pf.natural_path(lambda g, p: pf.Point(p, g), pf.Point(1.0, np.array([1.0])),
                        args.pop("targets"), **args)


@pytest.mark.parametrize("ta, tb, found", [(1.0, -1.0, True), (-2.0, 3.0, True),
                                           (0.0, 1.0, False), (1.0, 0.0, False),
                                           (1.0, 2.0, False), (-1.0, -2.0, False)])
def test_sign_change_is_a_strict_change_of_sign(ta, tb, found):
    a, b = pf.Point(0.0, np.array([ta])), pf.Point(1.0, np.array([tb]))
    event = pf.SignChange("g", lambda pt: pt.x[0], None)
    hit = event(a, b)
    assert (hit is not None) == found
    if found:
        assert hit.name == "g" and hit.p == 1.0 and hit.bracket == (a, b) and not hit.stop


def test_a_nan_residual_is_a_newton_error_not_a_result():
    with pytest.raises(pf.NewtonError, match="non-finite"):
        pf.newton(lambda x: np.array([np.nan if x[0] < 2.2 else x[0] - 2.0]),
                  lambda x: np.array([[1.0]]), [2.5], pf.Tolerances(max_iter=5))


def _chain(n=40, c=0.3):
    """F(x) = A x + c x^3 - b (componentwise cube) with a diagonally dominant
    A: a smooth system whose Jacobian A + 3 c diag(x^2) moves with x."""
    rng = np.random.default_rng(7)
    A = 4 * np.eye(n) + rng.standard_normal((n, n)) / np.sqrt(n)
    b = rng.standard_normal(n)
    F = lambda x: A @ x + c * x ** 3 - b
    jac, calls = _counting(F, lambda x: A + 3 * c * np.diag(x ** 2))
    jvp = lambda x, v: A @ v + 3 * c * x ** 2 * v
    return F, jac, calls, jvp, A


def test_the_bordered_factors_solve_the_bordered_matrix_by_block_elimination():
    """Bordered.of(factors of A, b, c, d) solves [[A, b], [c^T, d]] z = r as
    the dense solve does, and a vanishing Schur complement is refused."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((6, 6)) + 6 * np.eye(6)
    b, c, r = rng.standard_normal(6), rng.standard_normal(6), rng.standard_normal(7)
    K = np.block([[A, b[:, None]], [c[None, :], np.array([[0.7]])]])
    z = pf.Bordered.of(pf.Factors.of(A), b, c, 0.7).solve(r)
    assert np.allclose(K @ z, r, rtol=0, atol=1e-13)
    with pytest.raises(pf.SingularMatrix, match="Schur"):
        pf.Bordered.of(pf.Factors.of(A), b, c, float(c @ np.linalg.solve(A, b)))


def test_gmres_on_nearby_factors_solves_the_system_and_refuses_far_ones():
    """preconditioned_solve: with the factors of a matrix 5 % off, the
    solution of A x = b to the tolerance (in the scaled unknowns); with the
    factors of an unrelated matrix, None within its iterations."""
    rng = np.random.default_rng(5)
    n = 60
    A = 5 * np.eye(n) + rng.standard_normal((n, n)) / np.sqrt(n)
    b = rng.standard_normal(n)
    near = pf.Factors.of(A + 0.05 * rng.standard_normal((n, n)) / np.sqrt(n))
    x = pf.preconditioned_solve(lambda v: A @ v, near, b, rtol=1e-10)
    assert np.abs(x - np.linalg.solve(A, b)).max() < 1e-9 * np.abs(x).max()
    far = pf.Factors.of(np.diag(rng.uniform(0.01, 100.0, n)) + rng.standard_normal((n, n)))
    assert pf.preconditioned_solve(lambda v: A @ v, far, b, rtol=1e-10, maxiter=5) is None


def test_jvp_steps_on_old_factors_reach_the_same_root_with_no_jacobian():
    """newton(jvp=...): from the factors of the Jacobian at the start of
    another problem's solve (x = 0), every step is GMRES on the current
    Jacobian preconditioned by them: the root of plain Newton to 1e-12,
    quadratic-like convergence, and no Jacobian assembled."""
    F, J, calls, jvp, A = _chain()
    tol = pf.Tolerances(tol=1e-12, floor=1e-8, max_iter=20)
    plain = pf.newton(F, J, np.zeros(40), tol)
    calls.clear()
    old = pf.Factors.of(A)
    res = pf.newton(F, J, np.zeros(40), tol, factors=old, jvp=jvp)
    assert np.abs(res.x - plain.x).max() < 1e-12 * np.abs(plain.x).max()
    assert calls == [] and res.iterations <= plain.iterations + 1
    calls.clear()
    chord = pf.newton(F, J, np.zeros(40), tol, factors=old, settle=1.0)
    assert chord.iterations > res.iterations       # chord steps contract only linearly


def test_jvp_steps_take_a_fresh_jacobian_where_gmres_fails_on_the_factors():
    """Factors of a matrix unrelated to the Jacobian (GMRES does not
    converge on them): one fresh Jacobian, then the same root."""
    n = 300                                    # more unknowns than GMRES's two cycles
    F, J, calls, jvp, A = _chain(n)
    tol = pf.Tolerances(tol=1e-12, floor=1e-8, max_iter=20)
    plain = pf.newton(F, J, np.zeros(n), tol)
    calls.clear()
    rng = np.random.default_rng(11)
    bad = pf.Factors.of(np.diag(rng.uniform(0.01, 100.0, n)) + rng.standard_normal((n, n)))
    res = pf.newton(F, J, np.zeros(n), tol, factors=bad, jvp=jvp)
    assert np.abs(res.x - plain.x).max() < 1e-12 * np.abs(plain.x).max()
    assert len(calls) == 1
    # the failed attempt is not a step: the same count as plain Newton, and
    # a budget of exactly that many iterations still suffices
    assert res.iterations == plain.iterations
    tight = pf.Tolerances(tol=1e-12, floor=1e-8, max_iter=plain.iterations)
    again = pf.newton(F, J, np.zeros(n), tight, factors=bad, jvp=jvp)
    assert again.converged and np.abs(again.x - plain.x).max() < 1e-12 * np.abs(plain.x).max()


def test_the_bordered_corrector_on_given_factors_lands_on_the_same_point():
    """bordered(jvp=...)(..., factors=F): the pseudo-arclength point of the
    plain corrector, with no Jacobian assembled; factors without jvp are
    refused by name."""
    F, J, calls, jvp, A = _chain()
    n = 40
    e = np.ones(n)
    G = lambda x, p: F(x) - p * e
    Gx = lambda x, p: J(x)
    Gp = lambda x, p: -e
    tol = pf.Tolerances(tol=1e-12, floor=1e-8, max_iter=20)
    row = np.full(n, 0.1)
    plain = pf.bordered(G, Gx, Gp, tol)(np.zeros(n), 0.0, row, 1.0, 0.5)
    calls.clear()
    fast = pf.bordered(G, Gx, Gp, tol, jvp=lambda x, p, v: jvp(x, v))(
        np.zeros(n), 0.0, row, 1.0, 0.5, factors=pf.Factors.of(A))
    assert calls == []
    assert fast.p == pytest.approx(plain.p, rel=1e-12, abs=1e-13)
    assert np.abs(fast.x - plain.x).max() < 1e-12 * np.abs(plain.x).max()
    with pytest.raises(ValueError, match="jvp"):
        pf.bordered(G, Gx, Gp, tol)(np.zeros(n), 0.0, row, 1.0, 0.5, factors=pf.Factors.of(A))


def test_gmres_in_scaled_unknowns_solves_a_system_whose_unknowns_span_twelve_decades():
    """preconditioned_solve(scale=s) with unknowns of sizes 1e-6 .. 1e6 (the
    2-D solver's W against its Airy unknowns): each unknown to 1e-6 of its
    own size, from factors 5 % off; a zero right-hand side gives zero."""
    rng = np.random.default_rng(5)
    n = 60
    B = 5 * np.eye(n) + rng.standard_normal((n, n)) / np.sqrt(n)
    sizes = 10.0 ** np.linspace(-6, 6, n)
    A = B / sizes[None, :]
    x_true = sizes * rng.standard_normal(n)
    near = pf.Factors.of((B + 0.05 * rng.standard_normal((n, n)) / np.sqrt(n)) / sizes[None, :])
    x = pf.preconditioned_solve(lambda v: A @ v, near, A @ x_true, scale=sizes, rtol=1e-6)
    assert np.abs((x - x_true) / sizes).max() < 1e-6
    assert not np.any(pf.preconditioned_solve(lambda v: A @ v, near, np.zeros(n), scale=sizes))


def test_an_update_that_no_longer_shrinks_below_the_floor_is_the_rounding_floor():
    """A residual whose 'rounding' is a two-cycle of fixed size: F(x) = (x -
    r) - eps sign(r - x) with J = 1.  Newton's updates settle at 2 eps each,
    neither shrinking nor growing: below the floor that is rounding, so the
    solve is converged there ('rounding floor', within 2 eps of the root);
    the same updates above the floor are a failure (NewtonError)."""
    r = 0.3

    def F(x, eps):
        e = x[0] - r
        return np.array([e + (eps if e > 0 else -eps)])

    J = lambda x: np.array([[1.0]])
    tol = pf.Tolerances(tol=1e-15, floor=1e-8, max_iter=10)
    res = pf.newton(lambda x: F(x, 1e-10), J, [-0.7], tol)
    assert res.converged and res.reason == "rounding floor"
    assert abs(res.x[0] - r) <= 2e-10 and 1e-10 < res.update <= 2e-10 * 1.0001
    with pytest.raises(pf.NewtonError):
        pf.newton(lambda x: F(x, 1e-7), J, [-0.7], tol)
