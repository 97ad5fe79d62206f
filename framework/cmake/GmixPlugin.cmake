# gmix_add_plugin(NAME SOURCES...): a runtime plugin libgmix_<NAME>.so.
# Built with hidden visibility (only gmix_plugin_entry is exported), placed in the plugin folder
# of the build tree (lib/gmix/plugins) and installed there.
function(gmix_add_plugin name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT P_SOURCES)
    set(P_SOURCES ${P_UNPARSED_ARGUMENTS})
  endif()
  set(target gmix_${name})
  add_library(${target} MODULE ${P_SOURCES})
  if(TARGET fmt::fmt)
    list(APPEND P_LIBS fmt::fmt)
  endif()
  if(TARGET gmix)
    target_link_libraries(${target} PRIVATE gmix ${P_LIBS})
  else()
    target_link_libraries(${target} PRIVATE gmix::gmix ${P_LIBS})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "lib" OUTPUT_NAME gmix_${name}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
  if(DEFINED GMIX_PLUGIN_BUILD_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GMIX_PLUGIN_BUILD_DIR}
      INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION lib/gmix/plugins)
  endif()
endfunction()
