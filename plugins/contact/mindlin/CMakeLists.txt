gmix_add_plugin(mindlin src/mindlin.cpp)
target_include_directories(gmix_mindlin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
