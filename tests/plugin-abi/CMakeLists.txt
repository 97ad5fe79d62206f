# Deliberately broken plugins, built outside the plugin folder so that gmix never scans them.
set(ABI_DIR ${PROJECT_BINARY_DIR}/tests/plugin-abi)
function(broken_plugin name src)
  add_library(${name} MODULE ${src})
  target_link_libraries(${name} PRIVATE gmix)
  set_target_properties(${name} PROPERTIES PREFIX "lib" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${ABI_DIR} CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()
broken_plugin(gmix_noentry noentry.cpp)
broken_plugin(gmix_wrongabi wrongabi.cpp)
broken_plugin(gmix_wrongbuild wrongbuild.cpp)
broken_plugin(gmix_dup_a dup.cpp DUP_VERSION="a")
broken_plugin(gmix_dup_b dup.cpp DUP_VERSION="b")
broken_plugin(gmix_thrower thrower.cpp)
broken_plugin(gmix_strict strict.cpp)
broken_plugin(gmix_nullcomp nullcomp.cpp)
broken_plugin(gmix_silent silent.cpp)
file(WRITE ${ABI_DIR}/libgmix_text.so "this is not a shared library\n")

gmix_test(test_plugin_abi ../main.cpp test_plugin_abi.cpp)
add_dependencies(test_plugin_abi gmix_noentry gmix_wrongabi gmix_wrongbuild gmix_dup_a gmix_dup_b
  gmix_thrower gmix_strict gmix_nullcomp gmix_silent gmix_energy gmix_velocity_verlet)
