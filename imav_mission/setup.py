# Lets catkin put the campaign's library (imav_campaign) on the devel space's Python path, so that
# Dask workers started after `imav_source_devel` can import the flight task.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["imav_campaign"], package_dir={"": "src"}))
