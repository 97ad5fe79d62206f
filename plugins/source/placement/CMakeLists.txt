gmix_add_plugin(placement src/plugin.cpp src/placement.cpp src/psd.cpp src/data_file.cpp)
