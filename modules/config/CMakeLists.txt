# Options declared once: the strict ini reader and the table that binds each
# options struct's declared keys, prints --help and writes reference.ini.
add_library(slam_config src/ini_file.cpp src/option_table.cpp)
add_library(slam::config ALIAS slam_config)
target_include_directories(slam_config PUBLIC include)
target_link_libraries(slam_config PUBLIC slam::io PRIVATE mrpt::config)
slam_warnings(slam_config)

slam_test(config_test SOURCES src/ini_file_test.cpp src/option_table_test.cpp LIBS slam::config)
