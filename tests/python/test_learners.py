"""dpb.Bandit, the baselines and the pools from Python: the API, what is refused and how, memory
orders and dtypes, pickle and save/load, the strong guarantee, threads and the GIL."""

import pickle
import sys
import threading
import time

import numpy as np
import pytest

import dpb

ALL = ["Bandit"] + list(dpb.BASELINES)
SMALL = dict(samples=10, burn_in=20, thin=2)


def make(name, pool, seed=3):
    if name == "Bandit":
        return dpb.Bandit(pool)
    return dpb.BASELINES[name](pool, seed, **SMALL)


def labels_for(batch, theta):
    return (batch.x @ theta > 0).astype(int)


THETA = np.array([0.5, -0.5, 0.5, 0.5])


# --- the learner interface --------------------------------------------------------------------

@pytest.mark.parametrize("name", ALL)
def test_ask_tell_theta_hat(pool, name):
    learner = make(name, pool)
    assert isinstance(learner, dpb.Learner)
    assert learner.round == 0 and learner.dim == 4
    assert learner.theta_hat.tolist() == [0.0] * 4
    batch = learner.ask(6)
    assert len(batch) == 6 and batch.x.shape == (6, 4) and batch.pairs.shape == (6, 2)
    assert batch.indices.dtype == np.int64 and batch.score.dtype == np.float64
    for i in range(6):
        if batch.indices[i] >= 0:  # a pool query: its vector is the pool's candidate, its pair the pool's
            np.testing.assert_array_equal(batch.x[i], pool.candidates[batch.indices[i]])
            assert batch.pairs[i].tolist() == pool.pairs[batch.indices[i]].tolist()
        a, b = batch.pairs[i]
        np.testing.assert_array_equal(batch.x[i], pool.features[a] - pool.features[b])
    learner.tell(batch, labels_for(batch, THETA))
    assert learner.round == 6
    assert learner.theta_hat.shape == (4,) and np.all(np.isfinite(learner.theta_hat))
    assert learner.pool is pool


def test_bandit_score_terms(pool):
    bandit = dpb.Bandit(pool)
    first = bandit.ask(5)
    bandit.tell(first, labels_for(first, THETA))
    batch = bandit.ask(5)
    np.testing.assert_array_equal(batch.score, batch.exploit + batch.explore)
    theta = bandit.theta_hat
    np.testing.assert_allclose(batch.exploit, np.abs(batch.x @ theta), rtol=1e-12)
    v = bandit.design  # V_t: ‖X‖_{V⁻¹} through a Cholesky solve
    L = np.linalg.cholesky(v)
    width = np.linalg.norm(np.linalg.solve(L, batch.x.T), axis=0)
    np.testing.assert_allclose(batch.explore, bandit.alpha * width, rtol=1e-10)
    assert np.all(np.diff(batch.score) <= 0)  # best first


def test_tell_takes_indices_as_well_as_the_batch(pool):
    a, b = dpb.Bandit(pool), dpb.Bandit(pool)
    for _ in range(3):
        qa, qb = a.ask(4), b.ask(4)
        assert qa.indices.tolist() == qb.indices.tolist()
        labels = labels_for(qa, THETA)
        a.tell(qa, labels)
        b.tell(list(qb.indices), [bool(v) for v in labels])  # a list of ints, booleans as labels
        assert a.theta_hat.tolist() == b.theta_hat.tolist()


def test_max_regret_queries_are_off_pool_and_need_the_batch(pool):
    learner = dpb.MaxRegret(pool, 1, **SMALL)
    learner.tell(learner.ask(3), [1, 0, 1])
    batch = learner.ask(3)
    assert batch.indices[0] == -1  # the best pair is built from two samples' optimal trajectories
    with pytest.raises(dpb.InvalidArgument, match=r"dpb.MaxRegret.tell: indices\[0\] = -1 .*pass the Batch"):
        learner.tell(batch.indices, [1, 1, 0])
    learner.tell(batch, [1, 1, 0])
    assert learner.round == 6


def test_compositions(pool, phi):
    for link in ("logistic", "probit"):
        for discount, extra in (("geometric", dict(gamma=0.95)), ("none", {}), ("sliding_window", dict(window=20))):
            for radius, more in (("theorem1", dict(alpha_scale=1.0)), ("theorem1", {}), ("constant", dict(alpha=0.3)),
                                 ("design", {}), ("design", dict(rounds=40, alpha_scale=0.5))):
                for p in (pool, dpb.FixedPool(pool.candidates)):
                    bandit = dpb.Bandit(p, link=link, discount=discount, radius=radius, **extra, **more)
                    batch = bandit.ask(5)
                    bandit.tell(batch, labels_for(batch, THETA))
                    assert bandit.round == 5
                    s = bandit.settings
                    assert (s["link"], s["discount"], s["radius"]) == (link, discount, radius)
    constant = dpb.Bandit(pool, radius="constant", alpha=0.3)
    assert constant.alpha == 0.3
    half = dpb.Bandit(pool)
    full = dpb.Bandit(pool, alpha_scale=1.0)
    assert half.alpha == 0.5 * full.alpha


