cmake_minimum_required(VERSION 3.13)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
deal_ii_initialize_cached_variables()
project(softgrains CXX)

set(CMAKE_CXX_STANDARD 17)
# Built where it runs (scripts/setup.sh builds on the machine), so the vector units of this CPU
# are used (AVX2/FMA for Eigen's dense kernels). Turn off to build a portable binary.
option(SOFTGRAINS_NATIVE "Compile with -march=native" ON)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# CGAL (header-only; libcgal-dev comes with libdeal.ii-dev): the radical Voronoi cells, in
# src/observables/voronoi.cc only.
find_package(CGAL CONFIG REQUIRED)
# OpenMP (GCC's libgomp): the per-grain FE work of a step runs on several threads. Each grain's
# arithmetic is the same on any thread, so results do not depend on the thread count (tested).
find_package(OpenMP REQUIRED)

# The library: everything but main(). deal.II headers are used only where they are needed
# (parameter handling), so most translation units compile in seconds.
file(GLOB_RECURSE SOFTGRAINS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cc)
add_library(softgrains_lib ${SOFTGRAINS_SOURCES})
target_include_directories(softgrains_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(softgrains_lib Eigen3::Eigen CGAL::CGAL OpenMP::OpenMP_CXX)
# Eigen's own OpenMP products would split small matrices across threads: off (the threads are
# over grains).
target_compile_definitions(softgrains_lib PUBLIC EIGEN_DONT_PARALLELIZE)
target_compile_definitions(softgrains_lib PUBLIC SOFTGRAINS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(softgrains_lib)
# The commit the binary is built from, regenerated at every build (cmake/source_version.cmake).
add_custom_target(softgrains_source_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/softgrains_source_version.h
          -P ${CMAKE_SOURCE_DIR}/cmake/source_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/softgrains_source_version.h)
add_dependencies(softgrains_lib softgrains_source_version)
target_include_directories(softgrains_lib PRIVATE ${CMAKE_BINARY_DIR}/generated)
if(SOFTGRAINS_NATIVE)
  target_compile_options(softgrains_lib PUBLIC -march=native)
endif()

add_executable(softgrains app/main.cc)
target_link_libraries(softgrains softgrains_lib)
deal_ii_setup_target(softgrains)

enable_testing()
add_subdirectory(tests)

# Regenerates the mesh templates in meshes/ (not needed for a build: the meshes are committed).
add_executable(make_disk_meshes EXCLUDE_FROM_ALL meshes/make_disk_meshes.cc)
deal_ii_setup_target(make_disk_meshes)
