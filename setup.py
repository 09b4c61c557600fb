"""Build the grasp Python package: setuptools for the package, CMake for the _grasp module.

The extension is built by CMake (the project's own CMakeLists.txt, target _grasp), never by
setuptools' compiler: the module links the static grasp_core with the project's flags.

GRASP_CMAKE_BUILD_DIR  reuse this existing CMake build tree (configured with
                       GRASP_BUILD_PYTHON=ON): only `_grasp` is built there, so `make test`
                       compiles the C++ once. Unset: a fresh tree in build/pip/cmake.
GRASP_BUILD_JOBS       parallel jobs for CMake (default 2).

The shipped driver plugins (arm_dh, camera_files) are built too and packaged in
grasp/plugins/, which the package puts on GRASP_PLUGIN_PATH when imported, so that
``grasp.Arm.open("arm_dh", ...)`` works from any installation; so is grasp-driver-host, the
child process of ``isolated=True`` opens.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
# The driver plugins shipped in the package (CMake targets, built into <tree>/plugins), and the
# child process that runs a driver isolated (found beside them).
PLUGINS = ["grasp_arm_dh", "grasp_camera_files"]
DRIVER_HOST = ("grasp_driver_host", "grasp-driver-host")
# Keep setuptools' scratch out of the source tree and away from the CMake tree's files.
PIP_BUILD = ROOT / "build" / "pip"


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        jobs = os.environ.get("GRASP_BUILD_JOBS", "2")
        tree = os.environ.get("GRASP_CMAKE_BUILD_DIR")
        if tree:
            tree = Path(tree).resolve()
            if not (tree / "CMakeCache.txt").exists():
                raise RuntimeError(f"GRASP_CMAKE_BUILD_DIR={tree} is not a configured CMake build tree")
        else:
            tree = PIP_BUILD / "cmake"
            if not (tree / "CMakeCache.txt").exists():
                generator = ["-G", "Ninja"] if shutil.which("ninja") else []
                subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(tree), *generator,
                                       "-DCMAKE_BUILD_TYPE=Release",
                                       f"-DPython3_EXECUTABLE={sys.executable}",
                                       f"-DPYTHON_EXECUTABLE={sys.executable}",
                                       "-DGRASP_BUILD_PYTHON=ON", "-DGRASP_BUILD_TESTS=OFF",
                                       "-DGRASP_BUILD_BENCH=OFF"])
        subprocess.check_call(["cmake", "--build", str(tree), "--target", "_grasp", *PLUGINS, DRIVER_HOST[0],
                               "-j", jobs])
        built = sorted((tree / "python" / "grasp").glob("_grasp*.so"))
        if not built:
            raise RuntimeError(f"CMake built no _grasp module in {tree / 'python' / 'grasp'}")
        dest = Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[-1], dest)
        plugins = dest.parent / "plugins"
        plugins.mkdir(exist_ok=True)
        for name in PLUGINS:
            shutil.copy2(tree / "plugins" / f"{name}.so", plugins / f"{name}.so")
        shutil.copy2(tree / "plugins" / DRIVER_HOST[1], plugins / DRIVER_HOST[1])


PIP_BUILD.mkdir(parents=True, exist_ok=True)
setup(
    ext_modules=[CMakeExtension("grasp._grasp")],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(PIP_BUILD)},
             "egg_info": {"egg_base": str(PIP_BUILD)}},
    zip_safe=False,
)
