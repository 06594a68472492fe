"""`pip install --no-build-isolation .`: tubewatch's Python package (issue 16).

The extension tubewatch._core is built by the project's own CMake (option
TUBEWATCH_PYTHON, pybind11 from Debian's pybind11-dev) in build-python/; this file
only drives it. Debian's pip, setuptools and pybind11, no build isolation: nothing
is downloaded. README.md, "Python", has the commands.
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).parent.resolve()


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    """Builds the module with CMake and copies it where setuptools wants it.

    TUBEWATCH_BUILD_DIR: an existing build tree to build the module in (it is
    configured with TUBEWATCH_PYTHON=ON, nothing else changed); default a fresh
    build-python/ with only what the module needs.
    """

    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        given = os.environ.get("TUBEWATCH_BUILD_DIR")
        build = pathlib.Path(given).resolve() if given else ROOT / "build-python"
        jobs = os.environ.get("TUBEWATCH_JOBS", "2")
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DTUBEWATCH_PYTHON=ON",
                     f"-DPython3_EXECUTABLE={sys.executable}"]
        if not given:
            configure += ["-DCMAKE_BUILD_TYPE=Release", "-DTUBEWATCH_BUILD_TESTS=OFF",
                          "-DTUBEWATCH_BUILD_BENCH=OFF", "-DTUBEWATCH_VIEWER=OFF"]
        cache = build / "CMakeCache.txt"
        if not (given and cache.exists() and "TUBEWATCH_PYTHON:BOOL=ON" in cache.read_text()):
            subprocess.check_call(configure)  # a tree already set up is left as it is
        subprocess.check_call(["cmake", "--build", str(build), "--target", "tubewatch_python", "-j", jobs])
        built = sorted((build / "python" / "tubewatch").glob("_core*.so"))
        if not built:
            raise RuntimeError(f"the module was not built in {build}/python/tubewatch")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[-1], target)


def version():
    for line in (ROOT / "CMakeLists.txt").read_text().splitlines():
        if line.startswith("project(tubewatch VERSION "):
            return line.split()[2]
    return "0.0.0"


setup(
    name="tubewatch",
    version=version(),
    description="Guaranteed monitoring of a drone's flight with interval analysis",
    package_dir={"": "python"},
    packages=["tubewatch"],
    ext_modules=[CMakeExtension("tubewatch._core")],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
    # setuptools' own build directory, away from CMake's build/.
    options={"build": {"build_base": "build-python/setuptools"}},
)
