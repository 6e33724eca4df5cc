# libFuzzer targets (scripts/fuzz builds them with clang-14 and
# -DMAPUNC_FUZZ=ON into build-fuzz/). Each <target>.cpp defines
# LLVMFuzzerTestOneInput; the ordinary build compiles the same bodies into
# regression tests (tests/fuzz) and builds fuzz_seeds, the corpus writer.
# MAPUNC_FUZZ_TARGETS (top-level CMakeLists.txt) lists the targets.

add_library(mapunc_fuzz_seeds seeds.cpp)
target_include_directories(mapunc_fuzz_seeds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mapunc_fuzz_seeds PUBLIC mapunc_dds ${OpenCV_LIBS})
add_executable(fuzz_seeds write_seeds_main.cpp)
target_link_libraries(fuzz_seeds PRIVATE mapunc_fuzz_seeds)

# What each target's body needs besides itself.
function(mapunc_fuzz_deps target out)
  if(target STREQUAL "cdr_decode")
    set(${out} mapunc_dds PARENT_SCOPE)
  elseif(target STREQUAL "adapters")
    set(${out} mapunc_dds PARENT_SCOPE)
  elseif(target STREQUAL "jpeg")
    set(${out} mapunc_mapping PARENT_SCOPE)
  elseif(target STREQUAL "config_yaml")
    set(${out} mapunc_mapping mapunc_dds PARENT_SCOPE)
  else()
    set(${out} mapunc_drive PARENT_SCOPE)
  endif()
endfunction()

if(MAPUNC_FUZZ)
  foreach(t ${MAPUNC_FUZZ_TARGETS})
    mapunc_fuzz_deps(${t} deps)
    add_executable(fuzz_${t} ${t}.cpp)
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(fuzz_${t} PRIVATE ${deps})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
