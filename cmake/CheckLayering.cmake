# The layering rule, enforced at configure time: a core library (no DDS)
# must not link the DDS layer or Fast DDS, directly or through another
# library. tests/layering_test.sh checks the includes the same way.

set(MAPUNC_CORE_LIBRARIES
    mapunc_common mapunc_drive mapunc_synth mapunc_mapping mapunc_prediction
    mapunc_metrics mapunc_recording mapunc_viz)
set(MAPUNC_DDS_LIBRARIES mapunc_dds fastrtps fastcdr)

# Appends to OUT_VAR every library `target` links, transitively.
function(mapunc_collect_links target out_var)
  set(seen ${${out_var}})
  set(props LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(props INTERFACE_LINK_LIBRARIES)
  endif()
  foreach(prop ${props})
    get_target_property(libs ${target} ${prop})
    if(NOT libs)
      continue()
    endif()
    foreach(lib ${libs})
      if(lib IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${lib})
      if(TARGET ${lib})
        mapunc_collect_links(${lib} seen)
      endif()
    endforeach()
  endforeach()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

function(mapunc_check_layering)
  foreach(core ${MAPUNC_CORE_LIBRARIES})
    if(NOT TARGET ${core})
      message(FATAL_ERROR "layering: core library ${core} is not defined")
    endif()
    set(links "")
    mapunc_collect_links(${core} links)
    foreach(dds ${MAPUNC_DDS_LIBRARIES})
      if(dds IN_LIST links)
        message(FATAL_ERROR
                "layering: core library ${core} links ${dds}; only the DDS layer (dds/) and "
                "what is built on it (services, tools) may")
      endif()
    endforeach()
  endforeach()
endfunction()
