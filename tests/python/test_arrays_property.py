"""Property tests (hypothesis) of how the module reads NumPy arrays: whatever the shape, memory
order, strides and lossless dtype, a pool holds exactly the values of the array it was given."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import dpb

LOSSLESS = st.sampled_from([np.float64, np.float32, np.float16, np.int8, np.int16, np.int32, np.int64,
                            np.uint8, np.uint16, np.uint32])


@st.composite
def arrays(draw):
    dtype = draw(LOSSLESS)
    n = draw(st.integers(2, 30))
    d = draw(st.integers(1, 6))
    if np.issubdtype(dtype, np.floating):
        elements = st.floats(-1e4, 1e4, allow_nan=False, width=np.finfo(dtype).bits)
    else:
        info = np.iinfo(dtype)
        elements = st.integers(max(int(info.min), -2**53), min(int(info.max), 2**53))
    base = draw(hnp.arrays(dtype, (n, d), elements=elements))
    layout = draw(st.sampled_from(["c", "f", "strided", "reversed", "transposed"]))
    if layout == "f":
        return np.asfortranarray(base)
    if layout == "strided":
        wide = np.zeros((n, 2 * d), dtype=dtype)
        wide[:, ::2] = base
        return wide[:, ::2]
    if layout == "reversed":
        return np.ascontiguousarray(base[::-1])[::-1]
    if layout == "transposed":
        return np.ascontiguousarray(base.T).T
    return base


@settings(max_examples=200, deadline=None)
@given(arrays())
def test_a_fixed_pool_holds_exactly_the_values(x):
    pool = dpb.FixedPool(x)
    assert pool.candidates.shape == x.shape
    assert pool.candidates.dtype == np.float64
    assert pool.candidates.tolist() == x.astype(np.float64).tolist()


@settings(max_examples=100, deadline=None)
@given(arrays())
def test_a_pair_pool_holds_exactly_the_differences(x):
    if x.shape[0] % 2:
        x = x[:-1]
    x64 = x.astype(np.float64)
    if not np.all(np.isfinite(x64)):
        return
    pool = dpb.PairPool.halves(x)
    assert pool.features.tolist() == x64.tolist()
    half = x.shape[0] // 2
    assert pool.candidates.tolist() == (x64[:half] - x64[half:]).tolist()


@settings(max_examples=100, deadline=None)
@given(st.lists(st.sampled_from([0, 1]), min_size=1, max_size=8), st.sampled_from([np.int8, np.int64, np.uint8, bool]))
def test_labels_of_any_integer_dtype_give_the_same_learner(labels, dtype):
    phi = np.random.default_rng(1).normal(size=(40, 3))
    a, b = dpb.Bandit(dpb.PairPool.halves(phi)), dpb.Bandit(dpb.PairPool.halves(phi))
    qa, qb = a.ask(len(labels)), b.ask(len(labels))
    a.tell(qa, labels)
    b.tell(qb.indices.astype(np.int32), np.array(labels, dtype=dtype))
    assert a.theta_hat.tolist() == b.theta_hat.tolist()
