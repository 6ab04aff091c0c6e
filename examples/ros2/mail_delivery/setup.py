import os
from glob import glob

from setuptools import find_packages, setup

package_name = "mail_delivery"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        (os.path.join("share", package_name, "launch"), glob("launch/*.launch.py")),
        (os.path.join("share", package_name, "config"), glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="ROB301 team",
    maintainer_email="team@example.com",
    description="Mail delivery as a localizer node and a driver node",
    license="MIT",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            f"localizer = {package_name}.localizer:main",
            f"driver = {package_name}.driver:main",
        ],
    },
)
