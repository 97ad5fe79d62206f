gmix_add_plugin(hsbr_agitator src/hsbr_agitator.cpp)
