cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...) in script mode
# Run as a build step: cmake -DKESTREL_CORE_DIR=<src/kestrel_core> -P check_layering.cmake
# Fails the build when a file includes a subsystem its layer may not use.
include(${CMAKE_CURRENT_LIST_DIR}/kestrel_layers.cmake)
foreach(layer IN LISTS KESTREL_LAYERS)
  kestrel_check_layer(${layer} ${KESTREL_CORE_DIR})
endforeach()
