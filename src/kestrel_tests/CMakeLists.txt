cmake_minimum_required(VERSION 3.10)
project(kestrel_tests CXX)

# The unit tests live in the workspace's tests/unit/<folder>/, one folder per
# library: a core subsystem (kestrel_<folder>), eval, config, runner, or
# nodes (what the nodes share, kestrel_node_common; no ROS master, no LCM
# traffic), or record (kestrel_record: the LCM log converter). Each test
# links the library of its folder; a test that loads the shipped YAML
# (includes kestrel_config/) also links the loader, one that measures a
# flight (includes kestrel/eval/) the evaluation library, one that counts
# allocations (includes kestrel_nodes/alloc_counter.hpp) the counter, whose
# malloc replaces the process's.
find_package(catkin REQUIRED COMPONENTS kestrel_core kestrel_config kestrel_eval kestrel_runner kestrel_nodes kestrel_record)
catkin_package()

if(NOT CATKIN_ENABLE_TESTING)
  return()
endif()
find_package(nlohmann_json 3.2 REQUIRED)  # the runner tests read its JSON

set(KESTREL_UNIT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/unit)
set(KESTREL_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../config)
file(GLOB KESTREL_UNIT_TESTS CONFIGURE_DEPENDS ${KESTREL_UNIT_DIR}/*/test_*.cpp)
foreach(t IN LISTS KESTREL_UNIT_TESTS)
  get_filename_component(name ${t} NAME_WE)
  get_filename_component(dir ${t} DIRECTORY)
  get_filename_component(folder ${dir} NAME)
  if(folder IN_LIST KESTREL_LAYERS)
    set(libs kestrel_${folder})
  elseif(folder STREQUAL "eval" OR folder STREQUAL "config" OR folder STREQUAL "runner")
    set(libs kestrel_${folder})
  elseif(folder STREQUAL "nodes")
    set(libs kestrel_node_common)
  elseif(folder STREQUAL "record")
    set(libs kestrel_record)
  else()
    message(FATAL_ERROR "tests/unit/${folder}/: no library of that name (folders: ${KESTREL_LAYERS} eval config runner nodes record)")
  endif()
  file(STRINGS ${t} uses_config REGEX "#include \"kestrel_config/")
  file(STRINGS ${t} uses_eval REGEX "#include \"kestrel/eval/")
  file(STRINGS ${t} uses_alloc_counter REGEX "#include \"kestrel_nodes/alloc_counter.hpp\"")
  if(uses_config)
    list(APPEND libs kestrel_config)
  endif()
  if(uses_eval)
    list(APPEND libs kestrel_eval)
  endif()
  if(uses_alloc_counter)
    list(APPEND libs kestrel_alloc_counter)
  endif()
  catkin_add_gtest(${name} ${t})
  if(TARGET ${name})
    target_link_libraries(${name} ${libs} gtest_main nlohmann_json::nlohmann_json)
    target_include_directories(${name} PRIVATE ${KESTREL_UNIT_DIR}/fixtures ${catkin_INCLUDE_DIRS})
    target_compile_definitions(${name} PRIVATE KESTREL_CONFIG_DIR="${KESTREL_CONFIG_DIR}")
  endif()
endforeach()
# The fuzz corpus replay runs the fuzz targets' doors (tests/fuzz/, the same
# code scripts/fuzz builds with clang and libFuzzer).
if(TARGET test_fuzz_corpus)
  target_sources(test_fuzz_corpus PRIVATE ${KESTREL_UNIT_DIR}/../fuzz/fuzz_targets.cpp)
  target_link_libraries(test_fuzz_corpus kestrel_config)
endif()

# Shell integration tests: every tests/integration/*.sh is one ctest test
# (_ctest_kestrel_tests_integration_sh_<file>.sh) through catkin's run_tests.py,
# like the rostests of kestrel_nodes. scripts/run_sh_test runs the script from
# the workspace root with a timeout ($SH_TEST_TIMEOUT, default 600 s) and
# writes its JUnit XML under build/test_results/kestrel_tests/ (the last lines
# of output on failure). They need the loopback namespace that scripts/test
# provides (LCM multicast).
set(KESTREL_IT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/integration)
get_filename_component(KESTREL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
file(GLOB KESTREL_SH_TESTS CONFIGURE_DEPENDS ${KESTREL_IT_DIR}/*.sh)
list(SORT KESTREL_SH_TESTS)
foreach(t IN LISTS KESTREL_SH_TESTS)
  get_filename_component(name ${t} NAME)
  get_filename_component(script ${t} ABSOLUTE)
  set(results ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME})
  set(cmd "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/run_sh_test --cwd ${KESTREL_ROOT} --junit ${results}/sh-${name}.xml --log ${results}/sh-${name}.log ${script}")
  catkin_run_tests_target("integration_sh" ${name} "sh-${name}.xml" COMMAND ${cmd} DEPENDENCIES tests)
endforeach()
