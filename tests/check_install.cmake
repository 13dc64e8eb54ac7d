# cmake --install into WORK/prefix, then (1) the installed binary runs an installed case from a
# folder outside the source and build trees, finding its mesh and plot scripts under
# PREFIX/share/softgrains (the log names the data folder); (2) a project outside the tree builds
# against find_package(softgrains) and runs.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/run_here)
set(prefix ${WORK}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
foreach(f bin/softgrains share/softgrains/meshes/disk_q192.msh share/softgrains/scripts/plot_calibration.py
          share/softgrains/cases/quickstart.prm include/softgrains/io/parameters.h lib/cmake/softgrains/softgrainsConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=SOFTGRAINS_DATA_DIR ${prefix}/bin/softgrains
                        ${prefix}/share/softgrains/cases/single_grain_pressure_step.prm --set Output/Directory=run
                WORKING_DIRECTORY ${WORK}/run_here RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed binary failed (${rc}): ${err}")
endif()
if(NOT out MATCHES "data: ${prefix}/share/softgrains")
  message(FATAL_ERROR "the installed binary did not take its data from the prefix: ${out}")
endif()
if(NOT EXISTS ${WORK}/run_here/run/calibration.png)
  message(FATAL_ERROR "the installed binary wrote no plot (scripts not found): ${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC}/tests/install_consumer -B ${WORK}/consumer -DCMAKE_PREFIX_PATH=${prefix}
                        -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "find_package(softgrains) failed: ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer project did not build: ${out}${err}")
endif()
execute_process(COMMAND ${WORK}/consumer/consumer ${prefix}/share/softgrains/cases/quickstart.prm RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "consumer: 1000 grains, driver compaction")
  message(FATAL_ERROR "the consumer did not run (${rc}): ${out}${err}")
endif()
message(STATUS "installed to ${prefix}; the installed binary and a find_package(softgrains) project run")
