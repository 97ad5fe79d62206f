gmix_test(test_linear ../main.cpp test_linear.cpp)
add_dependencies(test_linear gmix_linear_spring_dashpot gmix_box gmix_plane gmix_velocity_verlet gmix_energy)
set_tests_properties(test_linear PROPERTIES TIMEOUT 900)
