# Options declared once: the strict ini reader and the table that binds each
# options struct's declared keys, prints --help and writes reference.ini; and
# the one way every program parses its command line (CLI11).
find_package(CLI11 REQUIRED)
add_library(slam_config src/ini_file.cpp src/option_table.cpp src/command_line.cpp)
add_library(slam::config ALIAS slam_config)
target_include_directories(slam_config PUBLIC include)
target_link_libraries(slam_config PUBLIC slam::io CLI11::CLI11 PRIVATE mrpt::config)
slam_warnings(slam_config)

slam_test(config_test SOURCES src/ini_file_test.cpp src/option_table_test.cpp src/command_line_test.cpp LIBS slam::config)
