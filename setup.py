"""Build step for the compiled ray-casting kernel; everything else is in pyproject.toml.

The extension is optional: without a working C compiler the package still installs and its
scans run on the numpy kernel (`fuzzynav --version` says which ray caster is in use).
"""

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class BuildExt(build_ext):
    """Plain IEEE arithmetic: no contraction to fused multiply-adds, no fast-math."""

    def build_extensions(self) -> None:
        if self.compiler.compiler_type == "unix":
            for ext in self.extensions:
                ext.extra_compile_args = ["-O2", "-ffp-contract=off", "-std=c11"]
        super().build_extensions()


setup(
    ext_modules=[Extension("fuzzynav.sensors._ckernel", ["fuzzynav/sensors/_ckernel.c"],
                           optional=True),
                 Extension("fuzzynav.sensors._cwedge", ["fuzzynav/sensors/_cwedge.c"],
                           optional=True),
                 Extension("fuzzynav.control._cgrid", ["fuzzynav/control/_cgrid.c"],
                           optional=True),
                 Extension("fuzzynav.robot._cplatform", ["fuzzynav/robot/_cplatform.c"],
                           optional=True),
                 Extension("fuzzynav.fuzzy._cfuzzy", ["fuzzynav/fuzzy/_cfuzzy.c"],
                           optional=True)],
    cmdclass={"build_ext": BuildExt},
)
