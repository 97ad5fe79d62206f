# An out-of-tree contact law, built against an installed gmix:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/gmix/prefix && cmake --build build
#   GMIX_PLUGIN_PATH=$PWD/build gmix run scene.yaml     # with contact: {model: kelvin_voigt, ...}
cmake_minimum_required(VERSION 3.25)
project(gmix_template_contact LANGUAGES CXX)
find_package(gmix REQUIRED)
gmix_add_plugin(kelvin_voigt src/kelvin_voigt.cpp)
