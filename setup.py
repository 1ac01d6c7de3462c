"""Build step that pyproject.toml cannot express: the C callback extension and the
copy of models/evvt.xml into the package (so a non-editable install finds it)."""
import shutil
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_py import build_py


class BuildPyWithModel(build_py):
    """Copy models/evvt.xml to evvt_mj/models/evvt.xml in the build tree."""

    def run(self):
        super().run()
        src = Path(__file__).parent / "models" / "evvt.xml"
        dst = Path(self.build_lib) / "evvt_mj" / "models" / "evvt.xml"
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, dst)


setup(
    ext_modules=[Extension("evvt_mj._native", ["evvt_mj/_native.c"],
                           extra_compile_args=["-O2"], libraries=["m"])],
    cmdclass={"build_py": BuildPyWithModel},
)
