file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mapunc_add_test(drive_tests SOURCES ${SRCS} ${CMAKE_CURRENT_SOURCE_DIR}/nuscenes_fixture.cpp
                LIBS mapunc_drive)
# generated_drive_test runs `mapunc synth`.
add_dependencies(drive_tests mapunc)
