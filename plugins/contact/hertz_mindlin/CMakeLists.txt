# hm_fused.cpp is compiled once per instruction set (Highway) and without floating-point
# contraction, so that every target gives the batch path's bits.
gmix_add_plugin(hertz_mindlin src/hertz_mindlin.cpp src/hm_fused.cpp LIBS hwy::hwy)
target_include_directories(gmix_hertz_mindlin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
