gmix_add_plugin(box src/box.cpp)
