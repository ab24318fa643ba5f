# C++ unit tests (doctest): one ctest entry per source file, so ctest -j runs them side by side.
file(GLOB CORE_TEST_SOURCES CONFIGURE_DEPENDS core/test_*.cpp)
add_executable(core_tests doctest_main.cpp ${CORE_TEST_SOURCES})
target_include_directories(core_tests PRIVATE ${DOCTEST_INCLUDE_DIR})
target_link_libraries(core_tests PRIVATE hemodpd_core hemodpd_io hemodpd_render ${VTK_LIBRARIES} HDF5::HDF5)
vtk_module_autoinit(TARGETS core_tests MODULES ${VTK_LIBRARIES})
foreach(src ${CORE_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME core.${name} COMMAND core_tests --source-file=*${name}.cpp --no-version)
endforeach()

# Short physics checks against reference numbers.
file(GLOB VALIDATION_SOURCES CONFIGURE_DEPENDS validation/test_*.cpp)
add_executable(validation_tests doctest_main.cpp ${VALIDATION_SOURCES})
target_include_directories(validation_tests PRIVATE ${DOCTEST_INCLUDE_DIR})
target_link_libraries(validation_tests PRIVATE hemodpd_core)
foreach(src ${VALIDATION_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME validation.${name} COMMAND validation_tests --source-file=*${name}.cpp --no-version)
endforeach()

# Lua tests: each script runs in the executable and fails by raising an error.
file(GLOB LUA_TESTS CONFIGURE_DEPENDS bindings/test_*.lua)
foreach(script ${LUA_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME bindings.${name} COMMAND hemodpd ${script}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# Physics checks written as Lua scripts (experiments in quick mode).
file(GLOB LUA_VALIDATION CONFIGURE_DEPENDS validation/test_*.lua)
foreach(script ${LUA_VALIDATION})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME validation.${name} COMMAND hemodpd ${script}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# add_cells warns of the exact sweep's shortfall at a large step (the cells at dt 0.002, not
# those at 0.0001, which come first).
add_test(NAME bindings.exact_sweep_warning
         COMMAND hemodpd ${CMAKE_CURRENT_SOURCE_DIR}/bindings/exact_sweep_warning.lua)
set_tests_properties(bindings.exact_sweep_warning PROPERTIES PASS_REGULAR_EXPRESSION
  "hemodpd: warning: add_cells 'cells at dt 0.002': viscosity_integration = \"exact\" at dt 0.002, where the edges' rate \\(gamma\\^T \\+ gamma\\^C\\) \\(2/m\\) dt is 3.38: the sweep then realises less[^\n]*\nadded")

# The REPL answers a piped session.
add_test(NAME bindings.repl_piped
         COMMAND ${CMAKE_COMMAND} -DHEMODPD=$<TARGET_FILE:hemodpd>
                 -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/bindings/repl_session.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/bindings/check_repl.cmake)

# The command line.
add_test(NAME bindings.command_line
         COMMAND ${CMAKE_COMMAND} -DHEMODPD=$<TARGET_FILE:hemodpd>
                 -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/bindings/args_script.lua
                 -DSTDIN=${CMAKE_CURRENT_SOURCE_DIR}/bindings/repl_session.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/bindings/check_cli.cmake)

# One simulation over several MPI ranks, against the same simulation whole on every rank: on 2
# and on 3 ranks of mpirun (oversubscribed on a 2-core machine; Open MPI's flags).
if(HEMODPD_MPI)
  # hemodpd_mpi_test(NAME RANKS SCRIPT [ARGS...]): SCRIPT (in tests/mpi) under mpirun on RANKS
  # ranks (1: hemodpd alone), in the build folder, one thread per rank
  function(hemodpd_mpi_test name ranks script)
    set(launch ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks})
    if(ranks EQUAL 1)
      set(launch "")
    endif()
    add_test(NAME ${name}
             COMMAND ${launch} $<TARGET_FILE:hemodpd> ${CMAKE_CURRENT_SOURCE_DIR}/mpi/${script} ${ARGN}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES PROCESSORS ${ranks}
                         ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  endfunction()
  foreach(ranks 2 3)
    hemodpd_mpi_test(mpi.test_decomposed_fluid_${ranks} ${ranks} test_decomposed_fluid.lua)
  endforeach()
  # 4 ranks in a grid of 2 x 2 x 1 boxes: ghosts across edges and corners
  hemodpd_mpi_test(mpi.test_decomposed_fluid_2x2x1 4 test_decomposed_fluid.lua 2x2x1)
  # the checkpoint written on 2 ranks, restored on 3 and on 1
  set_tests_properties(mpi.test_decomposed_fluid_2 PROPERTIES FIXTURES_SETUP decomposed_checkpoint)
  hemodpd_mpi_test(mpi.test_restore_decomposed_3 3 test_restore_decomposed.lua decomposed_2.h5)
  hemodpd_mpi_test(mpi.test_restore_decomposed_1 1 test_restore_decomposed.lua decomposed_2.h5)
  set_tests_properties(mpi.test_restore_decomposed_3 mpi.test_restore_decomposed_1 PROPERTIES
                       FIXTURES_REQUIRED decomposed_checkpoint)
  # walls: plane Poiseuille flow, slabs along the flow on 2 ranks and across it on 3; the 2-rank
  # checkpoint restored on 3 ranks and on 1
  hemodpd_mpi_test(mpi.test_decomposed_wall_x_2 2 test_decomposed_wall.lua x)
  hemodpd_mpi_test(mpi.test_decomposed_wall_z_3 3 test_decomposed_wall.lua z)
  set_tests_properties(mpi.test_decomposed_wall_x_2 PROPERTIES FIXTURES_SETUP decomposed_wall_checkpoint)
  hemodpd_mpi_test(mpi.test_restore_decomposed_wall_3 3 test_decomposed_wall.lua z decomposed_wall_2.h5)
  hemodpd_mpi_test(mpi.test_restore_decomposed_wall_1 1 test_decomposed_wall.lua x decomposed_wall_2.h5)
  set_tests_properties(mpi.test_restore_decomposed_wall_3 mpi.test_restore_decomposed_wall_1 PROPERTIES
                       FIXTURES_REQUIRED decomposed_wall_checkpoint)
  # cells kept whole on the rank of their centre: slabs along x on 2 and 3 ranks; the 2-rank
  # checkpoint restored on 3 ranks and on 1
  foreach(ranks 2 3)
    hemodpd_mpi_test(mpi.test_decomposed_cells_${ranks} ${ranks} test_decomposed_cells.lua x)
  endforeach()
  set_tests_properties(mpi.test_decomposed_cells_2 PROPERTIES FIXTURES_SETUP decomposed_cells_checkpoint)
  hemodpd_mpi_test(mpi.test_restore_decomposed_cells_3 3 test_decomposed_cells.lua y decomposed_cells_2.h5)
  hemodpd_mpi_test(mpi.test_restore_decomposed_cells_1 1 test_decomposed_cells.lua x decomposed_cells_2.h5)
  set_tests_properties(mpi.test_restore_decomposed_cells_3 mpi.test_restore_decomposed_cells_1 PROPERTIES
                       FIXTURES_REQUIRED decomposed_cells_checkpoint)
  # the Shardlow sweep's pairs across the cut, on 2 ranks
  hemodpd_mpi_test(mpi.test_decomposed_shardlow_2 2 test_decomposed_shardlow.lua)
  # a rigid bead glued to a cell, across the cut, on 2 ranks
  hemodpd_mpi_test(mpi.test_decomposed_body_2 2 test_decomposed_body.lua)
  # a white cell bonding to a wall across the cut, on 2 and 3 ranks
  foreach(ranks 2 3)
    hemodpd_mpi_test(mpi.test_decomposed_adhesion_${ranks} ${ranks} test_decomposed_adhesion.lua)
  endforeach()
  # the blood tube's and the parachute's default (the membrane viscosity, integrated cell by cell) is
  # refused over 2 ranks
  hemodpd_mpi_test(mpi.test_blood_tube_membrane_viscosity_2 2 test_membrane_viscosity_refused.lua
                   blood_tube viscosity.csv)
  hemodpd_mpi_test(mpi.test_parachute_membrane_viscosity_2 2 test_membrane_viscosity_refused.lua
                   parachute shape.csv)
  # the experiments' smoke runs on 2 ranks against their outputs tests' runs on one
  foreach(experiment parachute blood_tube cytometry adhesion)
    if(experiment STREQUAL "parachute")
      set(csv shape.csv)
      # the membrane viscosity's integration runs on one rank: the departure without it, against
      # the outputs test's one-rank run of the same
      set(files shape.png transition.csv frames/cell_2.4e-19_130.png
                vtu/cell_2.4e-19_130_000000.vtu movie_frames/frame_0000.png word=no_membrane_viscosity)
    elseif(experiment STREQUAL "cytometry")
      set(csv moduli.csv)
      set(files moduli.png response.csv)
    elseif(experiment STREQUAL "adhesion")
      set(csv states.csv)
      set(files state_diagram.png trajectories.csv)
    endif()
    set(reference out_test_${experiment})
    if(experiment STREQUAL "parachute")
      set(reference out_test_parachute_no_membrane_viscosity)
    endif()
    if(experiment STREQUAL "blood_tube")
      # the membrane viscosity's integration runs on one rank: the departure without it, against
      # the outputs test's one-rank run of the same
      set(csv viscosity.csv)
      set(files profiles.csv series.csv viscosity.png word=no_membrane_viscosity)
      set(reference out_test_blood_tube_no_membrane_viscosity)
    endif()
    hemodpd_mpi_test(mpi.test_${experiment}_smoke_2 2 test_experiment_smoke.lua ${experiment} ${csv}
                     ${reference} ${files})
    set_tests_properties(bindings.test_${experiment}_outputs PROPERTIES
                         FIXTURES_SETUP ${experiment}_one_rank)
    set_tests_properties(mpi.test_${experiment}_smoke_2 PROPERTIES
                         FIXTURES_REQUIRED ${experiment}_one_rank)
  endforeach()
endif()

# Benchmarks print figures; they are not tests and ctest does not run them.
add_executable(bench_dpd benchmarks/bench_dpd.cpp)
target_link_libraries(bench_dpd PRIVATE hemodpd_core)
add_executable(bench_membrane benchmarks/bench_membrane.cpp)
target_link_libraries(bench_membrane PRIVATE hemodpd_core)

# Under the sanitizers, the GL driver that VTK loads for pictures (Mesa, dlopen'ed) leaves a
# few allocations that LeakSanitizer cannot attribute; leak checking is off for the tests that
# render only (address and undefined-behaviour checks stay on).
if(HEMODPD_SANITIZE)
  set_tests_properties(core.test_render bindings.test_walls bindings.test_parachute_outputs
                       PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
add_executable(bench_walls benchmarks/bench_walls.cpp)
target_link_libraries(bench_walls PRIVATE hemodpd_core)

# cmake --install gives a hemodpd that finds its data wherever it runs.
add_test(NAME bindings.install
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/out_test_install
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/bindings/check_install.cmake)
