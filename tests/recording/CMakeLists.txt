mapunc_add_test(recording_tests SOURCES bag_test.cpp mcap_writer_test.cpp recording_file_test.cpp
                LIBS mapunc_recording)
