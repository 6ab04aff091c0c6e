"""Only what pyproject.toml cannot say: the package list is every mailsim package found here, plus the
repository's top-level maps/ folder, installed as mailsim.maps (see [tool.setuptools.package-dir])."""

from setuptools import find_packages, setup

setup(packages=[*find_packages(include=["mailsim", "mailsim.*"]), "mailsim.maps"])
