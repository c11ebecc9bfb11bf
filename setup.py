"""setup.py - the build step of `pip install .` (pyproject.toml holds the metadata).

The one extension module, jibsim, is the CMake target jibsim_python (python/): its
build_ext configures this repository with CMake for the interpreter that runs the build
(the tests and benchmarks off), builds that target, and puts the module and its type
stub jibsim.pyi into the wheel. The CMake build directory is build/pip/ under the
repository, kept between installs, so that installing again rebuilds only what changed.
CMAKE_ARGS (split on spaces) is passed to the configure step, e.g.
CMAKE_ARGS=-DCMAKE_CXX_COMPILER_LAUNCHER=ccache. JIBSIM_CMAKE_BUILD_DIR names a build
directory of this repository configured already for the same Python (such as build/ of
scripts/setup.sh): the module is then built there, without configuring, and only what is
out of date is compiled.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = Path(__file__).resolve().parent
BUILD = SOURCE / "build" / "pip"


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        module = Path(self.get_ext_fullpath(ext.name)).resolve()
        given = os.environ.get("JIBSIM_CMAKE_BUILD_DIR")
        if given:
            cmake_build = Path(given).resolve()
            if not (cmake_build / "CMakeCache.txt").is_file():
                raise RuntimeError(f"setup.py: JIBSIM_CMAKE_BUILD_DIR={given}: not a configured CMake build directory")
        else:
            cmake_build = BUILD / f"cmake-{sys.implementation.cache_tag}"
            configure = ["cmake", "-S", str(SOURCE), "-B", str(cmake_build),
                         "-DCMAKE_BUILD_TYPE=Release", f"-DPython_EXECUTABLE={sys.executable}",
                         "-DJIBSIM_BUILD_TESTS=OFF", "-DJIBSIM_BUILD_BENCH=OFF",
                         "-DJIBSIM_BUILD_PYTHON=ON", *os.environ.get("CMAKE_ARGS", "").split()]
            subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(cmake_build), "--target", "jibsim_python",
                        "-j", str(os.cpu_count() or 1)], check=True)
        built = cmake_build / "python" / module.name
        if not built.exists():
            raise RuntimeError(f"setup.py: CMake built no {built}")
        module.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, module)
        shutil.copyfile(SOURCE / "python" / "jibsim.pyi", module.parent / "jibsim.pyi")


BUILD.mkdir(parents=True, exist_ok=True)  # egg_info writes there too
setup(ext_modules=[Extension("jibsim", sources=[])],
      cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": str(BUILD)}, "egg_info": {"egg_base": str(BUILD)}})
