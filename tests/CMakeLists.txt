find_package(GTest REQUIRED)

# Physics tests: each file states in its first lines what it checks and against which reference.
set(SOFTGRAINS_TESTS
  rigid_collision
  rigid_incline
  rigid_column
  local_solver
  sample_generation
  geometry
  rigid_compaction
  run_output
  walls_materials
  deformable_grain
  single_grain
  newton_convergence
  two_grains
  deformable_compaction
  rigid_limit
  hertz
  voronoi
  compaction_fits
  checkpoint
)
foreach(t ${SOFTGRAINS_TESTS})
  add_executable(test_${t} test_${t}.cc)
  target_link_libraries(test_${t} softgrains_lib GTest::gtest GTest::gtest_main)
  deal_ii_setup_target(test_${t})
  add_test(NAME ${t} COMMAND test_${t})
  # One OpenMP thread each: ctest runs tests side by side (-j), and threads of several tests on
  # the same cores only wait for each other. The thread test sets its own count.
  set_tests_properties(${t} PROPERTIES LABELS "unit" ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# Bad input: each case must exit with code 1 and a message naming the file and the parameter.
function(bad_input name regex)
  add_test(NAME bad_input_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:softgrains> -DPRM=${CMAKE_CURRENT_SOURCE_DIR}/input/${name}.prm
            "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake)
  set_tests_properties(bad_input_${name} PROPERTIES LABELS "unit")
endfunction()
bad_input(unknown_parameter "unknown_parameter.prm.*Line <3>.*Numbr of grains")
bad_input(bad_value "bad_value.prm.*Number of grains.*Integer")
bad_input(negative_radius "negative_radius.prm.*Mean diameter.*Double 0")
bad_input(overlapping_walls "overlapping_walls.prm.*Box width.*walls would overlap")
bad_input(disk_outside_box "disk_outside_box.prm: subsection Sample: .*two_disks.txt:3: disk overlaps a wall")
bad_input(missing_file "missing_file.prm.*Positions file.*no_such_file.txt.*does not exist")
bad_input(decreasing_levels "decreasing_levels.prm.*Pressure levels.*must increase")
bad_input(mass_scaling_rigid "mass_scaling_rigid.prm: subsection Compaction, parameter .Mass scaling.: applies to deformable grains only")
add_test(NAME bad_input_missing_prm
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:softgrains> -DPRM=/nonexistent/case.prm
          "-DREGEX=/nonexistent/case.prm' does not exist" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake)
set_tests_properties(bad_input_missing_prm PROPERTIES LABELS "unit")
# A bad --set override: the message says whether the name is unknown or the value out of range,
# and then what is allowed.
function(bad_set name set regex)
  add_test(NAME bad_set_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:softgrains> -DPRM=${CMAKE_SOURCE_DIR}/cases/single_grain_calibration.prm
            "-DSET=${set}" "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake)
  set_tests_properties(bad_set_${name} PROPERTIES LABELS "unit")
endfunction()
bad_set(value "Calibration/Packing fractions=0.5, 0.8" "--set 'Calibration/Packing fractions=0.5, 0.8'.*Double 0.786")
bad_set(name "Sample/Numbr of grains=3" "--set 'Sample/Numbr of grains=3'.*Numbr of grains.*declared")

# The study report from the archived reduced runs (seconds; needs Debian's python3-matplotlib).
add_test(NAME cantor2020_report
         COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/report_test -DEXE=$<TARGET_FILE:softgrains>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report.cmake)
set_tests_properties(cantor2020_report PROPERTIES LABELS "unit")

# The reduced Cantor 2020 study: opt-in (scripts/test.sh -L study), about 10 minutes per friction.
add_executable(test_cantor2020_reduced test_cantor2020_reduced.cc)
target_link_libraries(test_cantor2020_reduced softgrains_lib GTest::gtest GTest::gtest_main)
deal_ii_setup_target(test_cantor2020_reduced)
add_test(NAME cantor2020_reduced COMMAND test_cantor2020_reduced)
set_tests_properties(cantor2020_reduced PROPERTIES LABELS "study" TIMEOUT 7200)

# Benchmarks: not part of the default suite (scripts/test.sh -L benchmark). They write the
# tables quoted in docs/performance.md into build/benchmarks/.
add_executable(nlgs_benchmark benchmarks/nlgs_benchmark.cc)
target_link_libraries(nlgs_benchmark softgrains_lib)
deal_ii_setup_target(nlgs_benchmark)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
add_test(NAME benchmark_nlgs COMMAND nlgs_benchmark ${CMAKE_BINARY_DIR}/benchmarks/nlgs.md)
set_tests_properties(benchmark_nlgs PROPERTIES LABELS "benchmark" TIMEOUT 3600)
add_executable(deformable_benchmark benchmarks/deformable_benchmark.cc)
target_link_libraries(deformable_benchmark softgrains_lib)
deal_ii_setup_target(deformable_benchmark)
add_test(NAME benchmark_deformable COMMAND deformable_benchmark ${CMAKE_BINARY_DIR}/benchmarks/deformable.md)
set_tests_properties(benchmark_deformable PROPERTIES LABELS "benchmark" TIMEOUT 7200)
