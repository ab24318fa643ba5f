# cmake --install into a fresh prefix; the installed hemodpd, run from another folder, finds its
# Lua helpers and reference data under <prefix>/share/hemodpd and runs an installed experiment.
set(prefix ${WORK}/install_prefix)
file(REMOVE_RECURSE ${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${out}\n${err}")
endif()
foreach(file bin/hemodpd share/hemodpd/lua/hemodpd/flow.lua share/hemodpd/lua/hemodpd/experiment.lua
        share/hemodpd/reference/mills2004_optical_tweezers.csv share/hemodpd/experiments/stretching.lua
        share/doc/hemodpd/README.md share/doc/hemodpd/docs/api.md)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
file(MAKE_DIRECTORY ${WORK}/elsewhere)
set(chunk "local hd = require 'hemodpd'; assert(hd.share_dir == '${prefix}/share/hemodpd', hd.share_dir); require 'hemodpd.flow'; require 'hemodpd.fluids'; assert(io.open(hd.share_dir .. '/reference/mills2004_optical_tweezers.csv')); print('installed ok')")
execute_process(COMMAND ${prefix}/bin/hemodpd -e "${chunk}" WORKING_DIRECTORY ${WORK}/elsewhere
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "installed ok")
  message(FATAL_ERROR "the installed hemodpd does not find its data (${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${prefix}/bin/hemodpd ${prefix}/share/hemodpd/experiments/stretching.lua help
                WORKING_DIRECTORY ${WORK}/elsewhere RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "bending_rigidity_J=2.4e-19 J")
  message(FATAL_ERROR "the installed stretching experiment does not answer help (${rc}):\n${out}\n${err}")
endif()
message(STATUS "installed into ${prefix}: found its data from ${WORK}/elsewhere")
