gmix_add_plugin(hertz_mindlin_rolling src/hertz_mindlin_rolling.cpp)
target_include_directories(gmix_hertz_mindlin_rolling PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
