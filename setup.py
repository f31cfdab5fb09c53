"""Builds the compiled kernels (generated/c/*.c, with the numerical routines they call from
csrc/*.c) into bikegen/_kernels*.so, loaded with ctypes.

The build is optional: without a working C compiler the install still succeeds and bikegen
falls back to the generated numpy kernels (and says so once at run time).
"""

import concurrent.futures
import glob
import os
import re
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
        compile_one = self.compiler.compile
        self.compiler.compile = self._changed_in_parallel(compile_one, ext)
        try:
            super().build_extension(ext)
        except Exception as exc:
            self._warn(exc)
        finally:
            self.compiler.compile = compile_one

    def _changed_in_parallel(self, compile_one, ext):
        """The compiler's compile(), run on the sources whose object file is missing or older
        than the source or a header it includes (directly or through another header, found
        beside the including file or in the include dirs), one compiler process per CPU."""
        def includes(source, seen=None):
            seen = set() if seen is None else seen
            with open(source, encoding="utf-8") as fh:
                names = re.findall(r'^#include "([^"]+)"', fh.read(), re.M)
            for name in names:
                for base in [os.path.dirname(source)] + list(ext.include_dirs):
                    path = os.path.join(base, name)
                    if os.path.exists(path):
                        if path not in seen:
                            seen.add(path)
                            includes(path, seen)
                        break
            return sorted(seen)

        def stale(source, obj):
            if self.force or not os.path.exists(obj):
                return True
            return any(os.path.getmtime(dep) > os.path.getmtime(obj)
                       for dep in [source] + includes(source))

        def compile_changed(sources, output_dir=None, **kwargs):
            objects = self.compiler.object_filenames(sources, output_dir=output_dir or "")
            todo = [s for s, o in zip(sources, objects) if stale(s, o)]
            with concurrent.futures.ThreadPoolExecutor(max(1, os.cpu_count() or 1)) as pool:
                for _ in pool.map(lambda s: compile_one([s], output_dir=output_dir, **kwargs),
                                  todo):
                    pass
            return objects

        return compile_changed

    def get_export_symbols(self, ext):
        return []           # a ctypes library: no Python module init symbol

    @staticmethod
    def _warn(exc):
        sys.stderr.write(f"bikegen: compiled kernels not built ({exc}); numpy kernels will be used\n")


# generated/c: the kernels printed by `make derive`; csrc: the hand-written numerics they call
# (quartic roots, LU, integrators, argument checks), compiled into the same library.
kernels = Extension(
    "bikegen._kernels",
    sources=sorted(glob.glob("generated/c/*.c")) + sorted(glob.glob("csrc/*.c")),
    include_dirs=["generated/c", "csrc"],
    depends=sorted(glob.glob("generated/c/*.h")) + sorted(glob.glob("csrc/*.h")),
    extra_compile_args=["-std=c99", "-O3", "-ffp-contract=off", "-fno-math-errno"],
    py_limited_api=False,
)

# generated/optimal: the trajectory optimizer's point kernels in CasADi's external-function
# convention (bikegen.optimal loads them with casadi.external), a library of their own: about
# 1.3 MB of straight-line code in parts of 250 instructions (derive/analyses/optimal.py),
# compiled at -O1 (8 s of CPU here; the Hessian 2.5x faster than at -O0, as fast as -O2).
optimal = Extension(
    "bikegen._optimal",
    sources=sorted(glob.glob("generated/optimal/*.c")),
    extra_compile_args=["-std=c99", "-O1"],
    py_limited_api=False,
)

setup(ext_modules=[kernels] + ([optimal] if optimal.sources else []),
      cmdclass={"build_ext": OptionalBuildExt})
