# The study report (scripts/cantor2020_report.py) regenerated from the archived reduced runs of
# data/cantor2020/ into the build folder: it must run, write every figure it links, and reach
# the acceptance and Voronoi sections. Guards the script between sweeps, which are the only
# other place it runs. SRC = the source tree, OUT = an empty folder to write into, EXE = the
# softgrains executable: Fig. 1 is drawn from the snapshots of a tiny deformable compaction (9
# grains of disk_q20, two levels, seconds), as the sweep draws it from its frictionless run.
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${EXE}" "${SRC}/cases/deformable_compaction_small.prm" --set "Sample/Number of grains=9"
                        --set "Deformable grains/Mesh=${SRC}/meshes/disk_q20.msh" --set "Compaction/Pressure levels=1e-3, 5e-3"
                        --set "Output/Directory=${OUT}/snapshot_run" --set "Output/Plots=false" --set Threads=1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the snapshot run failed (exit code ${rc})\n${out}${err}")
endif()
file(GLOB runs LIST_DIRECTORIES true "${SRC}/data/cantor2020/reduced_mu*")
list(LENGTH runs n)
if(n EQUAL 0)
  message(FATAL_ERROR "no archived reduced runs in ${SRC}/data/cantor2020")
endif()
execute_process(COMMAND /usr/bin/python3 "${SRC}/scripts/cantor2020_report.py" --docs "${OUT}" --name report
                        --single-grain "${SRC}/data/cantor2020/reduced_single_grain"
                        --snapshots "${OUT}/snapshot_run" ${runs}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "exit code ${rc}\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the report script failed")
endif()
file(READ "${OUT}/report.md" md)
foreach(section "## Acceptance against the paper" "## Figures" "## Strains: Voronoi cells and branch lengths")
  string(FIND "${md}" "${section}" at)
  if(at LESS 0)
    message(FATAL_ERROR "report.md lacks '${section}'")
  endif()
endforeach()
string(REGEX MATCHALL "\\(report/[A-Za-z0-9_]+\\.png\\)" links "${md}")
list(LENGTH links nlinks)
if(nlinks LESS 7)
  message(FATAL_ERROR "report.md links ${nlinks} figures, expected at least 7 (Fig. 1-6 and the Voronoi strain)")
endif()
# Fig. 1 names the run and both of its states (1 at P/E 1e-3 nearest 5e-4, 2 at 5e-3 nearest 0.5).
string(FIND "${md}" "(report/fig1_snapshots.png)" at)
if(at LESS 0)
  message(FATAL_ERROR "report.md lacks Fig. 1 (fig1_snapshots.png)")
endif()
string(REGEX MATCH "Fig. 1:[^\n]*states 1 at P/E = 0.001, 2 at P/E = 0.005" fig1 "${md}")
if(NOT fig1)
  message(FATAL_ERROR "report.md's Fig. 1 caption does not name states 1 and 2 of the snapshot run")
endif()
foreach(link ${links})
  string(REGEX REPLACE "^\\((.*)\\)$" "\\1" png "${link}")
  if(NOT EXISTS "${OUT}/${png}")
    message(FATAL_ERROR "report.md links ${png}, which was not written")
  endif()
endforeach()
