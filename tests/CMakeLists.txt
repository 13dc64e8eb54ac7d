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
  deformable_friction
  deformable_compaction
  rigid_limit
  hertz
  voronoi
  compaction_fits
  checkpoint
  contact_solver
  scenes
  biaxial
  peak_strength
  compaction_cycles
  dem_contact
  dem_jamming
  dem_clumps
  dem_deposition
  hypoplastic
)
foreach(t ${SOFTGRAINS_TESTS})
  add_executable(test_${t} test_${t}.cc)
  target_link_libraries(test_${t} softgrains_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${t} PRIVATE SOFTGRAINS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  deal_ii_setup_target(test_${t})
  add_test(NAME ${t} COMMAND test_${t})
  # One OpenMP thread each: ctest runs tests side by side (-j), and threads of several tests on
  # the same cores only wait for each other. The thread test sets its own count.
  set_tests_properties(${t} PROPERTIES LABELS "unit" ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()
# contact_solver runs one case on two threads beside the other tests: threads that sleep rather
# than spin while they wait for each other.
set_tests_properties(contact_solver PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")

# Bad input: each case must exit with code 1 and a message naming the file and the parameter.
function(bad_input name regex)
  add_test(NAME bad_input_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:softgrains> -DPRM=${CMAKE_CURRENT_SOURCE_DIR}/input/${name}.prm
            "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake)
  set_tests_properties(bad_input_${name} PROPERTIES LABELS "unit")
endfunction()
bad_input(unknown_parameter "unknown_parameter.prm:3: subsection Sample has no parameter 'Numbr of grains'; did you mean 'Number of grains'")
bad_input(include_self "include_self.prm:2: include 'include_self.prm' makes a cycle")
bad_input(include_cycle_a "include_cycle_b.prm:2: include 'include_cycle_a.prm' makes a cycle .*include_cycle_a.prm -> .*include_cycle_b.prm -> .*include_cycle_a.prm")
bad_input(subnormal "subnormal.prm:3: subsection Time stepping, parameter 'Time step': '4.9e-324' is outside the range of normal doubles")
bad_input(nul_byte "nul_byte.prm:3: byte .x00 is not text")
bad_input(long_value "long_value.prm:3: subsection Sample, parameter 'Number of grains': '9+'... .5000 characters. is not valid; allowed: .Integer")
bad_input(long_path "long_path.prm: subsection Sample, parameter 'Positions file': '.*x+'... .*File name too long")
bad_input(huge_sample "huge_sample.prm: subsection Sample, parameter 'Number of grains': 1000000000 grains need about [0-9.e+]+ GB")
bad_input(bad_pair_laws "bad_pair_laws.prm: subsection Contact laws, parameter 'Pair laws': '2' is not a material index in \\[0, 0\\] or 'wall'")
bad_input(bad_hertz_moduli "bad_hertz_moduli.prm: subsection Contact laws, subsection Hertz-Mindlin, parameter 'Young modulus': needs one value or one per material \\(2\\)")
bad_input(unwritable_output "unwritable_output.prm: subsection Output, parameter 'Directory': cannot write in '/proc'")
bad_input(endless_ramp "endless_ramp.prm: subsection Calibration, parameter 'Ramp steps': 2147483647 leaves no step")
bad_input(bad_value "bad_value.prm.*Number of grains.*Integer")
bad_input(negative_radius "negative_radius.prm.*Mean diameter.*Double 0")
bad_input(overlapping_walls "overlapping_walls.prm.*Box width.*walls would overlap")
bad_input(disk_outside_box "disk_outside_box.prm: subsection Sample: .*two_disks.txt:3: disk overlaps a wall")
bad_input(missing_file "missing_file.prm.*Positions file.*no_such_file.txt.*does not exist")
bad_input(decreasing_levels "decreasing_levels.prm.*Pressure levels.*must increase")
bad_input(pouring_without_gravity "pouring_without_gravity.prm: subsection DEM, parameter 'Gravity': Pouring needs gravity along -z")
bad_input(rod_with_gaps "rod_with_gaps.prm: subsection Spheres, parameter 'Spheres per arm': 2 spheres over 'Arm length' 6 leave gaps \\(spacing 4 r > 2 r\\): use at least 3 spheres per arm")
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
bad_set(name "Sample/Numbr of grains=3" "--set 'Sample/Numbr of grains=3': subsection Sample has no parameter 'Numbr of grains'; did you mean 'Number of grains'")
bad_set(newton_regularisation "Contact solver/Newton regularisation=2" "--set 'Contact solver/Newton regularisation=2'.*Double 0...1")
bad_set(calibration_rigid "Grain model=rigid" "parameter 'Grain model': Driver = calibration runs one deformable finite-element grain")
bad_set(calibration_walls "Scene/Walls=none" "subsection Scene, parameter 'Walls': Driver = calibration drives the four walls")
# Disks (Spheres/Dimension = 2) run the isotropic cycle only, as single spheres in the plane.
bad_set(disks_triaxial "Driver=triaxial@@Spheres/Dimension=2" "subsection Spheres, parameter 'Dimension': must be 3 for the triaxial test")
bad_set(disks_pouring "Driver=pouring@@Spheres/Dimension=2@@DEM/Gravity=0, -9.81, 0" "subsection Spheres, parameter 'Dimension': must be 3 for Pouring")
bad_set(disks_clumps "Driver=isotropic cycle@@Spheres/Dimension=2@@Spheres/Grain shape=rod" "subsection Spheres, parameter 'Grain shape': must be sphere .disks. with 'Dimension' = 2, not rod")
bad_set(disks_gravity "Driver=isotropic cycle@@Spheres/Dimension=2@@DEM/Gravity=0, 0, -9.81" "subsection DEM, parameter 'Gravity': must lie in the plane")
bad_set(wall_syntax "Scene/Walls=floor: point 0 0" "subsection Scene, parameter 'Walls': wall 'floor' needs 'point x y' and 'normal nx ny'")
bad_set(unloading_order "Compaction/Unloading levels=1e-5, 1e-4" "subsection Compaction, parameter 'Unloading levels': values must decrease")
bad_set(unloading_above "Compaction/Unloading levels=1e-3" "subsection Compaction, parameter 'Unloading levels': the first value must be below the last 'Pressure levels' one")
bad_set(unloading_text "Compaction/Unloading levels=1e-5, low" "subsection Compaction, parameter 'Unloading levels': 'low' is not a number")
bad_set(cycles_alone "Compaction/Cycles=2" "subsection Compaction, parameter 'Cycles': needs 'Unloading levels'")
bad_set(preparation_friction "Biaxial/Preparation friction=-1" "subsection Biaxial, parameter 'Preparation friction': must be 'grains' or one number >= 0")
bad_set(isotropic_tolerance "Biaxial/Isotropic tolerance=0" "subsection Biaxial, parameter 'Isotropic tolerance': must be 'contact solver' or one number > 0")
bad_set(rotations_deformable "Sample/Grain rotations=fixed" "subsection Sample, parameter 'Grain rotations': 'fixed' is for rigid disks only")
bad_set(subsection "Time step=3" "--set 'Time step=3': the top level has no parameter 'Time step'; it is a parameter of subsection DEM and of subsection Time stepping")

# Runs that end without a valid result: exit code 3, never 0 with a state called stable that is
# not (each was "stable" before: issue #22).
function(false_result name prm set regex)
  add_test(NAME false_result_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:softgrains> -DPRM=${CMAKE_SOURCE_DIR}/cases/${prm} -DRC=3 -DANY_STREAM=1
            "-DSET=${set}@@Output/Directory=${CMAKE_CURRENT_BINARY_DIR}/false_result/${name}@@Output/Plots=false"
            "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake)
  set_tests_properties(false_result_${name} PROPERTIES LABELS "unit")
endfunction()
# A grain of 1e8 m under a 1e-5 s step never meets the walls: phi_p stays constant at P_p = 0
# (it was "stable", K_p = -nan).
false_result(huge_grain single_grain_pressure_step.prm "Sample/Mean diameter=1e8@@Calibration/Maximum steps per increment=400"
             "NOT STABLE increment 1/2.*not stable: no contact force on the walls.*finished with 2 of 2 increments NOT STABLE")
# A step 1/1000 of the case's: nothing moves in the step budget, phi stays constant at Z = 0.
false_result(tiny_step quickstart.prm "Sample/Number of grains=300@@Time stepping/Time step=2e-8@@Compaction/Maximum steps per level=1500@@Compaction/Pressure levels=1e-5, 1e-4"
             "NOT STABLE .step cap. level 1/2.*not stable: no force-carrying contacts .Z = 0.*finished with 2 of 2 pressure levels NOT STABLE")

# A pouring given 2 tau to settle (it needs about 25): its packing fraction is written, the run is
# not a success.
false_result(pouring_not_settled deposition/pouring.prm "Pouring/Settling time=2"
             "the packing did not settle: translational kinetic energy per body .* m g d at the end")
# A triaxial sample asked for twice its pressure with 1 ms of pressure control (a strain of 1e-3 at
# most): it ends some 50 % short, and the test does not start from a wrong p0.
false_result(triaxial_pressure_not_reached goncu_spheres/triaxial.prm
             "Spheres/Number of spheres=300@@Triaxial/Initial pressure=3e5@@Triaxial/Pressure control time=1e-3"
             "the pressure control ended at p = .* Pa, more than 2 % off subsection Triaxial, 'Initial pressure'")

# Snapshots read by meshio (and ParaView's default reader when pvpython is installed), checked
# against the HDF5 files of the same states (Debian's python3-meshio and python3-h5py).
add_test(NAME snapshot_readers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_snapshot_readers.py $<TARGET_FILE:softgrains> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/snapshot_readers)
set_tests_properties(snapshot_readers PROPERTIES LABELS "unit" TIMEOUT 900)
# The contact lines of a sphere snapshot (3D, issue #25) read with meshio give back the row's
# pressure, the spheres' contact counts and the Coulomb limit (a few seconds).
add_test(NAME sphere_snapshot_contacts
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sphere_snapshots.py $<TARGET_FILE:softgrains> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/sphere_snapshot_contacts)
set_tests_properties(sphere_snapshot_contacts PROPERTIES LABELS "unit" TIMEOUT 600)
# A full output disk (a small tmpfs; skipped where mounting is not allowed): exit 3, nothing
# corrupt under a final name, the checkpoint resumes.
add_test(NAME disk_full
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_disk_full.py $<TARGET_FILE:softgrains>
          ${CMAKE_SOURCE_DIR}/cases/quickstart.prm ${CMAKE_CURRENT_BINARY_DIR}/disk_full)
set_tests_properties(disk_full PROPERTIES LABELS "unit" TIMEOUT 900 SKIP_RETURN_CODE 77)

# The installed project (cmake --install into a temporary prefix): the installed binary runs a
# case from another folder with its data from PREFIX/share/softgrains, and a CMake project
# outside the tree builds against find_package(softgrains).
add_test(NAME install
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install PROPERTIES LABELS "unit" TIMEOUT 900)

# A SIGTERM/SIGINT from 20 ms after the start on (while deal.II's libraries load) stops the run
# cleanly with exit 130 (app/launcher.cc).
add_test(NAME early_signal
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_early_signal.py $<TARGET_FILE:softgrains>
          ${CMAKE_SOURCE_DIR}/cases/single_grain_calibration.prm ${CMAKE_CURRENT_BINARY_DIR}/early_signal)
set_tests_properties(early_signal PROPERTIES LABELS "unit" TIMEOUT 600)
# --help: the usage on stdout, exit 0.
add_test(NAME help COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:softgrains> -DPRM=--help -DRC=0 -DSTDOUT_ONLY=1
         "-DREGEX=^usage: softgrains <case.prm>.*exit codes: 0 done, 1 input error" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_input.cmake)
set_tests_properties(help PROPERTIES LABELS "unit")

# kill -9 at random times, then --resume: nothing corrupt under a final name after any kill, and
# the resumed run ends with the uninterrupted run's results.
add_test(NAME kill_resume
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kill_resume.py $<TARGET_FILE:softgrains>
          ${CMAKE_SOURCE_DIR}/cases/quickstart.prm ${CMAKE_CURRENT_BINARY_DIR}/kill_resume)
set_tests_properties(kill_resume PROPERTIES LABELS "unit" TIMEOUT 900)
add_test(NAME kill_resume_nlgs_newton
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kill_resume.py $<TARGET_FILE:softgrains>
          ${CMAKE_CURRENT_SOURCE_DIR}/input/quickstart_nlgs_newton.prm ${CMAKE_CURRENT_BINARY_DIR}/kill_resume_nlgs_newton)
set_tests_properties(kill_resume_nlgs_newton PROPERTIES LABELS "unit" TIMEOUT 900)

# MPI (issue #23): np = 2 and 3 equal the serial run field for field (also with the contact solve
# split, Ordering = subdomains), the snapshots read back,
# SIGTERM stops with a checkpoint that a serial --resume continues exactly, a killed process
# stops the job (about a minute).
add_test(NAME mpi
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi.py $<TARGET_FILE:softgrains> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/mpi)
# PROCESSORS 2: its np = 2 jobs exchange every NLGS sweep, and beside another test on a 2-core
# machine they would wait for the core more than they compute.
set_tests_properties(mpi PROPERTIES LABELS "unit" TIMEOUT 900 PROCESSORS 2)

# MPI for the 3D sphere protocols (issue #25): the isotropic cycle at np = 2 and 3, the triaxial
# test, a box compression and a pouring of rods at np = 2 write the serial runs' rows field for
# field; the pairs were split; SIGTERM stops an np = 2 run with exit 130 (about a minute).
add_test(NAME mpi_spheres
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_spheres.py $<TARGET_FILE:softgrains> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/mpi_spheres)
set_tests_properties(mpi_spheres PROPERTIES LABELS "unit" TIMEOUT 600 PROCESSORS 2)
# Checkpoints of the sphere protocols (issue #25): stopped by SIGTERM in each kind of stage (and at
# np = 2, and by kill -9 after periodic checkpoints), --resume writes the uninterrupted run's
# results field for field; another case's checkpoint is refused (about 3 minutes).
add_test(NAME sphere_resume
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sphere_resume.py $<TARGET_FILE:softgrains> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/sphere_resume)
set_tests_properties(sphere_resume PROPERTIES LABELS "unit" TIMEOUT 900 PROCESSORS 2)

# The hard end of the Cantor study (issue #21): 50 frictional grains jumped to P/E 0.5, every
# level stable and balanced to 0.5 %, no inverted element, at most two step cuts (15 s).
add_test(NAME high_pressure
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_high_pressure.py $<TARGET_FILE:softgrains>
          ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/high_pressure)
set_tests_properties(high_pressure PROPERTIES LABELS "unit" TIMEOUT 600)

# Fuzz test: 300 seeded mutations of the shipped cases, 2 s each (then SIGTERM): no signal, no
# hang, exit 0/1/3 (130 after the SIGTERM), no NaN in any output, input errors name the file.
add_test(NAME fuzz_cases
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cases.py $<TARGET_FILE:softgrains> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/fuzz_cases 300 22 2)
set_tests_properties(fuzz_cases PROPERTIES LABELS "unit" TIMEOUT 1200)

# The study report from the archived reduced runs (seconds; needs Debian's python3-matplotlib).
add_test(NAME cantor2020_report
         COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/report_test -DEXE=$<TARGET_FILE:softgrains>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report.cmake)
set_tests_properties(cantor2020_report PROPERTIES LABELS "unit")

# The reduced Cantor 2020 study: opt-in (scripts/test.sh -L study), about 10 minutes per friction.
add_executable(test_cantor2020_reduced test_cantor2020_reduced.cc)
target_link_libraries(test_cantor2020_reduced softgrains_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(test_cantor2020_reduced PRIVATE SOFTGRAINS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(test_cantor2020_reduced)
add_test(NAME cantor2020_reduced COMMAND test_cantor2020_reduced)
set_tests_properties(cantor2020_reduced PROPERTIES LABELS "study" TIMEOUT 7200)

# Benchmarks: not part of the default suite (scripts/test.sh -L benchmark). They write the
# tables quoted in docs/performance.md into build/benchmarks/.
add_executable(nlgs_benchmark benchmarks/nlgs_benchmark.cc)
target_link_libraries(nlgs_benchmark softgrains_lib)
target_compile_definitions(nlgs_benchmark PRIVATE SOFTGRAINS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(nlgs_benchmark)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
add_test(NAME benchmark_nlgs COMMAND nlgs_benchmark ${CMAKE_BINARY_DIR}/benchmarks/nlgs.md)
set_tests_properties(benchmark_nlgs PROPERTIES LABELS "benchmark" TIMEOUT 3600)
add_executable(deformable_benchmark benchmarks/deformable_benchmark.cc)
target_link_libraries(deformable_benchmark softgrains_lib)
target_compile_definitions(deformable_benchmark PRIVATE SOFTGRAINS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(deformable_benchmark)
add_test(NAME benchmark_deformable COMMAND deformable_benchmark ${CMAKE_BINARY_DIR}/benchmarks/deformable.md)
set_tests_properties(benchmark_deformable PROPERTIES LABELS "benchmark" TIMEOUT 7200)
# Contact solver against LAMMPS (issue #20): rigid jamming of 1000, 4000 and 16000 disks, both
# codes from the same positions with the same stop criterion; installs the Debian package lammps
# if missing. Its own label (scripts/test.sh -L benchmark_lammps); about 30 minutes.
add_test(NAME benchmark_contact_solver
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/benchmarks/contact_solver_vs_lammps.py
                 --softgrains $<TARGET_FILE:softgrains> --out ${CMAKE_BINARY_DIR}/benchmarks/contact_solver
                 --time-step 2e-4)
set_tests_properties(benchmark_contact_solver PROPERTIES LABELS "benchmark_lammps" TIMEOUT 10800)
# 3D spheres against LAMMPS: the same isotropic cycle of 2000 spheres from the same gas, linear
# (gran/hooke/history) and Hertz-Mindlin (granular hertz/material + mindlin + tsuji), medians of 3
# runs each, on 1 and 2 processes (mpirun) each; about 20 minutes. Writes
# build/benchmarks/spheres_vs_lammps/spheres_vs_lammps.md (the 8000-sphere rows of docs/performance.md:
# --n 8000 --half-period 0.02 --laws hooke).
add_test(NAME benchmark_spheres_vs_lammps
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/benchmarks/spheres_vs_lammps.py
                 --softgrains $<TARGET_FILE:softgrains> --np 1,2 --out ${CMAKE_BINARY_DIR}/benchmarks/spheres_vs_lammps)
set_tests_properties(benchmark_spheres_vs_lammps PROPERTIES LABELS "benchmark_lammps" TIMEOUT 7200)
