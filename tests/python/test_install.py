"""The installed Python module: `cmake --install --component python` into a prefix, and `pip install`
of the source tree through the in-tree PEP 517 backend (src/python/backend) into a virtual
environment, each imported from outside the source and build trees; the backend's wheel and sdist.

DPB_BUILD_DIR names a configured build tree where dpb_python is built (the backend reuses it, so no
test compiles anything); DPB_SOURCE_DIR the source tree (by default the one holding this file).
"""

import json
import os
import re
import subprocess
import sys
import sysconfig
import tarfile
from pathlib import Path

import pytest

BUILD_DIR = os.environ.get("DPB_BUILD_DIR")
SOURCE_DIR = Path(os.environ.get("DPB_SOURCE_DIR") or Path(__file__).resolve().parents[2]).resolve()
EXTENSION = "_dpb" + sysconfig.get_config_var("EXT_SUFFIX")

pytestmark = pytest.mark.skipif(BUILD_DIR is None,
                                reason="DPB_BUILD_DIR (a build tree with dpb_python built) is not set")

#: Imports dpb, runs a small computation and prints the version and where the package and its
#: extension come from.
CHECK = """
import numpy as np, dpb
batch = dpb.Bandit(dpb.PairPool.halves(np.random.default_rng(0).normal(size=(20, 4)))).ask(3)
assert len(batch) == 3 and batch.x.shape == (3, 4), batch
print(dpb.__version__, dpb.__file__, dpb._dpb.__file__, sep="\\n")
"""

#: Calls one of the backend's hooks as a frontend does, from the source directory.
HOOK = """
import json, sys
sys.path.insert(0, "src/python/backend")
import dpb_backend
print(getattr(dpb_backend, sys.argv[1])(*json.loads(sys.argv[2])))
"""


def version():
    """The version CMakeLists.txt states."""
    text = (SOURCE_DIR / "CMakeLists.txt").read_text()
    return re.search(r"project\(\s*dpb\s+VERSION\s+([0-9.]+)", text).group(1)


def environment(**variables):
    """The environment without Python's and pip's settings (ctest sets PYTHONPATH to the build tree)."""
    env = {key: value for key, value in os.environ.items() if not key.startswith(("PYTHON", "PIP_"))}
    env.update(PYTHONNOUSERSITE="1", PYTHONDONTWRITEBYTECODE="1", PIP_CONFIG_FILE=os.devnull, **variables)
    return env


def run(command, cwd, env=None, timeout=120, status=0):
    """Run ``command``, assert its exit status is ``status`` and return its (stdout, stderr)."""
    result = subprocess.run([str(part) for part in command], cwd=cwd, env=env or environment(),
                            capture_output=True, text=True, timeout=timeout)
    assert result.returncode == status, "%s exited %d:\n%s\n%s" % (
        command, result.returncode, result.stdout, result.stderr)
    return result.stdout, result.stderr


def hook(name, *arguments, status=0):
    """(stdout, stderr) of the backend's hook ``name`` called with ``arguments``."""
    return run([sys.executable, "-c", HOOK, name, json.dumps(arguments)], SOURCE_DIR, status=status)


def check_import(python, cwd, inside, env=None):
    """Run CHECK with ``python`` in ``cwd``; assert the version, and that dpb comes from ``inside``."""
    installed_version, *files = run([python, "-c", CHECK], cwd, env)[0].splitlines()
    assert installed_version == version()
    for file in files:
        assert Path(file).resolve().is_relative_to(Path(inside).resolve()), (file, inside)


def source_entries():
    """The names in the source tree's top level and in src/ (where setuptools would put dpb.egg-info)."""
    return sorted(os.listdir(SOURCE_DIR)), sorted(os.listdir(SOURCE_DIR / "src"))


def test_cmake_install_component_python(tmp_path):
    """The component holds every file of src/python/dpb and the extension, and imports from the prefix."""
    prefix = tmp_path / "prefix"
    run(["cmake", "--install", BUILD_DIR, "--component", "python", "--prefix", prefix], tmp_path)
    found = sorted(prefix.glob("**/dpb/__init__.py"))
    assert len(found) == 1, found
    package = found[0].parent
    shipped = {file.name for file in (SOURCE_DIR / "src/python/dpb").iterdir() if file.is_file()}
    assert {"__init__.py", "py.typed"} <= shipped
    assert shipped | {EXTENSION} <= {file.name for file in package.iterdir()}
    check_import(sys.executable, tmp_path, prefix, environment(PYTHONPATH=str(package.parent)))


