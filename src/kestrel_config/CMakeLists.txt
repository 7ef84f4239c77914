cmake_minimum_required(VERSION 3.10)
project(kestrel_config CXX)

find_package(catkin REQUIRED COMPONENTS kestrel_core)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES kestrel_config
  CATKIN_DEPENDS kestrel_core
)

add_library(kestrel_config src/section.cpp src/config.cpp src/scenario.cpp src/realtime.cpp src/udpm_url.cpp
            src/link_loss.cpp src/vehicle_identity.cpp)
target_include_directories(kestrel_config PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(kestrel_config PUBLIC ${catkin_LIBRARIES} yaml-cpp Eigen3::Eigen)
set_target_properties(kestrel_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The links a chain uses, for tools outside the nodes (scripts/lcm-spy).
add_executable(kestrel_link_urls src/link_urls_main.cpp)
target_link_libraries(kestrel_link_urls PRIVATE kestrel_config)
