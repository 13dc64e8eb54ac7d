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
# nlohmann/json (Debian nlohmann-json3-dev, header-only): summary.json in src/io/run_output.cc.
find_package(nlohmann_json 3.9 REQUIRED)

# The library: everything but main(). deal.II headers are used only where they are needed
# (parameter handling), so most translation units compile in seconds.
file(GLOB_RECURSE SOFTGRAINS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cc)
add_library(softgrains_lib ${SOFTGRAINS_SOURCES})
target_include_directories(softgrains_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:include>)
target_link_libraries(softgrains_lib Eigen3::Eigen CGAL::CGAL OpenMP::OpenMP_CXX)
# CHOLMOD (SuiteSparse, a dependency of Debian's libdeal.ii-dev): the sparse Cholesky
# of the contact solver's Newton correction (src/nscd/active_set_newton.cc).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(softgrains_lib PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(softgrains_lib ${CHOLMOD_LIBRARY})
# METIS (libmetis-dev, a dependency of libdeal.ii-dev): the partition of the contact graph between
# MPI processes for the subdomain NLGS (src/nscd/contact_partition.cc).
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
target_include_directories(softgrains_lib PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(softgrains_lib ${METIS_LIBRARY})
# Eigen's own OpenMP products would split small matrices across threads: off (the threads are
# over grains).
target_compile_definitions(softgrains_lib PUBLIC EIGEN_DONT_PARALLELIZE)
# The source folder: where a build-tree binary finds meshes/ and scripts/ (an installed one
# finds them in <prefix>/share/softgrains; data_directory() in io/atomic_file.h).
target_compile_definitions(softgrains_lib PRIVATE SOFTGRAINS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(softgrains_lib)
# The commit the binary is built from, regenerated at every build (cmake/source_version.cmake).
add_custom_target(softgrains_source_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/softgrains_source_version.h
          -P ${CMAKE_SOURCE_DIR}/cmake/source_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/softgrains_source_version.h)
add_dependencies(softgrains_lib softgrains_source_version)
target_include_directories(softgrains_lib PRIVATE $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
if(SOFTGRAINS_NATIVE)
  target_compile_options(softgrains_lib PUBLIC -march=native)
endif()

# The program is a shared library (app/main.cc) that a small launcher without deal.II loads after
# blocking SIGINT/SIGTERM (app/launcher.cc: a signal while deal.II's libraries load is then an
# interrupt, not a silent kill).
set_target_properties(softgrains_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(softgrains_app SHARED app/main.cc)
target_link_libraries(softgrains_app softgrains_lib)
deal_ii_setup_target(softgrains_app)
include(GNUInstallDirs)
add_executable(softgrains app/launcher.cc)
target_link_libraries(softgrains ${CMAKE_DL_LIBS})
target_link_options(softgrains PRIVATE -Wl,--as-needed) # libc only: no libstdc++ to load first
target_compile_definitions(softgrains PRIVATE SOFTGRAINS_APP_RELDIR="../${CMAKE_INSTALL_LIBDIR}/softgrains")
add_dependencies(softgrains softgrains_app)

# cmake --install build --prefix PREFIX: the executable, the library with its headers and a CMake
# package (find_package(softgrains) gives softgrains::softgrains_lib), and the data the binary
# reads at run time (meshes, plot scripts) with the cases, under PREFIX/share/softgrains.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS softgrains RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS softgrains_app LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/softgrains)
install(TARGETS softgrains_lib EXPORT softgrainsTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/softgrains DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY meshes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/softgrains/meshes FILES_MATCHING PATTERN "*.msh" PATTERN "README.md")
install(FILES scripts/plot_common.py scripts/plot_compaction.py scripts/plot_calibration.py scripts/plot_dynamics.py scripts/plot_biaxial.py scripts/plot_snapshot.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/softgrains/scripts)
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/softgrains/cases FILES_MATCHING PATTERN "*.prm" PATTERN "*.txt")
install(FILES docs/outputs.md DESTINATION ${CMAKE_INSTALL_DATADIR}/softgrains/docs)
install(EXPORT softgrainsTargets NAMESPACE softgrains:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softgrains)
configure_package_config_file(cmake/softgrainsConfig.cmake.in ${CMAKE_BINARY_DIR}/softgrainsConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softgrains)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/softgrainsConfigVersion.cmake VERSION 0.1.0 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/softgrainsConfig.cmake ${CMAKE_BINARY_DIR}/softgrainsConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/softgrains)

enable_testing()
add_subdirectory(tests)

# Regenerates the mesh templates in meshes/ (not needed for a build: the meshes are committed).
add_executable(make_disk_meshes EXCLUDE_FROM_ALL meshes/make_disk_meshes.cc)
deal_ii_setup_target(make_disk_meshes)
