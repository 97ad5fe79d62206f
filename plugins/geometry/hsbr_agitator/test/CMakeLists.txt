gmix_test(test_hsbr ${PROJECT_SOURCE_DIR}/tests/main.cpp test_hsbr.cpp)
target_include_directories(test_hsbr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
add_dependencies(test_hsbr gmix_hsbr_agitator gmix_cylinder_shell gmix_hertz_mindlin gmix_lacey
  gmix_power_draw gmix_packing_fraction gmix_velocity_verlet)
set_tests_properties(test_hsbr PROPERTIES TIMEOUT 900 COST 200)
