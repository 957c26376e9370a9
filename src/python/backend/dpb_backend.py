"""The PEP 517 build backend of the Python module dpb: the project's own CMake build, packed as a wheel.

A frontend calls it from the source directory::

    pip install --no-build-isolation .                                            # a fresh temporary tree
    pip install --no-build-isolation --config-settings build-dir=build/default .  # reuse a built tree

``build_wheel`` configures a Release tree holding the module only (no tests, examples, benchmarks
or study) for the interpreter that runs the backend, builds the target ``dpb_python``, installs the
CMake component ``python`` into a staging prefix and packs the staged package ``dpb/`` into a
wheel. ``build_sdist`` packs the files git tracks. ``build_editable`` refuses: there is no editable
install.

Config settings (pip: ``--config-settings KEY=VALUE``, once per key):

``build-dir=PATH``
    Build in PATH (relative to the source directory) and keep it. A tree already configured there
    is built as it is: it is reconfigured only with the given ``cmake-args``, if any.
``jobs=N``
    The build's parallelism (default 2).
``cmake-args=ARGS``
    Further configure arguments, split like a shell:
    ``"cmake-args=-DDPB_WITH_TOSSER=OFF -DDPB_WITH_AVOIDING=OFF"`` builds the module without the
    environments that need MuJoCo or OMPL/CGAL/Embree.

The version is the one of ``project(dpb VERSION ...)`` in CMakeLists.txt.
"""

import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

__all__ = ["build_editable", "build_sdist", "build_wheel", "get_requires_for_build_sdist",
           "get_requires_for_build_wheel", "prepare_metadata_for_build_wheel"]

#: The configure options of a fresh tree: the module and what it needs, nothing else.
WHEEL_OPTIONS = ["-DCMAKE_BUILD_TYPE=Release", "-DDPB_BUILD_TESTS=OFF", "-DDPB_BUILD_EXAMPLES=OFF",
                 "-DDPB_BUILD_BENCHMARKS=OFF", "-DDPB_WITH_STUDY=OFF", "-DDPB_WITH_PYTHON=ON"]


def fail(message):
    """Stop the build with ``message`` on stderr and a non-zero exit status."""
    raise SystemExit("dpb_backend: " + message)


# --- metadata -------------------------------------------------------------------------------------

def cmake_version():
    """The version stated in CMakeLists.txt's ``project(dpb VERSION x.y.z ...)``."""
    with open("CMakeLists.txt", encoding="utf-8") as file:
        match = re.search(r"project\(\s*dpb\s+VERSION\s+([0-9][0-9.]*)", file.read())
    if match is None:
        fail("CMakeLists.txt has no project(dpb VERSION ...) to take the version from")
    return match.group(1)


def project():
    """The ``[project]`` table of pyproject.toml, with the version filled in from CMakeLists.txt."""
    with open("pyproject.toml", "rb") as file:
        table = dict(tomllib.load(file)["project"])
    if table.pop("dynamic", []) != ["version"] or "version" in table:
        fail('pyproject.toml must declare dynamic = ["version"] and no version: CMakeLists.txt states it')
    table["version"] = cmake_version()
    unsupported = set(table) - {"name", "version", "description", "readme", "requires-python",
                                "dependencies", "license"}
    if unsupported:
        fail("this backend does not support the [project] keys " + ", ".join(sorted(unsupported)))
    return table


def distribution_name(table):
    """``name-version`` as wheel, dist-info and sdist names spell it."""
    return "%s-%s" % (re.sub(r"[-_.]+", "_", table["name"]).lower(), table["version"])


def core_metadata(table):
    """The core metadata (METADATA, PKG-INFO) of the ``[project]`` table ``table``."""
    lines = ["Metadata-Version: 2.1", "Name: " + table["name"], "Version: " + table["version"]]
    if "description" in table:
        lines.append("Summary: " + table["description"])
    if "license" in table:
        lines.append("License: " + table["license"]["text"])
    if "requires-python" in table:
        lines.append("Requires-Python: " + table["requires-python"])
    lines += ["Requires-Dist: " + requirement for requirement in table.get("dependencies", [])]
    text = "\n".join(lines) + "\n"
    if "readme" in table:
        suffix = os.path.splitext(table["readme"])[1]
        kind = {".md": "text/markdown", ".rst": "text/x-rst"}.get(suffix, "text/plain")
        with open(table["readme"], encoding="utf-8") as file:
            text += "Description-Content-Type: %s\n\n%s" % (kind, file.read())
    return text


