gmix_add_plugin(repose src/repose.cpp)
