gmix_test(test_laws ../main.cpp test_laws.cpp)
target_include_directories(test_laws PRIVATE ${PROJECT_SOURCE_DIR}/plugins/contact/hertz_mindlin/src)
gmix_test(test_reference test_reference.cpp)
target_compile_definitions(test_reference PRIVATE GMIX_REFERENCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/reference")
add_dependencies(test_reference gmix_hertz_mindlin
  gmix_linear_spring_dashpot gmix_plane gmix_velocity_verlet)
