mapunc_add_test(recording_tests SOURCES bag_test.cpp LIBS mapunc_recording)
# `mapunc record` against live DDS writers; typed bag helpers (dds/bag_io.hpp).
mapunc_add_test(recording_dds_tests SOURCES record_command_test.cpp bag_io_test.cpp
                LIBS mapunc_dds mapunc_recording mapunc_pipeline)
