gmix_test(test_mesh ${PROJECT_SOURCE_DIR}/tests/main.cpp test_mesh.cpp ../src/trimesh.cpp)
target_include_directories(test_mesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
add_dependencies(test_mesh gmix_mesh gmix_cylinder_shell gmix_plane gmix_hertz_mindlin gmix_velocity_verlet gmix_placement)
