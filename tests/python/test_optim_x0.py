"""x0: seeding the initial population of minimize / Optimizer / run_many."""
import numpy as np
import pytest

from iaofc import benchmarks, optim


def _sphere(c):
    @optim.vectorized
    def f(X):
        return np.sum((X - c) ** 2, axis=1)
    return f


def test_x0_rows_are_the_first_evaluated_candidates_clipped():
    bounds = [(-2, 2)] * 3
    plain = optim.Optimizer("IAO", bounds, pop_size=6, max_iter=3, seed=5).ask()
    x0 = np.array([[0.5, -1.0, 1.5], [7.0, -9.0, 0.25]])
    opt = optim.Optimizer("IAO", bounds, pop_size=6, max_iter=3, seed=5, x0=x0)
    X = opt.ask()
    assert X.shape == (6, 3)
    np.testing.assert_array_equal(X[:2], np.clip(x0, -2, 2))
    # the unseeded individuals keep their random streams
    np.testing.assert_array_equal(X[2:], plain[2:])
    one = optim.Optimizer("AO", bounds, pop_size=4, max_iter=3, seed=5, x0=[0.1, 0.2, 0.3]).ask()
    np.testing.assert_array_equal(one[0], [0.1, 0.2, 0.3])


def test_without_x0_the_run_is_unchanged():
    f = benchmarks.get("F9", dim=5)
    a = optim.minimize(f, method="IAO", pop_size=10, max_iter=20, seed=2)
    b = optim.minimize(f, method="IAO", pop_size=10, max_iter=20, seed=2, x0=None)
    assert a.fun == b.fun and np.array_equal(a.history, b.history)


@pytest.mark.parametrize("method", ["AO", "IAO", "PSOGWO", "LSSA", "FASSA", "EOSMICOA", "PSO", "DE"])
def test_started_at_the_optimum_returns_it(method):
    c = np.array([1.25, -3.5, 0.75, 6.0])
    r = optim.minimize(_sphere(c), bounds=[(-10, 10)] * 4, method=method, pop_size=8,
                       max_iter=10, seed=1, x0=c)
    assert r.fun == 0.0 and np.array_equal(r.x, c)
    assert r.history[0] == 0.0
    # the native path too
    f = benchmarks.get("F1", dim=4, shift=3)
    rn = optim.minimize(f, method=method, pop_size=8, max_iter=5, seed=1, x0=f.optimum.x_opt)
    assert rn.fun == pytest.approx(f.optimum.value, abs=1e-12)


def test_seeded_run_is_never_worse_than_its_seeds():
    f = benchmarks.get("F5", dim=6)
    x0 = np.random.default_rng(0).uniform(-1, 1, size=(3, 6))
    r = optim.minimize(f, method="IAO", pop_size=10, max_iter=3, seed=0, x0=x0)
    assert r.fun <= f(x0).min()


def test_ask_tell_with_x0_reproduces_minimize_and_native():
    f = benchmarks.get("F10", dim=6)
    x0 = np.full((2, 6), 0.3)
    x0[1] = -4.0
    r = optim.minimize(f, method="IAO", pop_size=12, max_iter=15, seed=3, x0=x0)
    opt = optim.Optimizer("IAO", f.bounds, pop_size=12, max_iter=15, seed=3, x0=x0)
    while not opt.done:
        X = opt.ask()
        opt.tell(f(X))
    assert opt.best_f == r.fun and np.array_equal(opt.result().history, r.history)
    m = optim.run_many(f, "IAO", runs=2, pop_size=12, max_iter=15, seed=3, x0=x0)
    assert m["fun"][0] == r.fun


def test_x0_same_result_for_1_and_2_threads():
    f = benchmarks.get("F11", dim=20, cost=3)
    x0 = np.linspace(-100, 100, 20)
    out = []
    for n in (1, 2):
        optim.set_num_threads(n)
        out.append(optim.minimize(f, method="IAO", pop_size=200, max_iter=10, seed=4, x0=x0))
        out.append(optim.run_many(f, "LSSA", runs=3, pop_size=20, max_iter=10, seed=4, x0=x0)["fun"])
    optim.set_num_threads(2)
    assert out[0].fun == out[2].fun and np.array_equal(out[0].x, out[2].x)
    np.testing.assert_array_equal(out[1], out[3])


def test_x0_errors():
    b = [(-1, 1)] * 3
    with pytest.raises(ValueError, match=r"shape \(3,\) or \(M, 3\).*got \(2,\)"):
        optim.minimize(_sphere(0), bounds=b, x0=[0.0, 0.0])
    with pytest.raises(ValueError, match=r"got \(2, 2, 3\)"):
        optim.Optimizer("AO", b, x0=np.zeros((2, 2, 3)))
    with pytest.raises(ValueError, match="row 1, column 2 is not finite"):
        optim.Optimizer("AO", b, x0=[[0, 0, 0], [0, 0, np.nan]])
    with pytest.raises(ValueError, match="row 0, column 0 is not finite"):
        optim.minimize(_sphere(0), bounds=b, x0=[np.inf, 0, 0])
    with pytest.raises(ValueError, match="5 rows; it needs 1..pop_size = 4"):
        optim.Optimizer("AO", b, pop_size=4, x0=np.zeros((5, 3)))
    with pytest.raises(ValueError, match="0 rows"):
        optim.Optimizer("AO", b, x0=np.zeros((0, 3)))
    with pytest.raises(ValueError, match="array of numbers"):
        optim.Optimizer("AO", b, x0=["a", "b", "c"])
    with pytest.raises(ValueError, match=r"shape \(6,\)"):
        optim.run_many(benchmarks.get("F1", dim=6), "AO", runs=1, x0=np.zeros(5))
    # the native layer checks too (a caller bypassing the Python checks)
    from iaofc._core import optim as core
    with pytest.raises(ValueError, match="row 0, column 1 is not finite"):
        core.make_algorithm("AO", np.full(2, -1.0), np.full(2, 1.0), 5, 5, -1, 0, 0, {},
                            np.array([[0.0, np.nan]]))
