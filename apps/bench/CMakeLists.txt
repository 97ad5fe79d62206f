# gmix-bench: the benchmarks (gmix bench accuracy|scenes runs it from the same bin/ folder).
# Its scenes and the peers' runner come from share/gmix/bench next to bin/ (install and build
# tree alike).
add_executable(gmix_bench main.cpp accuracy.cpp scenes.cpp machine.cpp)
set_target_properties(gmix_bench PROPERTIES OUTPUT_NAME gmix-bench)
target_link_libraries(gmix_bench PRIVATE gmix_app_common gmix fmt::fmt)
if(OpenMP_CXX_FOUND)
  target_link_libraries(gmix_bench PRIVATE OpenMP::OpenMP_CXX)
  target_compile_definitions(gmix_bench PRIVATE GMIX_HAVE_OPENMP=1)
endif()
install(TARGETS gmix_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/bench/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gmix/bench/configs)
install(PROGRAMS peers/run_peer.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/gmix/bench/peers)
