add_subdirectory(gmix)
