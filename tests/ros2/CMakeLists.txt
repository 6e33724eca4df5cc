# ros2/mapunc_msgs: its .msg files stay equivalent to idl/ (the checker is a
# standard-library python3 script; --self-test shows it catches broken files).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME ros2.msg_files_match_the_idl
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/msg_equivalence_test.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME ros2.msg_checker_catches_broken_msg_files
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/msg_equivalence_test.py
                 ${PROJECT_SOURCE_DIR} --self-test)
