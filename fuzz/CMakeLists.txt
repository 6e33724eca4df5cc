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

# What each target's body needs besides itself: libraries, and single
# sources of mapunc_mapping (the whole library would be 40 files to build
# with the sanitizers for two functions).
find_package(JPEG REQUIRED)
function(mapunc_fuzz_deps target out_libs out_srcs)
  set(srcs "")
  if(target STREQUAL "cdr_decode" OR target STREQUAL "adapters")
    set(libs mapunc_dds)
  elseif(target STREQUAL "jpeg")
    set(libs mapunc_common ${OpenCV_LIBS} JPEG::JPEG)
    set(srcs ${PROJECT_SOURCE_DIR}/mapping/jpeg_decoder.cpp)
  elseif(target STREQUAL "config_yaml")
    set(libs mapunc_dds)
    set(srcs ${PROJECT_SOURCE_DIR}/mapping/mapper_options.cpp)
  else()
    set(libs mapunc_drive)
  endif()
  set(${out_libs} ${libs} PARENT_SCOPE)
  set(${out_srcs} ${srcs} PARENT_SCOPE)
endfunction()

if(MAPUNC_FUZZ)
  foreach(t ${MAPUNC_FUZZ_TARGETS})
    mapunc_fuzz_deps(${t} deps srcs)
    add_executable(fuzz_${t} ${t}.cpp ${srcs})
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(fuzz_${t} PRIVATE ${deps})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