def test_pip_install_into_venv(tmp_path):
    """pip installs the source tree into a venv, without writing into it, and uninstalls it; no -e."""
    # The venv takes pip (Debian's), wheel and NumPy from the system's site-packages: pip finds the
    # dependency numpy installed there, so --no-index needs no --no-deps.
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", venv], tmp_path)
    python = venv / "bin" / "python"
    pip_install = [python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir"]
    before = source_entries()
    run(pip_install + ["--config-settings", "build-dir=" + BUILD_DIR, "--config-settings", "jobs=1",
                       SOURCE_DIR], tmp_path, timeout=600)
    assert source_entries() == before, "pip install wrote into the source tree"
    check_import(python, tmp_path, venv)
    run([python, "-m", "pip", "uninstall", "-y", "dpb"], tmp_path)
    assert not list(venv.glob("lib/*/site-packages/dpb*"))
    # Without the backend's build_editable, pip 23 would fall back to setup.py develop.
    errors = run(pip_install + ["-e", SOURCE_DIR], tmp_path, status=1)[1]
    assert "dpb has no editable install" in errors
    assert not list(venv.glob("lib/*/site-packages/dpb*"))
    assert source_entries() == before, "pip install -e wrote into the source tree"


def test_wheel(tmp_path):
    """The wheel: its name and tag, its files, RECORD's hashes, WHEEL and METADATA."""
    from wheel.wheelfile import WheelFile

    name = hook("build_wheel", str(tmp_path), {"build-dir": BUILD_DIR, "jobs": "1"})[0].splitlines()[-1]
    assert sys.implementation.name == "cpython"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    tag = "cp{0}{1}-cp{0}{1}-{2}".format(*sys.version_info[:2], platform)
    assert name == "dpb-%s-%s.whl" % (version(), tag)
    dist_info = "dpb-%s.dist-info/" % version()
    with WheelFile(str(tmp_path / name)) as wheel:  # reading a member checks its hash in RECORD
        members = {member: wheel.read(member).decode("utf-8", "replace") for member in wheel.namelist()}
    assert {"dpb/__init__.py", "dpb/py.typed", "dpb/" + EXTENSION, dist_info + "RECORD"} <= set(members)
    assert all(member.startswith(("dpb/", dist_info)) for member in members)
    assert "Root-Is-Purelib: false\nTag: %s\n" % tag in members[dist_info + "WHEEL"]
    fields = set(members[dist_info + "METADATA"].split("\n\n")[0].splitlines())
    assert {"Name: dpb", "Version: " + version(), "Requires-Python: >=3.9", "Requires-Dist: numpy"} <= fields


def test_sdist(tmp_path):
    """The sdist: the files git tracks, and PKG-INFO, below dpb-<version>/."""
    name = hook("build_sdist", str(tmp_path))[0].splitlines()[-1]
    assert name == "dpb-%s.tar.gz" % version()
    tracked = run(["git", "ls-files", "-z"], SOURCE_DIR)[0].split("\0")
    base = "dpb-%s/" % version()
    with tarfile.open(tmp_path / name) as sdist:
        members = set(sdist.getnames())
    expected = {base + file for file in tracked if file and os.path.lexists(SOURCE_DIR / file)}
    assert members == expected | {base + "PKG-INFO"}
    assert {base + "pyproject.toml", base + "src/python/backend/dpb_backend.py"} <= members


@pytest.mark.parametrize("settings, message", [
    ({"jobs": "0"}, "jobs=0 is not a positive whole number"),
    ({"build_dir": "x"}, "unknown config settings build_dir"),
    ({"build-dir": "{tmp}"}, "has no Python module: pybind11 (pybind11-dev)"),
    ({"build-dir": "{tmp}/other"}, "was configured for the sources in /elsewhere, not"),
])
def test_backend_refusals(tmp_path, settings, message):
    """Wrong settings, a tree without the module, a tree of other sources: a clear message, exit 1."""
    (tmp_path / "CMakeCache.txt").write_text("CMAKE_HOME_DIRECTORY:INTERNAL=%s\n" % SOURCE_DIR)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "CMakeCache.txt").write_text("CMAKE_HOME_DIRECTORY:INTERNAL=/elsewhere\n")
    settings = {key: value.format(tmp=tmp_path) for key, value in settings.items()}
    assert message in hook("build_wheel", str(tmp_path), settings, status=1)[1]
