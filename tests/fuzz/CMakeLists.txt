# libFuzzer targets (GMIX_FUZZ=ON, clang). Each ctest fuzz_<name> runs its target from the seed
# corpus in corpus/<name> (new inputs go to the build tree, never here) for a fixed number of
# inputs with a fixed seed, so that every machine explores the same inputs (a CI run cannot find
# what the last run here did not); GMIX_FUZZ_SECONDS caps the time on a slow machine. Longer
# campaigns: tests/fuzz/README.md.
set(GMIX_FUZZ_SECONDS 120 CACHE STRING "time cap per fuzz target in ctest (s)")
set(GMIX_FUZZ_SCALE 1 CACHE STRING "factor on the number of inputs per fuzz target in ctest")
foreach(spec config:6000 data_file:3000 checkpoint:300 trajectory:1000)
  string(REPLACE ":" ";" spec ${spec})
  list(GET spec 0 name)
  list(GET spec 1 runs)
  math(EXPR runs "${runs} * ${GMIX_FUZZ_SCALE}")
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE gmix hdf5::hdf5)
  target_compile_definitions(fuzz_${name} PRIVATE GMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh
    $<TARGET_FILE:fuzz_${name}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
    ${PROJECT_BINARY_DIR}/fuzz/${name} ${runs} ${GMIX_FUZZ_SECONDS})
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 900)
endforeach()
