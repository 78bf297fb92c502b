"""Only what pyproject.toml cannot say: the wheel leaves out the test modules (``test_*.py``), which
live beside the code they test."""
import warnings

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.command.editable_wheel import InformationOnly

# `pip install -e .` cautions that a folder named like the package in the working directory could shadow it;
# the checkout has none (the package tririse is the folder cli/), so the caution is noise
warnings.filterwarnings("ignore", "Editable installation", InformationOnly)


class BuildPyWithoutTests(build_py):
    def find_package_modules(self, package, package_dir):
        return [m for m in super().find_package_modules(package, package_dir) if not m[1].startswith("test_")]


setup(cmdclass={"build_py": BuildPyWithoutTests})
