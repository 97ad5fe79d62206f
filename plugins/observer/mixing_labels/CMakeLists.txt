gmix_add_plugin(mixing_labels SOURCES src/mixing_labels.cpp LIBS gmix_labels)
