gmix_add_plugin(plane src/plane.cpp)
