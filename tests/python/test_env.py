"""The environments' features from Python: the same sets as the C++ library's, on any thread count."""

import numpy as np
import pytest

import dpb


def environments():
    envs = [dpb.env.Driver]
    if dpb.env.has_tosser:
        envs.append(dpb.env.Tosser)
    if dpb.env.has_avoiding:
        envs.append(dpb.env.Avoiding)
    return envs


@pytest.mark.parametrize("cls", environments(), ids=lambda c: c.__name__)
def test_features_are_the_item_seeds_features(cls):
    env = cls()
    n = 6 if cls.__name__ != "Driver" else 50
    phi = env.features(n, 3, threads=2)
    assert phi.shape == (n, env.dim) and np.all(np.isfinite(phi))
    assert env.features(n, 3, threads=1).tolist() == phi.tolist()
    assert cls.name == cls.__name__.lower()
    if hasattr(cls, "feature_names"):  # Driver and Tosser name theirs
        assert len(cls.feature_names) == env.dim
    assert env.features(n, 4, threads=1).tolist() != phi.tolist()


def test_the_module_is_built_with_every_environment_the_library_is():
    # scripts/test builds the library with Tosser and Avoiding; the module must carry them too.
    assert dpb.env.has_tosser and dpb.env.has_avoiding


def test_driver_features_and_its_cache(tmp_path):
    env = dpb.env.Driver()
    first = env.features(100, 1, cache=str(tmp_path))
    files = list(tmp_path.iterdir())
    assert len(files) == 1 and files[0].name.startswith("driver-n100-seed1-")
    assert env.features(100, 1, cache=str(tmp_path)).tolist() == first.tolist()
    lane, speed, heading, other = first.T
    assert np.all((lane > 0) & (lane <= 1)) and np.all(speed >= 0) and np.all(np.abs(heading) <= 1)
    assert np.all((other >= 0) & (other <= 1))
    assert "driver features" in env.parameters
    with pytest.raises(dpb.InvalidArgument, match="n = 0 must be >= 1"):
        env.features(0, 1)
