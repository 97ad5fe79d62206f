gmix_add_plugin(rolling src/rolling.cpp)
target_include_directories(gmix_rolling PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
