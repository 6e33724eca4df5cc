file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS AND TARGET mapunc_synth)
  mapunc_add_test(synth_tests SOURCES ${SRCS} LIBS mapunc_synth mapunc_common nlohmann_json::nlohmann_json)
endif()

# The independent nuScenes schema checker on a short generated drive (needs python3).
find_program(MAPUNC_PYTHON3 python3)
if(MAPUNC_PYTHON3 AND TARGET mapunc AND EXISTS ${PROJECT_SOURCE_DIR}/../shared/tools/nuscenes_check.py)
  add_test(NAME synth_nuscenes_check
           COMMAND bash -c
                   "d=$(mktemp -d) && \"$0\" synth --out \"$d\" --seed 4 --scenes 3 --duration-s 3 >/dev/null && \"$1\" \"$2\" \"$d\" v1.0-synth; rc=$?; rm -rf \"$d\"; exit $rc"
                   $<TARGET_FILE:mapunc> ${MAPUNC_PYTHON3} ${PROJECT_SOURCE_DIR}/../shared/tools/nuscenes_check.py)
  set_tests_properties(synth_nuscenes_check PROPERTIES TIMEOUT 600)
endif()
