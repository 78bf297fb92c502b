"""Only what pyproject.toml cannot say: the wheel leaves out the test modules (``test_*.py``), which
live beside the code they test."""
from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithoutTests(build_py):
    def find_package_modules(self, package, package_dir):
        return [m for m in super().find_package_modules(package, package_dir) if not m[1].startswith("test_")]


setup(cmdclass={"build_py": BuildPyWithoutTests})
