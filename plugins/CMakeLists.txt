# In-tree plugins use exactly the ABI and CMake function a third party uses.
add_subdirectory(contact/linear_spring_dashpot)
add_subdirectory(geometry/plane)
add_subdirectory(geometry/box)
add_subdirectory(integrator/velocity_verlet)
add_subdirectory(observer/energy)
add_subdirectory(observer/progress)
