# Installed by catkin_python_setup() (do not run it by hand): puts the module
# `kestrel` on the devel space's PYTHONPATH.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['kestrel', 'kestrel.plot'], package_dir={'': 'src'}))
