"""Only what pyproject.toml cannot say: the wheel leaves out the test modules (``test_*.py``, and a folder's
``conftest.py`` of fixtures), which live beside the code they test; and an editable install is strict by
default, a tree of links laid out as the wheel installs the package (build/__editable__.*), so that tools that
walk the package's folder (lint-imports, run from the checkout) see every subpackage that package-dir maps from
its own top-level folder.  Adding a module then needs the editable install again (make does it when
pyproject.toml changes); ``pip install -e . --config-settings editable_mode=lenient`` still gives the other
kind."""
import warnings

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.command.editable_wheel import InformationOnly, editable_wheel

# `pip install -e .` cautions that a folder named like the package in the working directory could shadow it;
# the checkout has none (the package tririse is the folder cli/), so the caution is noise
warnings.filterwarnings("ignore", "Editable installation", InformationOnly)


class BuildPyWithoutTests(build_py):
    def find_package_modules(self, package, package_dir):
        return [m for m in super().find_package_modules(package, package_dir)
                if not m[1].startswith("test_") and m[1] != "conftest"]


class StrictEditable(editable_wheel):
    def finalize_options(self):
        self.mode = self.mode or "strict"
        super().finalize_options()


setup(cmdclass={"build_py": BuildPyWithoutTests, "editable_wheel": StrictEditable})
