gmix_add_plugin(lacey SOURCES src/lacey.cpp LIBS gmix::fit gmix_labels)
