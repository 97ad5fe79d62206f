gmix_add_plugin(h5md SOURCES src/writer.cpp src/reader.cpp LIBS hdf5::hdf5 gmix_labels)
