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
