# The command line: -e chunks, script arguments as in lua, -i into the REPL, -v, bad options.
function(run_hemodpd out_var rc_var)
  execute_process(COMMAND ${HEMODPD} ${ARGN} INPUT_FILE ${STDIN} OUTPUT_VARIABLE out
                  ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 60)
  set(${out_var} "${out}${err}" PARENT_SCOPE)
  set(${rc_var} "${rc}" PARENT_SCOPE)
endfunction()
function(expect text pattern)
  if(NOT "${text}" MATCHES "${pattern}")
    message(FATAL_ERROR "expected '${pattern}' in:\n${text}")
  endif()
endfunction()

run_hemodpd(out rc -e "preset = 42" ${SCRIPT} a b)
expect("${out}" "script args_script.lua args a,b n 2")
expect("${out}" "from -e 42")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit code ${rc}")
endif()

run_hemodpd(out rc -e "print(1 + 1)")
expect("${out}" "^2\n")

run_hemodpd(out rc -e "error('bad chunk')")
expect("${out}" "bad chunk")
if(rc EQUAL 0)
  message(FATAL_ERROR "an error in -e must give a non-zero exit code")
endif()

run_hemodpd(out rc -v)
expect("${out}" "HDF5 [0-9]")
expect("${out}" "VTK 9")

run_hemodpd(out rc --bogus)
expect("${out}" "unknown option '--bogus'")

run_hemodpd(out rc /nonexistent/script.lua)
expect("${out}" "cannot open /nonexistent/script.lua")

# -i: the script runs, then the REPL reads stdin (here the session file)
run_hemodpd(out rc -i ${SCRIPT})
expect("${out}" "script args_script.lua")
expect("${out}" "after the error")
