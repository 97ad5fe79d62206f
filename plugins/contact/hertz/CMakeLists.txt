gmix_add_plugin(hertz src/hertz.cpp)
target_include_directories(gmix_hertz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
