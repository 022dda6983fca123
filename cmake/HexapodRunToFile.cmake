# cmake -DEXE=program -DARG=argument -DOUT=file -P HexapodRunToFile.cmake: runs EXE ARG and
# writes its stdout to OUT; a failing run fails the build (a generator must not be skipped).
get_filename_component(dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
execute_process(COMMAND ${EXE} ${ARG} OUTPUT_FILE ${OUT}.tmp RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  file(REMOVE ${OUT}.tmp)
  message(FATAL_ERROR "${EXE} ${ARG} failed (${rc}): ${err}")
endif()
file(RENAME ${OUT}.tmp ${OUT})
