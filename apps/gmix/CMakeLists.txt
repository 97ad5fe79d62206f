add_executable(gmix_cli main.cpp ../bench/accuracy.cpp ../bench/scenes.cpp)
set_target_properties(gmix_cli PROPERTIES OUTPUT_NAME gmix)
target_link_libraries(gmix_cli PRIVATE gmix fmt::fmt)
# gmix bench scenes reads configs/bench from the source tree
target_compile_definitions(gmix_cli PRIVATE GMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(OpenMP_CXX_FOUND)
  target_link_libraries(gmix_cli PRIVATE OpenMP::OpenMP_CXX)
  target_compile_definitions(gmix_cli PRIVATE GMIX_HAVE_OPENMP=1)
endif()
install(TARGETS gmix_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ../plots/gmix_plot.py ../plots/plot_transport.py ../plots/plot_lacey.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/gmix/plots)
