"""The extension half of `pip install .` (pyproject.toml has the metadata): the module is
CMake's target sedonset_python, built for the interpreter that runs pip, with the
project's own CMakeLists.txt, so it is the same code as the command line."""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        env = dict(os.environ)
        # SEDONSET_BUILD_DIR: an existing CMake build (the tests pass `make`'s), whose module
        # is brought up to date and installed as it is, for the interpreter it was made for.
        build = os.environ.get("SEDONSET_BUILD_DIR")
        if not build:
            build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
            os.makedirs(build, exist_ok=True)
            flags = ["-DCMAKE_BUILD_TYPE=Release", "-DBUILD_TESTING=OFF", "-DSEDONSET_BENCH=OFF",
                     "-DSEDONSET_MPI=OFF", "-DSEDONSET_PYTHON_MODULE=ON", f"-DSEDONSET_MODULE_PYTHON={sys.executable}"]
            flags += os.environ.get("SEDONSET_CMAKE_FLAGS", "").split()
            subprocess.run(["cmake", "-S", HERE, "-B", build, *flags], check=True, env=env)
        jobs = str(os.cpu_count() or 2)
        subprocess.run(["cmake", "--build", build, "--target", "sedonset_python", "-j", jobs], check=True, env=env)
        built = [f for f in os.listdir(os.path.join(build, "python")) if f.startswith("sedonset") and f.endswith(".so")]
        if not built:
            sys.exit("setup.py: CMake built no module (is pybind11-dev installed? scripts/install-deps.sh)")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(build, "python", built[0]), target)


setup(ext_modules=[Extension("sedonset", sources=[])], cmdclass={"build_ext": CMakeBuild})