def test_design_radius_reads_the_design_and_is_narrower(pool):
    # The same answers to three bandits that differ only in the radius: the design radius is
    # never wider than Theorem 1's (proofs/design_radius.md, Theorem 3 (3)), grows with rounds,
    # and scales with alpha_scale.
    theorem1 = dpb.Bandit(pool, gamma=0.9, alpha_scale=1.0)
    each = dpb.Bandit(pool, gamma=0.9, radius="design")
    many = dpb.Bandit(pool, gamma=0.9, radius="design", rounds=100)
    half = dpb.Bandit(pool, gamma=0.9, radius="design", rounds=100, alpha_scale=0.5)
    for _ in range(10):
        batch = theorem1.ask(5)
        labels = labels_for(batch, THETA)
        for b in (theorem1, each, many, half):
            b.tell(batch.indices, labels)
        assert each.alpha < many.alpha < theorem1.alpha
        assert half.alpha == 0.5 * many.alpha
    assert many.settings["rounds"] == 100 and each.settings["rounds"] is None
    again = pickle.loads(pickle.dumps(many))
    assert again.alpha == many.alpha and again.settings == many.settings
    # A state pickled before `rounds` existed has 15 settings: it still loads.
    pool_, spec, state = theorem1.__getstate__()
    old = dpb.Bandit.__new__(dpb.Bandit)
    old.__setstate__((pool_, spec[:15], state))
    assert old.alpha == theorem1.alpha and old.settings == theorem1.settings
    with pytest.raises(dpb.FormatError, match="settings, not 15 or 16"):
        dpb.Bandit.__new__(dpb.Bandit).__setstate__((pool_, spec[:14], state))


def test_paper_dpb_has_the_published_settings(pool):
    learner = dpb.paper_dpb(pool)
    assert learner.settings["gamma"] == 0.99 and learner.settings["alpha_scale"] == 0.5
    assert learner.c_mu == 0.2 and learner.D == 1.4
    same = dpb.Bandit(pool, gamma=0.99, alpha_scale=0.5, lam=1.0, delta=0.7, S=1.0, D=1.4, c_mu=0.2)
    assert learner.alpha == same.alpha
    assert learner.ask(10).indices.tolist() == same.ask(10).indices.tolist()
    assert dpb.make_learner("DPB", pool).settings == learner.settings
    with pytest.raises(dpb.InvalidArgument, match="dpb.paper_dpb: pool must be a dpb.PairPool"):
        dpb.paper_dpb(dpb.FixedPool(pool.candidates))


def test_make_learner_by_name(pool):
    for name in dpb.ALGORITHMS:
        learner = dpb.make_learner(name, pool, seed=2)
        assert isinstance(learner, dpb.Learner)
    assert type(dpb.make_learner("Greedy", pool, seed=2, samples=10)).__name__ == "Greedy"
    with pytest.raises(dpb.InvalidArgument, match="name = 'Greed' must be one of DPB, Greedy"):
        dpb.make_learner("Greed", pool)
    with pytest.raises(dpb.InvalidArgument, match="settings samples are given but 'DPB'"):
        dpb.make_learner("DPB", pool, samples=3)


def test_a_seed_reproduces_a_baseline(pool):
    runs = []
    for _ in range(2):
        learner = dpb.Information(pool, 9, **SMALL)
        trace = []
        for _ in range(3):
            batch = learner.ask(4)
            learner.tell(batch, labels_for(batch, THETA))
            trace.append((batch.indices.tolist(), learner.theta_hat.tolist()))
        runs.append(trace)
    assert runs[0] == runs[1]
    other = dpb.Information(pool, 10, **SMALL)
    assert other.ask(4).indices.tolist() != runs[0][0][0] or other.theta_hat.tolist() == [0.0] * 4


# --- pools, memory orders and dtypes -----------------------------------------------------------

