gmix_add_plugin(h5md SOURCES src/writer.cpp src/reader.cpp LIBS hdf5::hdf5 gmix_labels)
# the writer was its own plugin file before; an old copy in the prefix would register
# h5md_writer twice
install(CODE "file(REMOVE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/gmix/plugins/libgmix_h5md_writer.so\")")
