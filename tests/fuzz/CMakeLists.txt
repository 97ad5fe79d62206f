# libFuzzer targets (GMIX_FUZZ=ON, clang). Each ctest fuzz_<name> runs its target for a bounded
# time from the seed corpus in corpus/<name> (new inputs go to the build tree, never here).
set(GMIX_FUZZ_SECONDS 30 CACHE STRING "seconds per fuzz target in ctest")
foreach(name config data_file checkpoint trajectory)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE gmix hdf5::hdf5)
  target_compile_definitions(fuzz_${name} PRIVATE GMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh
    $<TARGET_FILE:fuzz_${name}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
    ${PROJECT_BINARY_DIR}/fuzz/${name} ${GMIX_FUZZ_SECONDS})
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 900)
endforeach()