def wheel_tag():
    """This interpreter's wheel tag, e.g. ``cp311-cp311-linux_x86_64`` (a plain platform tag: the
    extension links the system's libraries, so no manylinux compatibility is claimed)."""
    try:
        from packaging import tags
    except ImportError:
        from wheel.vendored.packaging import tags
    interpreter = next(tags.sys_tags())
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return "%s-%s-%s" % (interpreter.interpreter, interpreter.abi, platform)


# --- the CMake build ------------------------------------------------------------------------------

def settings(config_settings):
    """(build directory or None, jobs, extra configure arguments) from the frontend's config settings."""
    config_settings = config_settings or {}
    unknown = set(config_settings) - {"build-dir", "jobs", "cmake-args"}
    if unknown:
        fail("unknown config settings %s (known: build-dir, jobs, cmake-args)" % ", ".join(sorted(unknown)))
    build_dir = config_settings.get("build-dir")
    jobs = str(config_settings.get("jobs", "2"))
    if not jobs.isdigit() or int(jobs) < 1:
        fail("jobs=%s is not a positive whole number" % jobs)
    cmake_args = config_settings.get("cmake-args", [])
    if isinstance(cmake_args, str):
        cmake_args = [cmake_args]
    cmake_args = [arg for args in cmake_args for arg in shlex.split(args)]
    return (os.path.abspath(build_dir) if build_dir else None), jobs, cmake_args


def run(command, what, hint=""):
    """Run ``command``; if it fails, stop the build saying ``what`` failed, and ``hint``."""
    print("dpb_backend:", " ".join(shlex.quote(part) for part in command), flush=True)
    status = subprocess.run(command).returncode
    if status != 0:
        fail("%s failed (exit status %d); its output is above%s" % (what, status, hint))


def cache_entries(build_dir):
    """The entries ``NAME: value`` of ``build_dir``'s CMakeCache.txt; empty when it has none."""
    entries = {}
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt"), encoding="utf-8") as file:
            for line in file:
                match = re.match(r"([^#/][^:=]*):[A-Z]+=(.*)", line.rstrip("\n"))
                if match:
                    entries[match.group(1)] = match.group(2)
    except FileNotFoundError:
        pass
    return entries


def build_and_stage(build_dir, jobs, cmake_args, staging):
    """Configure ``build_dir`` if it is not a CMake tree yet, build ``dpb_python``, install the
    component ``python`` below ``staging``, and return the staged package directory ``dpb``."""
    cmake = shutil.which("cmake")
    if cmake is None:
        fail("cmake was not found on PATH (Debian: apt-get install cmake)")
    cache = cache_entries(build_dir)
    if not cache:
        generator = ["-G", "Ninja"] if shutil.which("ninja") and "CMAKE_GENERATOR" not in os.environ else []
        run([cmake, "-S", os.getcwd(), "-B", build_dir, *generator, *WHEEL_OPTIONS,
             "-DPython_EXECUTABLE=" + sys.executable, *cmake_args],
            "configuring the CMake tree " + build_dir,
            ". Missing MuJoCo or OMPL/CGAL/Embree? Add --config-settings \"cmake-args=-DDPB_WITH_TOSSER=OFF "
            "-DDPB_WITH_AVOIDING=OFF\". A --config-settings build-dir=PATH keeps the tree and its logs.")
    else:
        sources = cache.get("CMAKE_HOME_DIRECTORY")
        if sources is None or os.path.realpath(sources) != os.path.realpath(os.getcwd()):
            fail("the CMake tree %s was configured for the sources in %s, not %s"
                 % (build_dir, sources, os.getcwd()))
        if cmake_args:
            run([cmake, *cmake_args, build_dir], "reconfiguring the CMake tree %s" % build_dir)
    cache = cache_entries(build_dir)
    site = cache.get("DPB_PYTHON_INSTALL_DIR")
    if site is None:
        fail("the CMake tree %s has no Python module: pybind11 (pybind11-dev) or the Python headers "
             "(python3-dev) were not found for %s, or it is a sanitizer or fuzz tree, or DPB_WITH_PYTHON "
             "is OFF" % (build_dir, sys.executable))
    run([cmake, "--build", build_dir, "--target", "dpb_python", "--parallel", jobs], "building dpb_python")
    run([cmake, "--install", build_dir, "--component", "python", "--prefix", staging],
        "installing the component python")
    package = os.path.join(staging, site, "dpb")
    extension = "_dpb" + sysconfig.get_config_var("EXT_SUFFIX")
    if not os.path.isfile(os.path.join(package, extension)):
        found = [name for name in os.listdir(package) if name.startswith("_dpb")]
        fail("the CMake tree %s built %s, not %s for %s: give a fresh build-dir" % (
            build_dir, ", ".join(found) or "no extension", extension, sys.executable))
    return package


