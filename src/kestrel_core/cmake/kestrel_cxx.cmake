# The C++ build settings every package of the workspace shares (included by
# kestrel_core and, through its catkin extras, by every package that finds it).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# The libraries are shared (catkin): without this every call between two
# functions of the same library goes through the PLT and none is inlined,
# in case a preloaded library replaced one of them. Nothing here relies on
# that; the batch runner is about 7 % faster with it (docs/benchmarks.md).
add_compile_options(-fno-semantic-interposition)
