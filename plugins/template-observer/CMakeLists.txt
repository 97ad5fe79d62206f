# An out-of-tree observer plugin, built against an installed gmix:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/gmix/prefix && cmake --build build
#   GMIX_PLUGIN_PATH=$PWD/build gmix run scene.yaml     # with observers: [{model: mean_height}]
cmake_minimum_required(VERSION 3.25)
project(gmix_template_observer LANGUAGES CXX)
find_package(gmix REQUIRED)
gmix_add_plugin(mean_height src/mean_height.cpp)