# --- the PEP 517 hooks ----------------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    """Nothing beyond ``[build-system] requires``: CMake and the compilers come from the system."""
    return []


def get_requires_for_build_sdist(config_settings=None):
    """Nothing beyond ``[build-system] requires``."""
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    """Write ``dpb-<version>.dist-info/METADATA`` into ``metadata_directory``; return its name."""
    table = project()
    dist_info = distribution_name(table) + ".dist-info"
    os.makedirs(os.path.join(metadata_directory, dist_info), exist_ok=True)
    with open(os.path.join(metadata_directory, dist_info, "METADATA"), "w", encoding="utf-8") as file:
        file.write(core_metadata(table))
    return dist_info


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    """Build the module with CMake and pack it into ``wheel_directory``; return the wheel's name."""
    from wheel.wheelfile import WheelFile

    build_dir, jobs, cmake_args = settings(config_settings)
    table = project()
    tag = wheel_tag()
    name = "%s-%s.whl" % (distribution_name(table), tag)
    with tempfile.TemporaryDirectory(prefix="dpb-wheel-") as scratch:
        package = build_and_stage(build_dir or os.path.join(scratch, "build"), jobs, cmake_args,
                                  os.path.join(scratch, "staging"))
        with WheelFile(os.path.join(wheel_directory, name), "w") as wheel:
            for root, directories, files in os.walk(package):
                directories.sort()
                for file in sorted(files):
                    path = os.path.join(root, file)
                    wheel.write(path, "dpb/" + os.path.relpath(path, package).replace(os.sep, "/"))
            wheel.writestr(wheel.dist_info_path + "/METADATA", core_metadata(table))
            wheel.writestr(wheel.dist_info_path + "/WHEEL", "Wheel-Version: 1.0\nGenerator: dpb_backend\n"
                           "Root-Is-Purelib: false\nTag: %s\n" % tag)
    return name


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    """Refuse: there is no editable install (without this hook pip 23 falls back to setup.py develop)."""
    fail("dpb has no editable install: `pip install .` builds and installs the module, and a CMake "
         "build tree's python/ directory holds an importable package for PYTHONPATH")


def build_sdist(sdist_directory, config_settings=None):
    """Pack the files git tracks, with PKG-INFO, into ``sdist_directory``; return the archive's name."""
    try:
        listing = subprocess.run(["git", "ls-files", "-z"], capture_output=True, check=True).stdout
    except OSError:
        fail("build_sdist packs the files git tracks, and git was not found on PATH")
    except subprocess.CalledProcessError as error:
        fail("build_sdist packs the files git tracks, and %s is not a git checkout: %s"
             % (os.getcwd(), error.stderr.decode(errors="replace").strip()))
    files = [name for name in listing.decode("utf-8").split("\0") if name and os.path.lexists(name)]
    if "pyproject.toml" not in files:
        fail("build_sdist packs the files git tracks, and git does not track pyproject.toml in "
             + os.getcwd())
    table = project()
    base = distribution_name(table)
    metadata = core_metadata(table).encode("utf-8")
    archive = os.path.join(sdist_directory, base + ".tar.gz")
    with tarfile.open(archive, "w:gz", format=tarfile.PAX_FORMAT) as sdist:
        for name in files:
            sdist.add(name, base + "/" + name, recursive=False, filter=normalized)
        info = tarfile.TarInfo(base + "/PKG-INFO")
        info.size, info.mode, info.mtime = len(metadata), 0o644, os.stat("pyproject.toml").st_mtime
        sdist.addfile(info, io.BytesIO(metadata))
    return base + ".tar.gz"


def normalized(info):
    """An sdist member without the packer's user and group."""
    info.uid = info.gid = 0
    info.uname = info.gname = ""
    return info
