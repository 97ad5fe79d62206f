gmix_add_plugin(hertz_mindlin src/hertz_mindlin.cpp)
