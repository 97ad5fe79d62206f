# The distributed run's pieces, under mpirun on 1 to 4 ranks (GMIX_MPI builds only).
# a test that passes when it prints " 0 failed", run as root if need be
function(gmix_mpi_script_test name)
  add_test(NAME ${name} COMMAND ${ARGN})
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endfunction()
foreach(t test_rcb test_halo test_forces test_run)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE gmix_dist gmix)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/bin)
  foreach(np 1 2 3 4)
    gmix_mpi_script_test(mpi_${t}_np${np} ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np}
      --oversubscribe $<TARGET_FILE:${t}>)
  endforeach()
endforeach()
# test_forces builds its scene from the plugins of the stirred bed
add_dependencies(test_forces gmix_hertz_mindlin gmix_placement gmix_velocity_verlet)
add_dependencies(test_run gmix_hertz_mindlin gmix_placement gmix_velocity_verlet gmix_cylinder_shell
  gmix_hsbr_agitator)
# end to end: mpirun -np N gmix run writes results.h5 and trajectory.h5 equal to the serial
# run's; gmix_mpi_run_test(NAME CONFIG "N..." [gmix run options])
set(compare_h5 ${PROJECT_SOURCE_DIR}/tests/integration/compare_h5.py)
function(gmix_mpi_run_test name config nps)
  foreach(np ${nps})
    gmix_mpi_script_test(${name}_np${np} ${CMAKE_CURRENT_SOURCE_DIR}/run_bitwise.sh
      $<TARGET_FILE:gmix_cli> ${MPIEXEC_EXECUTABLE} ${np} ${config} ${compare_h5} ${ARGN})
  endforeach()
endfunction()
# the stirred bed with its observers
gmix_mpi_run_test(mpi_run_bitwise ${CMAKE_CURRENT_SOURCE_DIR}/bed_observed.yaml "1;2;3;4")
# particles inserted in batches during the run (every process draws the serial run's candidates)
gmix_mpi_run_test(mpi_run_insert ${CMAKE_CURRENT_SOURCE_DIR}/fill_inserted.yaml "2;3")
# the rotating drum: poured (insertion), settled, spun up with its end walls (moving walls)
gmix_mpi_run_test(mpi_run_drum ${PROJECT_SOURCE_DIR}/configs/examples/rotating_drum.yaml "2;4"
  --set time.end=1.0)
# the stirred bed with the agitator as an STL mesh (the mesh geometry's element contacts)
gmix_mpi_run_test(mpi_run_mesh ${PROJECT_SOURCE_DIR}/configs/examples/agitator_mesh.yaml "2;3"
  --set time.end=0.04)
# a process that fails takes every process down (exit code, its line, no hang)
gmix_mpi_script_test(mpi_failure ${CMAKE_CURRENT_SOURCE_DIR}/failure.sh $<TARGET_FILE:gmix_cli>
  ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fill_inserted.yaml)
# checkpoints independent of the process count (stopped during the insertion)
gmix_mpi_script_test(mpi_checkpoint ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint.sh
  $<TARGET_FILE:gmix_cli> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fill_inserted.yaml
  ${compare_h5} 700)
# what the MPI stage of CI builds: the tests above, gmix and the plugins of their scenes
add_custom_target(mpi_tests)
add_dependencies(mpi_tests test_rcb test_halo test_forces test_run gmix_cli gmix_mixing_labels
  gmix_lacey gmix_transport gmix_power_draw gmix_h5md gmix_progress gmix_mesh gmix_energy)
# a study whose cases run on 2 processes each (study key tasks:)
gmix_mpi_script_test(mpi_study_tasks ${CMAKE_CURRENT_SOURCE_DIR}/study_tasks.sh
  $<TARGET_FILE:gmix_cli> ${CMAKE_CURRENT_SOURCE_DIR}/bed_observed.yaml ${compare_h5})
