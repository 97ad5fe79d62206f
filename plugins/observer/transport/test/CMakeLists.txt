gmix_test(test_transport ${PROJECT_SOURCE_DIR}/tests/main.cpp test_transport.cpp)
target_include_directories(test_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(test_transport PRIVATE gmix::fit)
# test-only integrator, built outside the plugin folder so that gmix never scans it
add_library(gmix_prescribed_motion MODULE prescribed_motion.cpp)
target_link_libraries(gmix_prescribed_motion PRIVATE gmix)
set_target_properties(gmix_prescribed_motion PROPERTIES PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/plugins CXX_VISIBILITY_PRESET hidden)
target_compile_definitions(test_transport PRIVATE
  GMIX_TEST_PRESCRIBED="$<TARGET_FILE:gmix_prescribed_motion>")
add_dependencies(test_transport gmix_prescribed_motion gmix_transport gmix_lacey)
set_tests_properties(test_transport PROPERTIES FIXTURES_SETUP transport_results)
