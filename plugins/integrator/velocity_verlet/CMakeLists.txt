gmix_add_plugin(velocity_verlet src/velocity_verlet.cpp)
