# A tiny C++ project that uses an installed gisym through find_package (python_tests/test_cmake_package.py).
cmake_minimum_required(VERSION 3.16)
project(gisym_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(gisym REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gisym::gisym)
