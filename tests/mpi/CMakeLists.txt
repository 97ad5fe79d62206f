# The distributed run's pieces, under mpirun on 1 to 4 ranks (GMIX_MPI builds only).
foreach(t test_rcb test_halo test_forces test_run)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE gmix_dist gmix)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/bin)
  foreach(np 1 2 3 4)
    add_test(NAME mpi_${t}_np${np} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np}
      --oversubscribe $<TARGET_FILE:${t}>)
    set_tests_properties(mpi_${t}_np${np} PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed"
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endforeach()
# test_forces builds its scene from the plugins of the stirred bed
add_dependencies(test_forces gmix_hertz_mindlin gmix_placement gmix_velocity_verlet)
add_dependencies(test_run gmix_hertz_mindlin gmix_placement gmix_velocity_verlet gmix_cylinder_shell
  gmix_hsbr_agitator)
# end to end: mpirun -np N gmix run, results.h5 and trajectory.h5 against the serial run's
foreach(np 1 2 3 4)
  add_test(NAME mpi_run_bitwise_np${np} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bitwise.sh
    $<TARGET_FILE:gmix_cli> ${MPIEXEC_EXECUTABLE} ${np} ${CMAKE_CURRENT_SOURCE_DIR}/bed_observed.yaml
    ${PROJECT_SOURCE_DIR}/tests/integration/compare_h5.py)
  set_tests_properties(mpi_run_bitwise_np${np} PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
# the stirred bed with the agitator as an STL mesh (the mesh geometry's element contacts)
foreach(np 2 3)
  add_test(NAME mpi_run_mesh_np${np} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bitwise.sh
    $<TARGET_FILE:gmix_cli> ${MPIEXEC_EXECUTABLE} ${np}
    ${PROJECT_SOURCE_DIR}/configs/examples/agitator_mesh.yaml
    ${PROJECT_SOURCE_DIR}/tests/integration/compare_h5.py --set time.end=0.04)
  set_tests_properties(mpi_run_mesh_np${np} PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
# what the MPI stage of CI builds: the tests above, gmix and the plugins of their scenes
add_custom_target(mpi_tests)
add_dependencies(mpi_tests test_rcb test_halo test_forces test_run gmix_cli gmix_mixing_labels
  gmix_lacey gmix_transport gmix_power_draw gmix_h5md gmix_progress gmix_mesh)
# a study whose cases run on 2 processes each (study key tasks:)
add_test(NAME mpi_study_tasks COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_tasks.sh
  $<TARGET_FILE:gmix_cli> ${CMAKE_CURRENT_SOURCE_DIR}/bed_observed.yaml
  ${PROJECT_SOURCE_DIR}/tests/integration/compare_h5.py)
set_tests_properties(mpi_study_tasks PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed"
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
