# Generates the oblique head phantom, opens it with `viren --screenshot`, and compares the
# screenshot with tests/baselines/workstation_head_phantom.png. The volume is opened by a
# relative name from inside WORK, so that the status bar ("Loaded head.nrrd") reads the same
# wherever the project is cloned; --no-settings keeps the user's saved layout out of it.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${CLI} phantom head --size 96,96,64 --spacing 1.6,1.6,2.5 --oblique
                        -o ${WORK}/head.nrrd
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "viren-cli phantom failed (${rc})")
endif()
execute_process(COMMAND ${VIREN} head.nrrd --no-settings --screenshot shot.png --size 1200x700
                WORKING_DIRECTORY ${WORK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "viren --screenshot failed (${rc}): ${out} ${err}")
endif()
execute_process(COMMAND ${COMPARE} ${WORK}/shot.png workstation_head_phantom 24 0.01
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "screenshot differs from the baseline: ${err}${out}")
endif()