def test_pool_views_are_read_only_and_copies_of_the_input(phi):
    pool = dpb.PairPool.halves(phi)
    assert len(pool) == pool.size == 100 and pool.dim == 4
    np.testing.assert_array_equal(pool.features, phi)
    np.testing.assert_array_equal(pool.candidates, phi[:100] - phi[100:])
    assert pool.pairs.tolist() == [[i, i + 100] for i in range(100)]
    assert not pool.features.flags.writeable
    with pytest.raises(ValueError):
        pool.features[0, 0] = 1.0
    original = phi.copy()
    phi[0, 0] = 99.0  # the pool kept its own copy
    np.testing.assert_array_equal(pool.features, original)


def test_either_memory_order_and_strided_views_give_the_same_pool(phi):
    reference = dpb.PairPool.halves(phi)
    fortran = np.asfortranarray(phi)
    assert fortran.flags.f_contiguous and not fortran.flags.c_contiguous
    wide = np.zeros((200, 8))
    wide[:, ::2] = phi  # a strided view: every other column
    reversed_rows = phi[::-1][::-1]
    for variant in (fortran, wide[:, ::2], reversed_rows, phi.astype(np.float32).astype(np.float64)):
        pool = dpb.PairPool.halves(variant)
        np.testing.assert_array_equal(pool.features, variant)
    np.testing.assert_array_equal(dpb.PairPool.halves(fortran).candidates, reference.candidates)
    backwards = phi[::-1]  # negative strides
    np.testing.assert_array_equal(dpb.PairPool.halves(backwards).features, backwards)


def test_dtypes_that_float64_holds_exactly_are_accepted():
    ints = np.arange(24).reshape(12, 2)
    for dtype in (np.int8, np.int16, np.int32, np.int64, np.uint8, np.uint32, np.float16, np.float32):
        pool = dpb.FixedPool(ints.astype(dtype))
        np.testing.assert_array_equal(pool.candidates, ints.astype(np.float64))
    big = np.array([[2**53, 1], [3, 4]], dtype=np.int64)
    assert dpb.FixedPool(big).candidates[0, 0] == 2.0**53
    nested = [[1.0, 2.0], [3.0, 4.0]]  # a list of lists is read as an array
    np.testing.assert_array_equal(dpb.FixedPool(nested).candidates, np.array(nested))


@pytest.mark.parametrize("value, message", [
    (np.array([[2**53 + 1, 1], [3, 4]], dtype=np.int64), "has dtype int64 with values beyond 2\\*\\*53"),
    (np.array([[1, 2], [3, 4]], dtype=np.uint64) + np.uint64(2**60), "has dtype uint64 with values beyond 2\\*\\*53"),
    (np.ones((3, 2), dtype=np.complex128), "has dtype complex128 but must hold real numbers"),
    (np.ones((3, 2), dtype=bool), "has dtype bool but must hold real numbers"),
    (np.ones((3, 2), dtype=np.longdouble), "has dtype float128 but must hold real numbers"),
    (np.array([["a", "b"]]), "has dtype <U1 but must hold real numbers"),
    (np.ones(3), "has shape \\(3,\\) but must be 2-D, \\(n, d\\)"),
    (np.ones((2, 3, 4)), "has shape \\(2, 3, 4\\) but must be 2-D"),
    ([[1.0, 2.0], [3.0]], "is not an array of numbers"),
])
def test_bad_arrays_are_refused_with_the_argument_named(value, message):
    with pytest.raises(dpb.InvalidArgument, match="dpb.FixedPool: X " + message):
        dpb.FixedPool(value)


def test_values_the_library_refuses():
    with pytest.raises(dpb.InvalidArgument, match="features"):
        dpb.PairPool.halves(np.array([[np.nan, 1.0], [2.0, 3.0]]))
    with pytest.raises(dpb.InvalidArgument, match="even number"):
        dpb.PairPool.halves(np.ones((3, 2)))
    with pytest.raises(dpb.InvalidArgument, match="pair 1 = \\(0, 0\\) compares a trajectory with itself"):
        dpb.PairPool(np.eye(3), [[0, 1], [0, 0]])
    with pytest.raises(dpb.InvalidArgument, match="pairs has shape \\(2, 3\\) but must be \\(K, 2\\)"):
        dpb.PairPool(np.eye(3), [[0, 1, 2], [0, 1, 2]])
    with pytest.raises(dpb.InvalidArgument, match="pairs has dtype float64 but must hold integers"):
        dpb.PairPool(np.eye(3), [[0.0, 1.0]])


# --- bad input to a learner, and the strong guarantee --------------------------------------

