find_package(JPEG REQUIRED)  # jpeg target: mapping/jpeg_decoder.cpp
# Every fuzz target's body (fuzz/<target>.cpp) built with the ordinary
# compiler and run over its seeds and kept findings (regressions/<target>/).
foreach(t ${MAPUNC_FUZZ_TARGETS})
  mapunc_fuzz_deps(${t} deps srcs)
  add_executable(fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/${t}.cpp ${srcs} replay_main.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE mapunc_fuzz_seeds ${deps})
  add_test(NAME fuzz.${t}.seeds_and_regressions
           COMMAND fuzz_replay_${t} ${t} ${PROJECT_SOURCE_DIR})
endforeach()
