gmix_test(test_cli ../main.cpp test_cli.cpp)
add_dependencies(test_cli gmix_cli gmix_linear_spring_dashpot gmix_box gmix_plane gmix_velocity_verlet
  gmix_energy gmix_progress gmix_wrongabi)
set_tests_properties(test_cli PROPERTIES TIMEOUT 600)
add_test(NAME install_layout COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_layout.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_layout PROPERTIES TIMEOUT 900)
# the public headers may change only with a plugin ABI bump (framework/abi.lock)
add_test(NAME abi_lock COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/abi-hash --check ${PROJECT_SOURCE_DIR})
# the kernel is built with hidden visibility: its private types must not be exported
add_test(NAME kernel_exports COMMAND bash -c
  "set -o pipefail; syms=$(nm -DC --defined-only $<TARGET_FILE:gmix> $<TARGET_FILE:gmixfit>) && n=$(echo \"$syms\" | wc -l) && bad=$(echo \"$syms\" | grep -E 'Inserter|Scene::Impl::|anonymous namespace|Builder|Config::parse|read_data_file' || true) && [ -z \"$bad\" ] || { echo \"private symbols exported: $bad\"; exit 1; }; echo \"$n exported symbols, none private\"; echo '1 passed, 0 failed'")
# the kernel and the plugins that do not fit configure without Ceres (GMIX_FIT=OFF): no target
# of that build names Ceres
add_test(NAME kernel_without_ceres COMMAND bash -c
  "set -o pipefail; d=${PROJECT_BINARY_DIR}/nofit_configure && rm -rf $d && ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B $d -G Ninja -DGMIX_FIT=OFF -DGMIX_TESTS=OFF -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON >$d.log 2>&1 && ! grep -qi ceres $d/build.ninja && grep -q libgmix_placement.so $d/build.ninja && ! grep -q libgmix_lacey.so $d/build.ninja && echo '1 passed, 0 failed'")
# the machine benchmark (roofline limits) runs and prints one row per thread count
add_test(NAME bench_machine_smoke COMMAND bash -c
  "set -o pipefail; $<TARGET_FILE:gmix_cli> bench machine --quick --threads 1,2 | grep -cE '^\\| [12] \\| [0-9.]+ ' | grep -qx 2 && echo '1 passed, 0 failed'")
# docs/reference.md is generated from the parse code: it must be current
add_test(NAME reference_docs_current COMMAND bash -c
  "${PROJECT_SOURCE_DIR}/scripts/gen-reference ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/reference.md >/dev/null && diff -u ${PROJECT_SOURCE_DIR}/docs/reference.md ${PROJECT_BINARY_DIR}/reference.md && echo '1 passed, 0 failed'")
# benchmarks are never timed tests: CI only checks that the accuracy sweep and its plot run
add_test(NAME bench_accuracy_smoke COMMAND bash -c
  "$<TARGET_FILE:gmix_cli> bench accuracy --quick --out ${PROJECT_BINARY_DIR}/bench_smoke && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/apps/bench/plot_accuracy.py ${PROJECT_BINARY_DIR}/bench_smoke/accuracy.csv ${PROJECT_BINARY_DIR}/bench_smoke/accuracy.png && test -s ${PROJECT_BINARY_DIR}/bench_smoke/accuracy.png && echo '1 passed, 0 failed'")
# the M(t) plot script runs on a tiny results file
add_test(NAME plot_lacey_smoke COMMAND bash -c
  "$<TARGET_FILE:gmix_cli> run ${PROJECT_SOURCE_DIR}/configs/examples/mixing_box.yaml --out ${PROJECT_BINARY_DIR}/plot_smoke --set particles.0.count=40 --set particles.1.count=40 --set time.end=0.05 >/dev/null 2>&1 && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/apps/plots/plot_lacey.py ${PROJECT_BINARY_DIR}/plot_smoke/results.h5 ${PROJECT_BINARY_DIR}/plot_smoke/lacey.png && test -s ${PROJECT_BINARY_DIR}/plot_smoke/lacey.png && echo '1 passed, 0 failed'")
