"""Maps the top-level policies/ and assets/ into the package (gesture_gym.policies, gesture_gym.assets).

Everything else is in pyproject.toml; this file exists because pyproject cannot list found packages
and mapped ones together.
"""

from setuptools import find_packages, setup

setup(
    packages=[*find_packages(include=["gesture_gym", "gesture_gym.*"]),
              "gesture_gym.assets", "gesture_gym.policies"],
    package_dir={"gesture_gym.assets": "assets", "gesture_gym.policies": "policies"},
)
