gmix_add_plugin(h5md_writer SOURCES src/h5md_writer.cpp LIBS hdf5::hdf5)
