file(GLOB SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(SRCS)
  mapunc_add_test(drive_tests SOURCES ${SRCS} ${CMAKE_CURRENT_SOURCE_DIR}/nuscenes_fixture.cpp
                  LIBS mapunc_drive)
endif()
