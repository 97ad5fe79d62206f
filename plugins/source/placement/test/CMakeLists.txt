gmix_test(test_placement ${PROJECT_SOURCE_DIR}/tests/main.cpp test_placement.cpp
  ../src/psd.cpp ../src/placement.cpp ../src/data_file.cpp)
target_include_directories(test_placement PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
