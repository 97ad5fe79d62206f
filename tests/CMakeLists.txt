# doctest tests, run by ctest. gmix_test(NAME SOURCES...) builds one test executable.
function(gmix_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gmix fmt::fmt doctest::doctest)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/framework/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    GMIX_TEST_BIN="$<TARGET_FILE:gmix_cli>"
    GMIX_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GMIX_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}"
    GMIX_TEST_PLUGIN_DIR="${GMIX_PLUGIN_BUILD_DIR}"
    GMIX_TEST_ABI_DIR="${PROJECT_BINARY_DIR}/tests/plugin-abi")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/bin)
  add_test(NAME ${name} COMMAND ${name})
  # a test that ran no assertion is a defect (doctest exits non-zero with this flag)
  set_tests_properties(${name} PROPERTIES FAIL_REGULAR_EXPRESSION "assertions: *0 *\\|")
endfunction()

add_subdirectory(unit)
add_subdirectory(plugin-abi)
add_subdirectory(integration)
add_subdirectory(validation)
add_subdirectory(contact-models)
if(GMIX_MPI)
  add_subdirectory(mpi)
endif()
# plugin tests live next to their plugins
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/observer/lacey/test ${PROJECT_BINARY_DIR}/plugin-tests/lacey)
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/geometry/hsbr_agitator/test ${PROJECT_BINARY_DIR}/plugin-tests/hsbr_agitator)
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/observer/transport/test ${PROJECT_BINARY_DIR}/plugin-tests/transport)
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/source/placement/test ${PROJECT_BINARY_DIR}/plugin-tests/placement)
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/geometry/mesh/test ${PROJECT_BINARY_DIR}/plugin-tests/mesh)
add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/observer/repose/test ${PROJECT_BINARY_DIR}/plugin-tests/repose)
