"""Builds the compiled kernels (generated/c/*.c) into bikegen/_kernels*.so, loaded with ctypes.

The build is optional: without a working C compiler the install still succeeds and bikegen
falls back to the generated numpy kernels (and says so once at run time).
"""

import glob
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class OptionalBuildExt(build_ext):
    """Build the kernels if a compiler works; warn and carry on if not."""

    def run(self):
        try:
            super().run()
        except Exception as exc:  # no compiler, broken toolchain
            self._warn(exc)

    def build_extension(self, ext):
        try:
            super().build_extension(ext)
        except Exception as exc:
            self._warn(exc)

    def get_export_symbols(self, ext):
        return []           # a ctypes library: no Python module init symbol

    @staticmethod
    def _warn(exc):
        sys.stderr.write(f"bikegen: compiled kernels not built ({exc}); numpy kernels will be used\n")


kernels = Extension(
    "bikegen._kernels",
    sources=sorted(glob.glob("generated/c/*.c")),
    include_dirs=["generated/c"],
    extra_compile_args=["-std=c99", "-O3", "-ffp-contract=off", "-fno-math-errno"],
    py_limited_api=False,
)

setup(ext_modules=[kernels], cmdclass={"build_ext": OptionalBuildExt})
