gmix_add_plugin(progress src/progress.cpp)
