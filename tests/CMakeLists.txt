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
)
foreach(t ${SOFTGRAINS_TESTS})
  add_executable(test_${t} test_${t}.cc)
  target_link_libraries(test_${t} softgrains_lib GTest::gtest GTest::gtest_main)
  deal_ii_setup_target(test_${t})
  add_test(NAME ${t} COMMAND test_${t})
  set_tests_properties(${t} PROPERTIES LABELS "unit")
endforeach()
