gmix_test(test_repose ${PROJECT_SOURCE_DIR}/tests/main.cpp test_repose.cpp)
target_include_directories(test_repose PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
add_dependencies(test_repose gmix_repose gmix_linear_spring_dashpot gmix_plane gmix_cylinder_shell gmix_velocity_verlet gmix_placement)