# every paper config (and the base and demo) passes gmix check
add_test(NAME hsbr_configs_check COMMAND bash -c
  "n=0; for f in ${PROJECT_SOURCE_DIR}/configs/hsbr/*.yaml ${PROJECT_SOURCE_DIR}/configs/hsbr/scale*/*.yaml ${PROJECT_SOURCE_DIR}/configs/calibration/heap_*.yaml ${PROJECT_SOURCE_DIR}/configs/calibration/drum_*.yaml ${PROJECT_SOURCE_DIR}/configs/calibration/tiny_*.yaml; do case $f in */study*.yaml|*/tipgap*.yaml|*/paper_scale*.yaml) continue;; esac; $<TARGET_FILE:gmix_cli> check $f >/dev/null 2>&1 || { echo FAIL: $f; $<TARGET_FILE:gmix_cli> check $f 2>&1 | tail -2; exit 1; }; n=$((n+1)); done; echo \"$n passed, 0 failed\"; [ $n -eq 58 ]")
set_tests_properties(hsbr_configs_check PROPERTIES TIMEOUT 600)
# every study file expands, and every case of it passes gmix check (gmix study --table-only)
add_test(NAME study_configs_check COMMAND bash -c
  "n=0; for f in ${PROJECT_SOURCE_DIR}/configs/hsbr/study*.yaml ${PROJECT_SOURCE_DIR}/configs/hsbr/tipgap_scale*.yaml ${PROJECT_SOURCE_DIR}/configs/hsbr/paper_scale*.yaml ${PROJECT_SOURCE_DIR}/configs/examples/deep_fraction_tiny.yaml ${PROJECT_SOURCE_DIR}/configs/examples/study_tiny.yaml ${PROJECT_SOURCE_DIR}/configs/accuracy/accuracy.yaml ${PROJECT_SOURCE_DIR}/configs/accuracy/friction_scale5.yaml ${PROJECT_SOURCE_DIR}/configs/examples/accuracy_tiny.yaml; do $<TARGET_FILE:gmix_cli> study $f --table-only --out ${PROJECT_BINARY_DIR}/study_configs/$(basename $f .yaml) > ${PROJECT_BINARY_DIR}/study_configs_$(basename $f .yaml).log 2>&1 && grep -q '^  total ' ${PROJECT_BINARY_DIR}/study_configs_$(basename $f .yaml).log || { echo FAIL: $f; tail -3 ${PROJECT_BINARY_DIR}/study_configs_$(basename $f .yaml).log; exit 1; }; n=$((n+1)); done; echo \"$n passed, 0 failed\"; [ $n -eq 13 ]")
set_tests_properties(study_configs_check PROPERTIES TIMEOUT 600)
# the study file's arithmetic fuzzed: every expression gives a number or one clear error, fast
add_test(NAME fuzz_study_arith COMMAND /usr/bin/python3
  ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_study_arith.py ${PROJECT_SOURCE_DIR} 3000)
set_tests_properties(fuzz_study_arith PROPERTIES TIMEOUT 300)
# the transport plots run on the results of the in-situ transport test
add_test(NAME plot_transport_smoke COMMAND bash -c
  "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/apps/plots/plot_transport.py ${PROJECT_BINARY_DIR}/transport_insitu/results.h5 ${PROJECT_BINARY_DIR}/transport_insitu/plots && n=$(ls ${PROJECT_BINARY_DIR}/transport_insitu/plots/*.png | wc -l) && [ $n -eq 4 ] && echo '4 passed, 0 failed'")
set_tests_properties(plot_transport_smoke PROPERTIES FIXTURES_REQUIRED transport_results)
# trajectory output: H5MD, XDMF against the HDF5 datasets, subset writer, failed-run safety
add_test(NAME trajectory_h5md_xdmf COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_check.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/traj_check)
# a rotating drum, analytic and from STL: solid-body rotation, angle of repose, mesh = analytic
add_test(NAME rotating_drum COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rotating_drum.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/drum_check)
set_tests_properties(rotating_drum PROPERTIES TIMEOUT 900 FIXTURES_SETUP drum_results)
# the well-shaped drum mesh (make_drum_stl.py --edge) is closed and consistently oriented
add_test(NAME drum_stl_edge COMMAND bash -c
  "set -o pipefail; /usr/bin/python3 ${PROJECT_SOURCE_DIR}/apps/tools/make_drum_stl.py ${PROJECT_BINARY_DIR}/drum_edge.stl --length 0.024 --edge 0.003 >/dev/null && $<TARGET_FILE:gmix_cli> check ${PROJECT_SOURCE_DIR}/configs/examples/rotating_drum_mesh.yaml --set geometry.0.file=${PROJECT_BINARY_DIR}/drum_edge.stl | grep '3 patches (feature angle 30 deg), 0 open edges, 0 edges with disagreeing normals' >/dev/null && echo '1 passed, 0 failed'")
