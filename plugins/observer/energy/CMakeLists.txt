gmix_add_plugin(energy src/energy.cpp)
