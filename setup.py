"""Builds the extension module csrbf._csrbf with CMake for pip / setuptools.

The CMake build directory is $CSRBF_BUILD_DIR when set (reuse a tree that
has already built the library: only the module target is built), else
build/python-module. The module is built for the interpreter running this
script, so `pip install` from a venv or from /usr/bin/python3 gets a module
for that interpreter.
"""

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version() -> str:
    cmake = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(csrbfcodec VERSION ([0-9.]+)", cmake).group(1)


def cached_python(cache: Path) -> str:
    """The interpreter an existing CMake tree found, or ''."""
    if not cache.exists():
        return ""
    m = re.search(r"^_?Python_EXECUTABLE:\w+=(.*)$", cache.read_text(), re.MULTILINE)
    return os.path.realpath(m.group(1)) if m else ""


class CMakeExtension(Extension):
    def __init__(self, name: str):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        build_dir = Path(os.environ.get("CSRBF_BUILD_DIR", "build/python-module"))
        if not build_dir.is_absolute():
            build_dir = ROOT / build_dir
        cache = build_dir / "CMakeCache.txt"
        python = os.path.realpath(sys.executable)
        args = ["-DCSRBF_PYTHON=ON"]
        if not cache.exists():
            args += ["-DCMAKE_BUILD_TYPE=Release", "-DCSRBF_BUILD_TESTS=OFF", "-DCSRBF_BUILD_BENCHMARKS=OFF"]
        if cached_python(cache) != python:
            args.append(f"-DPython_EXECUTABLE={python}")
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build_dir), *args], check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "csrbf_python",
                        "-j", str(os.cpu_count() or 1)], check=True)
        built = build_dir / "python" / "csrbf" / ("_csrbf" + sysconfig.get_config_var("EXT_SUFFIX"))
        dest = Path(self.get_ext_fullpath(ext.name))
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, dest)


setup(
    version=project_version(),
    ext_modules=[CMakeExtension("csrbf._csrbf")],
    cmdclass={"build_ext": CMakeBuild},
)
