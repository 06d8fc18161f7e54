# Lets catkin put the imav_analysis module on the devel space's Python path.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["imav_analysis"], package_dir={"": "src"}))
