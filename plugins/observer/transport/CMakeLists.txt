gmix_add_plugin(transport SOURCES src/transport.cpp LIBS gmix::fit gmix_labels)
