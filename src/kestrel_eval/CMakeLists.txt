cmake_minimum_required(VERSION 3.10)
project(kestrel_eval CXX)

# Pure C++ on the core (Eigen only), like the core; a package of its own so
# that nothing that flies can pick it up with the core's libraries.
find_package(catkin REQUIRED COMPONENTS kestrel_core)
find_package(Eigen3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_eval
  CATKIN_DEPENDS kestrel_core
)

file(GLOB_RECURSE sources CONFIGURE_DEPENDS src/eval/*.cpp)
add_library(kestrel_eval ${sources})
target_include_directories(kestrel_eval PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(kestrel_eval PUBLIC ${catkin_LIBRARIES} Eigen3::Eigen)
set_target_properties(kestrel_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)
