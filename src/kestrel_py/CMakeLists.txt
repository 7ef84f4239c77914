cmake_minimum_required(VERSION 3.10)
project(kestrel_py)

# The Python API (module `kestrel`, src/kestrel/): on the devel space's
# PYTHONPATH after `source devel/setup.bash`. Reference: docs/python.md.
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

if(NOT CATKIN_ENABLE_TESTING)
  return()
endif()
get_filename_component(KESTREL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# Unit tests of the pure-Python parts (no ROS master): every
# tests/unit/python/test_*.py is one ctest test (_ctest_kestrel_py_pyunit_<name>),
# run by rosunit (JUnit XML under build/test_results/kestrel_py/).
file(GLOB KESTREL_PY_UNIT_TESTS CONFIGURE_DEPENDS ${KESTREL_ROOT}/tests/unit/python/test_*.py)
list(SORT KESTREL_PY_UNIT_TESTS)
foreach(t IN LISTS KESTREL_PY_UNIT_TESTS)
  get_filename_component(name ${t} NAME_WE)
  set(xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-${name}.xml)
  catkin_run_tests_target("pyunit" ${name} "pyunit-${name}.xml"
    COMMAND "${PYTHON_EXECUTABLE} ${t} --gtest_output=xml:${xml}")
endforeach()

# The Python test nodes of the rostests (tests/integration/*_test.py, used as
# <test pkg="kestrel_py" type="NAME.py">) are found by roslaunch in this
# package's libexec folder of the devel space: linked there.
file(GLOB KESTREL_PY_TEST_NODES CONFIGURE_DEPENDS ${KESTREL_ROOT}/tests/integration/*_test.py)
file(MAKE_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
foreach(t IN LISTS KESTREL_PY_TEST_NODES)
  get_filename_component(name ${t} NAME)
  file(CREATE_LINK ${t} ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/${name} SYMBOLIC)
endforeach()
