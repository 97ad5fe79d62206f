# gmix::fit (libgmixfit.so): the analysis fits on Ceres, a sibling of the kernel used by the
# observer plugins that fit (lacey, transport); the kernel builds without it (GMIX_FIT=OFF).
find_package(Ceres REQUIRED)
add_library(gmixfit SHARED src/fit.cpp src/diffusion.cpp)
add_library(gmix::fit ALIAS gmixfit)
target_include_directories(gmixfit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gmixfit PUBLIC gmix PRIVATE Ceres::ceres)
set_target_properties(gmixfit PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME fit CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS gmixfit EXPORT gmixTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gmix DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