# the agitator as an STL mesh = the analytic agitator from the same state
add_test(NAME agitator_mesh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/agitator_mesh.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/agitator_mesh)
# hard cases at the accuracy map's edges: stiffest at the advisor's largest dt, softest at the
# highest speed, a start from 0.9 R* overlaps: finite, inside the vessel, no energy gain
add_test(NAME hard_cases COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hard_cases.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/hard_cases)
set_tests_properties(hard_cases PROPERTIES TIMEOUT 900)
# the accuracy-map workflow on a tiny study: gmix study, accuracy_map.py, gmix check's quote
add_test(NAME accuracy_map COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_check.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/accuracy_check)
set_tests_properties(accuracy_map PROPERTIES TIMEOUT 900)
# the Python package (apps/python/gmix) against h5py on a short run
add_test(NAME python_results COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_results.py
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/python_results)
# gmix bench scenes in its tiny smoke mode (the real benchmark is never a test)
add_test(NAME bench_scenes_smoke COMMAND bash -c
  "$<TARGET_FILE:gmix_cli> bench scenes --quick --out ${PROJECT_BINARY_DIR}/bench_scenes_smoke > ${PROJECT_BINARY_DIR}/bench_scenes_smoke.txt 2>&1 && grep -c '^| hsbr | base | 2 |' ${PROJECT_BINARY_DIR}/bench_scenes_smoke.txt && grep -q '^| static_bed | base | 1 | 6790 |' ${PROJECT_BINARY_DIR}/bench_scenes_smoke.txt && echo '1 passed, 0 failed'")
# the thread count does not change a single bit of the result
add_test(NAME threads_bitwise COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/threads_bitwise.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/threads_bitwise)
set_tests_properties(threads_bitwise PROPERTIES RUN_SERIAL TRUE)
# checkpoint/restart: bitwise exactness (stop, SIGTERM, kill -9), refusal, full disk
add_test(NAME checkpoint_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_check.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/restart_check)
set_tests_properties(checkpoint_restart PROPERTIES RUN_SERIAL TRUE)
# offline analysis of a saved trajectory equals the in-situ results bit for bit
add_test(NAME analyze_offline COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyze_check.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/analyze_check)
# gmix plot: report and label snapshots from the checkpoint_restart run's output
add_test(NAME plot_report_smoke COMMAND bash -c
  "rm -rf ${PROJECT_BINARY_DIR}/plot_report && $<TARGET_FILE:gmix_cli> plot ${PROJECT_BINARY_DIR}/restart_check/A/results.h5 --out ${PROJECT_BINARY_DIR}/plot_report --times 0.15,0.3 && test -s ${PROJECT_BINARY_DIR}/plot_report/report.png && test -s ${PROJECT_BINARY_DIR}/plot_report/report.html && test -s ${PROJECT_BINARY_DIR}/plot_report/snapshot_axial_0.300.png && test -s ${PROJECT_BINARY_DIR}/plot_report/snapshot_radial_0.150.png && grep -q lacey_axial ${PROJECT_BINARY_DIR}/plot_report/report.html && echo '1 passed, 0 failed'")
set_tests_properties(checkpoint_restart PROPERTIES FIXTURES_SETUP restart_results)
set_tests_properties(plot_report_smoke PROPERTIES FIXTURES_REQUIRED restart_results)
# ParaView (pvbatch, Debian paraview + python3-paraview; scripts/setup --tests) opens the XDMF
# trajectories: time steps, particle and surface blocks, fields, points == the HDF5 frame
add_test(NAME trajectory_paraview COMMAND bash -c
  "set -o pipefail; command -v pvbatch >/dev/null || { echo 'pvbatch not found: install paraview python3-paraview (scripts/setup --tests)'; exit 1; }; rm -rf ${PROJECT_BINARY_DIR}/pv_check && $<TARGET_FILE:gmix_cli> run ${PROJECT_SOURCE_DIR}/configs/examples/trajectory_box.yaml --out ${PROJECT_BINARY_DIR}/pv_check >/dev/null 2>&1 && pvbatch ${PROJECT_SOURCE_DIR}/apps/tools/pv_check.py ${PROJECT_BINARY_DIR}/pv_check/trajectory.xdmf 2>&1 | grep -v 'Skipping unrecognized\\|no caching' && pvbatch ${PROJECT_SOURCE_DIR}/apps/tools/pv_check.py ${PROJECT_BINARY_DIR}/restart_check/A/trajectory.xdmf 2>&1 | grep -v 'Skipping unrecognized\\|no caching' | tail -2 && pvbatch ${PROJECT_SOURCE_DIR}/apps/tools/pv_check.py ${PROJECT_BINARY_DIR}/drum_check/rotating_drum_mesh/trajectory.xdmf 2>&1 | grep -v 'Skipping unrecognized\\|no caching' | tail -2 && echo '3 passed, 0 failed'")
