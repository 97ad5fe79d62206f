gmix_test(test_lacey ${PROJECT_SOURCE_DIR}/tests/main.cpp test_lacey.cpp
  ${PROJECT_SOURCE_DIR}/plugins/source/placement/src/psd.cpp)
target_include_directories(test_lacey PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src
  ${PROJECT_SOURCE_DIR}/plugins/source/placement/src)
target_link_libraries(test_lacey PRIVATE gmix::fit)
add_dependencies(test_lacey gmix_lacey gmix_mixing_labels gmix_linear_spring_dashpot gmix_box
  gmix_velocity_verlet)
