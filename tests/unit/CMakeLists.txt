gmix_test(test_params ../main.cpp test_params.cpp)
gmix_test(test_neighbor ../main.cpp test_neighbor.cpp)
gmix_test(test_stores ../main.cpp test_stores.cpp)
