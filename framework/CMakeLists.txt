# The gmix kernel: libgmix.so (not named libgmix_*, which is the plugin pattern).
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/gmix/core/version.hpp @ONLY)

add_library(gmix SHARED
  src/params.cpp
  src/stores.cpp
  src/loader.cpp
  src/result_sink.cpp
  src/engine.cpp
  src/scene.cpp
  src/scene_config.cpp
  src/scene_build.cpp
  src/scene_run.cpp
  src/scene_checks.cpp
  src/scene_checkpoint.cpp
  src/scene_output.cpp
  src/scene_dist.cpp
  src/state.cpp
  src/trajectory.cpp)
add_library(gmix::gmix ALIAS gmix)
target_include_directories(gmix PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gmix PUBLIC Eigen3::Eigen PRIVATE yaml-cpp fmt::fmt hdf5::hdf5 ${CMAKE_DL_LIBS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(gmix PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_definitions(gmix PRIVATE GMIX_GIT_COMMIT="${GMIX_GIT_COMMIT}")
if(GMIX_MPI)
  # the distributed run's decomposition and reductions (kernel-private; a static library so
  # that the MPI tests link it too)
  add_library(gmix_dist STATIC src/dist/rcb.cpp)
  set_target_properties(gmix_dist PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
  target_include_directories(gmix_dist PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/dist
    ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
  target_include_directories(gmix_dist SYSTEM PUBLIC ${Zoltan_INCLUDE_DIRS})
  target_link_libraries(gmix_dist PUBLIC Eigen3::Eigen MPI::MPI_C ${Zoltan_LIBRARIES} PRIVATE fmt::fmt)
  # the C interface only (Open MPI would pull in its deprecated C++ bindings)
  target_compile_definitions(gmix_dist PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_link_libraries(gmix PRIVATE gmix_dist)
  target_sources(gmix PRIVATE src/dist/domain.cpp)
  target_compile_definitions(gmix PRIVATE GMIX_MPI=1)
endif()
# Hidden by default: only what the public headers mark GMIX_API is exported.
set_target_properties(gmix PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME gmix CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

install(TARGETS gmix EXPORT gmixTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/gmix DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/gmix/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gmix/core)
install(EXPORT gmixTargets NAMESPACE gmix:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gmix)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/gmixConfig.cmake.in ${PROJECT_BINARY_DIR}/gmixConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gmix)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gmixConfigVersion.cmake
  COMPATIBILITY ExactVersion)
install(FILES ${PROJECT_BINARY_DIR}/gmixConfig.cmake ${PROJECT_BINARY_DIR}/gmixConfigVersion.cmake
  cmake/GmixPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gmix)
