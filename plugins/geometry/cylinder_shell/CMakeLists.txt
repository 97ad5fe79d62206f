gmix_add_plugin(cylinder_shell src/cylinder_shell.cpp)
