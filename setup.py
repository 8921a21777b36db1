"""Maps the top-level policies/ and assets/ into the package (app.policies, app.assets).

Everything else is in pyproject.toml; this file exists because pyproject cannot list found packages
and mapped ones together.
"""

from setuptools import find_packages, setup

setup(
    packages=[*find_packages(include=["app", "app.*"]), "app.assets", "app.policies"],
    package_dir={"app.assets": "assets", "app.policies": "policies"},
)