def settings_errors():
    return [
        (dict(link="cauchit"), "dpb.Bandit: link = 'cauchit' must be 'logistic' or 'probit'"),
        (dict(discount="exponential"), "discount = 'exponential' must be"),
        (dict(radius="huge"), "radius = 'huge' must be 'theorem1', 'design' or 'constant'"),
        (dict(rounds=10), "rounds = 10 is given but radius = 'theorem1'"),
        (dict(radius="design", rounds=0), "rounds = 0 must be >= 1"),
        (dict(gamma=1.5), "gamma = 1.5 must be in \\(0, 1\\)"),
        (dict(discount="none", gamma=0.9), "gamma = 0.9 is given but discount = 'none' has no gamma"),
        (dict(discount="sliding_window"), "window is required for discount = 'sliding_window'"),
        (dict(window=5), "window = 5 is given but discount = 'geometric'"),
        (dict(discount="sliding_window", window=0), "window"),
        (dict(radius="constant"), "alpha is required for radius = 'constant'"),
        (dict(alpha=1.0), "alpha = 1.0 is given but radius = 'theorem1'"),
        (dict(radius="constant", alpha=1.0, alpha_scale=0.5), "alpha_scale = 0.5 is given but radius = 'constant'"),
        (dict(alpha_scale=0.0), "alpha_scale = 0.0 must be finite and > 0"),
        (dict(alpha_scale=float("nan")), "alpha_scale = nan must be finite and > 0"),
        (dict(lam=0.0), "lambda = 0 must be finite and > 0"),
        (dict(delta=1.0), "delta = 1 must be in \\(0, 1\\)"),
        (dict(S=-1.0), "S = -1 must be finite and > 0"),
        (dict(D=float("inf")), "D = inf must be finite and > 0"),
        (dict(c_mu=0.0), "c_mu = 0 must be finite and > 0"),
        (dict(exact_answers=0), "exact_answers = 0 must be >= 1"),
    ]


@pytest.mark.parametrize("settings, message", settings_errors())
def test_bad_settings_are_refused(pool, settings, message):
    with pytest.raises(dpb.InvalidArgument, match=message):
        dpb.Bandit(pool, **settings)


def test_wrong_types_are_type_errors(pool):
    with pytest.raises(TypeError):
        dpb.Bandit(pool, gamma="0.9")
    with pytest.raises(TypeError):
        dpb.Bandit(pool).ask(2.5)
    with pytest.raises(dpb.InvalidArgument, match="dpb.Bandit: pool must be a dpb.PairPool or a dpb.FixedPool, not ndarray"):
        dpb.Bandit(np.ones((4, 2)))
    with pytest.raises(dpb.InvalidArgument, match="dpb.Greedy: pool must be a dpb.PairPool"):
        dpb.Greedy(dpb.FixedPool(np.ones((4, 2))))
    with pytest.raises(dpb.InvalidArgument, match="dpb.Greedy: B is given but dpb.Greedy has no shortlist"):
        dpb.Greedy(pool, 1, B=5)
    with pytest.raises(TypeError):
        dpb.Greedy(pool, -1)  # a seed is a non-negative 64-bit integer


@pytest.mark.parametrize("name", ALL)
def test_bad_calls_leave_the_learner_as_it_was(pool, name):
    learner = make(name, pool)
    first = learner.ask(4)
    learner.tell(first, labels_for(first, THETA))
    before = learner.save()
    bad_calls = [
        (lambda: learner.ask(0), "b = 0 must be in \\[1, K = 100\\]"),
        (lambda: learner.ask(101), "b = 101 must be in \\[1, K = 100\\]"),
        (lambda: learner.tell([0, 1], [1]), "1 label|labels|size"),
        (lambda: learner.tell([0, 1], [1, 2]), "labels\\[1\\] = 2 must be 0 \\(B preferred\\) or 1"),
        (lambda: learner.tell([0, 100], [1, 0]), "indices\\[1\\] = 100 is not a candidate of the pool \\(K = 100\\)"),
        (lambda: learner.tell([0.0, 1.0], [1, 0]), "indices has dtype float64 but must hold integers"),
        (lambda: learner.tell([[0, 1]], [1, 0]), "indices has shape \\(1, 2\\) but must be 1-D"),
        (lambda: learner.tell([0, 1], [0.5, 1.0]), "labels has dtype float64 but must hold integers"),
        (lambda: learner.tell([], []), "empty|no quer|at least"),
        (lambda: learner.load(b"not a state"), "state"),
        (lambda: learner.load(before[:-20]), "state|truncated|checksum"),
    ]
    for call, message in bad_calls:
        with pytest.raises(ValueError, match=message):
            call()
        assert learner.save() == before
    other = make(name, dpb.PairPool.halves(np.random.default_rng(1).normal(size=(50, 4))))
    with pytest.raises(dpb.InvalidArgument):
        learner.load(other.save())  # a state of another pool size
    assert learner.save() == before
    batch = learner.ask(3)  # and it goes on working
    learner.tell(batch, labels_for(batch, THETA))
    assert learner.round == 7


