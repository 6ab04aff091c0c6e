"""Only what pyproject.toml cannot say.

- The package list is every mailsim package found here, plus the repository's top-level maps/ folder,
  installed as mailsim.maps (see [tool.setuptools.package-dir]).
- The camera's gather compiled (``_mailsim_camera``, from mailsim/camera_kernel.c). It is optional:
  where no C compiler is found the install goes on and mailsim.camera gathers with numpy, to the same
  bits, a few times slower. It is a top-level module so that the source tree's mailsim (tests run
  from a checkout) finds it as well as the installed one.
"""

from setuptools import Extension, find_packages, setup
from setuptools.command.build_ext import build_ext


class BuildExt(build_ext):
    def build_extensions(self) -> None:
        # The camera's sums must be the numpy path's to the bit: no fused multiply-adds (camera_kernel.c).
        msvc = self.compiler.compiler_type == "msvc"
        # Nor may sin and cos of one angle become one sincos call: each must be the C library's own, which
        # Python's math.sin and math.cos call.
        args = ["/O2", "/fp:precise"] if msvc else ["-O2", "-ffp-contract=off", "-fno-builtin-sin", "-fno-builtin-cos"]
        for extension in self.extensions:
            extension.extra_compile_args = [*extension.extra_compile_args, *args]
        super().build_extensions()


setup(
    packages=[*find_packages(include=["mailsim", "mailsim.*"]), "mailsim.maps"],
    ext_modules=[Extension("_mailsim_camera", ["mailsim/camera_kernel.c"], optional=True)],
    cmdclass={"build_ext": BuildExt},
)
