# gmix/analysis/labels.hpp: the red/blue mixing labels (header only), shared by lacey, transport
# and h5md_writer and installed so that an out-of-tree observer labels particles the same way.
add_library(gmix_labels INTERFACE)
target_include_directories(gmix_labels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
install(DIRECTORY include/gmix DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
