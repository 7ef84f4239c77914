cmake_minimum_required(VERSION 3.10)
project(kestrel_core CXX)

# Catkin is used only to export the libraries to the other packages of the
# workspace; the code itself depends on Eigen alone.
find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
include(cmake/kestrel_cxx.cmake)

# One library per subsystem folder, linked along the table in
# cmake/kestrel_layers.cmake (which the build also enforces on every include).
include(cmake/kestrel_layers.cmake)
set(KESTREL_CORE_LIBRARIES)
foreach(layer IN LISTS KESTREL_LAYERS)
  list(APPEND KESTREL_CORE_LIBRARIES kestrel_${layer})
endforeach()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${KESTREL_CORE_LIBRARIES}
  DEPENDS EIGEN3
  CFG_EXTRAS kestrel_core-extras.cmake
)

# Every build re-reads every include of the core against the layer table.
add_custom_target(kestrel_layering ALL
  COMMAND ${CMAKE_COMMAND} -DKESTREL_CORE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layering.cmake
  COMMENT "Checking the core's layering (cmake/kestrel_layers.cmake)")

foreach(layer IN LISTS KESTREL_LAYERS)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS src/${layer}/*.cpp)
  add_library(kestrel_${layer} ${sources})
  target_include_directories(kestrel_${layer} PUBLIC include)
  target_link_libraries(kestrel_${layer} PUBLIC Eigen3::Eigen)
  foreach(dep IN LISTS KESTREL_LAYER_${layer}_DEPENDS)
    target_link_libraries(kestrel_${layer} PUBLIC kestrel_${dep})
  endforeach()
  set_target_properties(kestrel_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_dependencies(kestrel_${layer} kestrel_layering)
endforeach()

# A link added by hand past the table must not reach flight code either.
foreach(layer IN LISTS KESTREL_FLIGHT_LAYERS)
  get_target_property(links kestrel_${layer} LINK_LIBRARIES)
  foreach(f IN LISTS KESTREL_FLIGHT_FORBIDDEN)
    if("kestrel_${f}" IN_LIST links)
      message(FATAL_ERROR "layering: flight library kestrel_${layer} links kestrel_${f}")
    endif()
  endforeach()
endforeach()

install(TARGETS ${KESTREL_CORE_LIBRARIES} ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

# Unit tests (tests/unit/<subsystem>/) are registered by kestrel_config, which
# loads the shipped YAML files for them; each links its subsystem's library.
