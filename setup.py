"""setuptools glue for pyproject.toml: builds the extension with the
project's CMake (target _axzb) in a build folder of the pip route's own,
./build-pip (configured there first, tests and benchmarks off, when it has no
CMakeCache.txt), so that pip never rebuilds the ./build of scripts/setup.sh;
$AXZB_BUILD_DIR names another folder to build in or reuse. Packages the
laid-out BUILD/python/axzb (the .py files, the stubs, py.typed and
_axzb*.so)."""
import os
import pathlib
import shutil
import subprocess

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = pathlib.Path(__file__).resolve().parent
DEFAULT_BUILD = ROOT / "build-pip"
BUILD = pathlib.Path(os.environ.get("AXZB_BUILD_DIR", DEFAULT_BUILD)).resolve()


class CMakeBuildPy(build_py):
    def run(self):
        if not (BUILD / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Release",
                                   "-DAXZB_BUILD_PYTHON=ON", "-DAXZB_BUILD_TESTS=OFF",
                                   "-DAXZB_BUILD_BENCHMARKS=OFF"])
        subprocess.check_call(["cmake", "--build", str(BUILD), "-j2", "--target", "_axzb"])
        target = pathlib.Path(self.build_lib) / "axzb"
        shutil.copytree(BUILD / "python" / "axzb", target, dirs_exist_ok=True)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):  # a platform wheel: it holds a compiled extension
        return True


setup(cmdclass={"build_py": CMakeBuildPy}, distclass=BinaryDistribution,
      options={"build": {"build_base": str(BUILD / "setuptools")},
               "egg_info": {"egg_base": str(BUILD / "setuptools")}})
