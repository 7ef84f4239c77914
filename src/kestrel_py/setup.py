# Installed by catkin_python_setup() (do not run it by hand): puts the module
# `kestrel` (rospy API; kestrel.plot, scripts/plot) and `kestrel_gym` (Gymnasium environments over
# kestrel_sim) on the devel space's PYTHONPATH.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=['kestrel', 'kestrel.plot', 'kestrel_gym', 'kestrel_sweep'], package_dir={'': 'src'}))
