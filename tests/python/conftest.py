"""Shared fixtures of the Python module's tests: the module under test is the one the build tree
holds (PYTHONPATH set by ctest to <build>/python), never a copy from elsewhere."""

import os

import numpy as np
import pytest


def pytest_report_header(config):
    try:
        import dpb
    except ImportError as e:
        return "dpb: not importable (%s)" % e
    return "dpb %s from %s" % (dpb.__version__, os.path.dirname(dpb.__file__))


@pytest.fixture
def phi():
    """200 trajectories with d = 4 features, (200, 4) C-ordered float64."""
    return np.random.default_rng(7).normal(size=(200, 4))


@pytest.fixture
def pool(phi):
    import dpb

    return dpb.PairPool.halves(phi)
