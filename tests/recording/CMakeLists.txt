mapunc_add_test(recording_tests SOURCES bag_test.cpp LIBS mapunc_recording)
