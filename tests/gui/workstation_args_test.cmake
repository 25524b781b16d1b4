# Issue 10: the workstation refuses a non-finite --crosshair and a --size with trailing text
# (exit 2 and the reason on stderr), through the same parsers as viren-cli; issue 15: a --db
# that is a folder, and a --db file the DICOM browser opens.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${CLI} phantom tube --size 24,24,16 -o ${WORK}/tube.nrrd RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "viren-cli phantom failed (${rc})")
endif()
foreach(case "--crosshair;nan,0,0;'nan' is not a number"
             "--crosshair;1,inf,2;'inf' is not a finite number"
             "--size;1400x900junk;'1400x900junk' is not 2 whole numbers"
             "--db;${WORK};--db takes a database file")
  list(GET case 0 option)
  list(GET case 1 value)
  list(GET case 2 reason)
  execute_process(COMMAND ${VIREN} ${WORK}/tube.nrrd --no-settings --screenshot ${WORK}/shot.png
                          ${option} ${value}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "viren ${option} ${value}: exit ${rc}, expected 2: ${err}")
  endif()
  string(FIND "${err}" "${reason}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "viren ${option} ${value}: '${reason}' not in: ${err}")
  endif()
  if(EXISTS ${WORK}/shot.png)
    message(FATAL_ERROR "viren ${option} ${value} wrote a screenshot")
  endif()
endforeach()
# `--db FILE` reaches the DICOM browser: with its layout shown the pane opens (and so creates)
# the database named on the command line.
execute_process(COMMAND ${VIREN} ${WORK}/tube.nrrd --no-settings --screenshot ${WORK}/db.png
                        --layout "DICOM Browser" --db ${WORK}/fresh.sqlite
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "viren --db: exit ${rc}: ${err}")
endif()
if(NOT EXISTS ${WORK}/fresh.sqlite)
  message(FATAL_ERROR "viren --db ${WORK}/fresh.sqlite: the browser did not open that database")
endif()
