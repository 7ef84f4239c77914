# The subsystem libraries of the core and the only dependencies each may
# have: every folder under include/kestrel/ and src/ is one library
# kestrel_<folder>, and a file in it may include "kestrel/<other>/..." only
# when <other> is the folder itself or reachable through DEPENDS. The
# dependencies run one way (common -> model -> ... -> chain); the evaluation
# library (package kestrel_eval) sits above them and flight code never links it.
#
# Read by CMakeLists.txt (targets and their links) and by check_layering.cmake
# (which runs on every build and fails it on an include that breaks the table).
set(KESTREL_LAYERS common model sim esc attitude trajectory supervisor position predictor links calibration chain)
set(KESTREL_LAYER_common_DEPENDS "")
set(KESTREL_LAYER_model_DEPENDS common)
set(KESTREL_LAYER_sim_DEPENDS model)
set(KESTREL_LAYER_esc_DEPENDS model)
set(KESTREL_LAYER_attitude_DEPENDS model)
set(KESTREL_LAYER_trajectory_DEPENDS common)
set(KESTREL_LAYER_supervisor_DEPENDS trajectory)
set(KESTREL_LAYER_position_DEPENDS supervisor model)
set(KESTREL_LAYER_predictor_DEPENDS common)
# The modelled links between the loops (uplink and telemetry delays), used by
# the in-process chain and by the nodes alike.
set(KESTREL_LAYER_links_DEPENDS common)
set(KESTREL_LAYER_calibration_DEPENDS esc sim)
set(KESTREL_LAYER_chain_DEPENDS sim esc attitude position predictor links)
set(KESTREL_LAYER_eval_DEPENDS chain calibration)

# Flight code: what runs on (or for) the vehicle. These may never reach the
# simulator, the calibration stands, the in-process chain or the evaluation
# library, whatever the table above says.
set(KESTREL_FLIGHT_LAYERS esc attitude trajectory supervisor position predictor)
set(KESTREL_FLIGHT_FORBIDDEN sim calibration chain eval)

# kestrel_layer_closure(<layer> <out-var>): the layer and everything it may use.
function(kestrel_layer_closure layer out)
  set(result ${layer})
  foreach(dep IN LISTS KESTREL_LAYER_${layer}_DEPENDS)
    kestrel_layer_closure(${dep} sub)
    list(APPEND result ${sub})
  endforeach()
  list(REMOVE_DUPLICATES result)
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# kestrel_check_layer(<layer> <folder-with-include-and-src>): fails with the
# file, the include and what the layer may use.
function(kestrel_check_layer layer root)
  kestrel_layer_closure(${layer} allowed)
  if(layer IN_LIST KESTREL_FLIGHT_LAYERS)
    foreach(f IN LISTS KESTREL_FLIGHT_FORBIDDEN)
      if(f IN_LIST allowed)
        message(FATAL_ERROR "layering: flight library kestrel_${layer} may not depend on kestrel_${f} "
                            "(kestrel_layers.cmake gives it: ${allowed})")
      endif()
    endforeach()
  endif()
  file(GLOB_RECURSE files ${root}/include/kestrel/${layer}/*.hpp ${root}/src/${layer}/*.cpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"kestrel/[a-z_]+/")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE ".*\"kestrel/([a-z_]+)/.*" "\\1" used "${line}")
      if(NOT used IN_LIST allowed)
        file(RELATIVE_PATH rel ${root} ${file})
        message(FATAL_ERROR "layering: ${rel} includes kestrel/${used}/ but kestrel_${layer} may use only "
                            "${allowed} (see src/kestrel_core/cmake/kestrel_layers.cmake)")
      endif()
    endforeach()
  endforeach()
endfunction()
