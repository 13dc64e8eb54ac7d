# A project outside the tree that uses the installed library (tests/check_install.cmake).
cmake_minimum_required(VERSION 3.13)
project(softgrains_consumer CXX)
find_package(softgrains REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer softgrains::softgrains_lib)