# --- saving and pickling ---------------------------------------------------------------------

def continue_run(learner, batches=3):
    trace = []
    for _ in range(batches):
        batch = learner.ask(4)
        learner.tell(batch, labels_for(batch, THETA))
        trace.append((batch.indices.tolist(), batch.score.tolist(), learner.theta_hat.tolist()))
    return trace


@pytest.mark.parametrize("name", ALL)
def test_save_load_and_pickle_continue_bit_identically(pool, name):
    learner = make(name, pool)
    continue_run(learner, 2)
    state = learner.save()
    assert isinstance(state, bytes)
    loaded = make(name, pool)
    loaded.load(state)
    unpickled = pickle.loads(pickle.dumps(learner))
    assert type(unpickled) is type(learner) and unpickled.round == learner.round
    assert unpickled.settings == learner.settings
    expected = continue_run(learner)
    assert continue_run(loaded) == expected
    assert continue_run(unpickled) == expected


def test_pools_pickle(pool):
    again = pickle.loads(pickle.dumps(pool))
    np.testing.assert_array_equal(again.features, pool.features)
    assert again.pairs.tolist() == pool.pairs.tolist()
    fixed = dpb.FixedPool(pool.candidates)
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(fixed)).candidates, fixed.candidates)


def test_a_state_of_other_settings_is_refused(pool):
    state = dpb.Bandit(pool, lam=1.0).save()
    other = dpb.Bandit(pool, lam=2.0)
    with pytest.raises(dpb.InvalidArgument, match="lambda"):
        other.load(state)
    with pytest.raises(dpb.FormatError):
        dpb.Greedy(pool, 1).load(state)  # another learner's kind


# --- threads and the GIL -----------------------------------------------------------------------

def steps_during(call, repeats):
    """How many Python steps another thread ran strictly inside a call of ``call()`` (each call
    timed in its own thread), over up to ``repeats`` calls, stopping at the first call inside which
    one ran. The interpreter's forced switches are pushed out of the way (a switch interval of
    100 s), and the other thread hands the GIL back after every step, so it can run only while the
    calling thread has released the GIL: a call that holds it throughout lets no step run, however
    often it is repeated. Repeating lets a loaded machine schedule the other thread at all."""
    windows, ticks = [], []
    stop = threading.Event()

    def worker():
        for _ in range(repeats):
            start = time.perf_counter()
            call()
            windows.append((start, time.perf_counter()))
            if any(start < t < windows[-1][1] for t in list(ticks)):
                break
        stop.set()

    def counter():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0)  # releases the GIL

    interval = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        threads = [threading.Thread(target=counter), threading.Thread(target=worker)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=300)
    finally:
        sys.setswitchinterval(interval)
    return sum(any(a < t < b for a, b in windows) for t in ticks)


def test_the_gil_is_released_during_the_work():
    rng = np.random.default_rng(5)
    pool = dpb.PairPool.halves(rng.normal(size=(40000, 4)))
    learner = dpb.Information(pool, 1, samples=500, burn_in=20000, thin=20)
    first = learner.ask(10)
    learner.tell(first, labels_for(first, THETA))
    batch = learner.ask(10)
    labels = labels_for(batch, THETA)
    # The control: a binding that holds the GIL (a metric over 2·10⁶ candidates) lets no step run,
    # so the count can tell the two apart.
    x = rng.normal(size=(2000000, 4))
    assert steps_during(lambda: dpb.best_query_value(x, THETA), repeats=5) == 0
    assert steps_during(lambda: learner.tell(batch, labels), repeats=50) > 0   # 30,000 Metropolis steps
    assert steps_during(lambda: learner.ask(10), repeats=50) > 0               # mutual information, K = 20,000, M = 500
    bandit = dpb.Bandit(pool)
    assert steps_during(lambda: bandit.ask(10), repeats=500) > 0


def test_one_learner_from_several_threads_is_serialised(pool):
    """Concurrent calls on one learner run one at a time: the result is a valid learner whose
    round counts every answer."""
    learner = dpb.Bandit(pool)
    errors = []

    def work():
        try:
            for _ in range(20):
                batch = learner.ask(2)
                learner.tell(batch, labels_for(batch, THETA))
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not errors
    assert learner.round == 4 * 20 * 2
