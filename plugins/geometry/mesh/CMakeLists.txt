gmix_add_plugin(mesh src/mesh.cpp src/trimesh.cpp)