set_tests_properties(trajectory_paraview PROPERTIES FIXTURES_REQUIRED "restart_results;drum_results")
# the study workflow through Snakemake: local run, no reruns, only touched cases rerun, SIGTERM
# resumed from the checkpoint; then a real single-node Slurm with a cancelled job (needs root to
# start munged/slurmctld/slurmd; scripts/setup --tests installs them)
add_test(NAME study_local COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_check.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/study_local)
add_test(NAME study_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_check.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/study_slurm slurm)
set_tests_properties(study_local study_slurm PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
# the bad-input catalogue: each case one clear line with the right exit code, no crash, no hang
add_test(NAME bad_input COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bad-input/run.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/bad_input
  ${PROJECT_BINARY_DIR}/tests/plugin-abi)
set_tests_properties(bad_input PROPERTIES TIMEOUT 900)
# the longest tests start first (ctest runs higher COST first), so that -j2 packs the rest
# around them: the sanitizer stage's wall time drops by about a third
set_tests_properties(checkpoint_restart PROPERTIES COST 400)
set_tests_properties(threads_bitwise PROPERTIES COST 230)
set_tests_properties(bad_input PROPERTIES COST 150)
set_tests_properties(analyze_offline PROPERTIES COST 40)
# the fused, vectorised pair pass: the same bits on every instruction set, as the batch path
add_test(NAME simd_bitwise COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simd_bitwise.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/simd_bitwise)
set_tests_properties(simd_bitwise PROPERTIES RUN_SERIAL TRUE COST 200)
# gmix calibrate: its numerics on surfaces of known shape, and the whole workflow on tiny tests
add_test(NAME calibrate_math COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_math.py ${PROJECT_SOURCE_DIR})
add_test(NAME calibrate_tiny COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_tiny.sh $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/calibrate_tiny)
set_tests_properties(calibrate_tiny PROPERTIES TIMEOUT 900)
# the calibration files: every run of their designs and targets passes gmix check (--table-only)
add_test(NAME calibration_configs_check COMMAND bash -c
  "set -e; for c in scale5_from_scale3 recovery_scale5; do $<TARGET_FILE:gmix_cli> calibrate ${PROJECT_SOURCE_DIR}/configs/calibration/$c.yaml --table-only --out ${PROJECT_BINARY_DIR}/calibration_check/$c > ${PROJECT_BINARY_DIR}/calibration_check_$c.log 2>&1 || { tail -3 ${PROJECT_BINARY_DIR}/calibration_check_$c.log; exit 1; }; grep -q 'what is left to run costs' ${PROJECT_BINARY_DIR}/calibration_check_$c.log; done; echo '2 passed, 0 failed'")
# the standard "no function over 100 lines" outside tests (scripts/function-lengths)
add_test(NAME function_lengths COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/function-lengths)
# the storage order of the particles (spatial sorting) does not change a single bit
add_test(NAME order_bitwise COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/order_bitwise.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/order_bitwise)
set_tests_properties(order_bitwise PROPERTIES RUN_SERIAL TRUE COST 150)
# when the neighbour lists are rebuilt does not change a single bit (two skins, the insertion
# scene of the distributed tests: pouring, the agitator, labels, Lacey, power, energy)
add_test(NAME skin_bitwise COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/skin_bitwise.sh
  $<TARGET_FILE:gmix_cli> ${PROJECT_SOURCE_DIR}/tests/mpi/fill_inserted.yaml
  ${CMAKE_CURRENT_SOURCE_DIR}/compare_h5.py)
set_tests_properties(skin_bitwise PROPERTIES PASS_REGULAR_EXPRESSION " 0 failed")
