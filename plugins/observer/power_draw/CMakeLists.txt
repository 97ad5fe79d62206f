gmix_add_plugin(power_draw src/power_draw.cpp)
