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
  foreach(ranks 2 3)
    add_test(NAME mpi.test_decomposed_fluid_${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                     ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:hemodpd>
                     ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_fluid.lua
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(mpi.test_decomposed_fluid_${ranks} PROPERTIES PROCESSORS ${ranks}
                         ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  endforeach()
  # 4 ranks in a grid of 2 x 2 x 1 boxes: ghosts across edges and corners
  add_test(NAME mpi.test_decomposed_fluid_2x2x1
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                   ${MPIEXEC_NUMPROC_FLAG} 4 $<TARGET_FILE:hemodpd>
                   ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_fluid.lua 2x2x1
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.test_decomposed_fluid_2x2x1 PROPERTIES PROCESSORS 4
                       ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  # the checkpoint written on 2 ranks, restored on 3 and on 1
  set_tests_properties(mpi.test_decomposed_fluid_2 PROPERTIES FIXTURES_SETUP decomposed_checkpoint)
  add_test(NAME mpi.test_restore_decomposed_3
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                   ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:hemodpd>
                   ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_restore_decomposed.lua decomposed_2.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME mpi.test_restore_decomposed_1
           COMMAND hemodpd ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_restore_decomposed.lua decomposed_2.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.test_restore_decomposed_3 mpi.test_restore_decomposed_1 PROPERTIES
                       FIXTURES_REQUIRED decomposed_checkpoint
                       ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  set_tests_properties(mpi.test_restore_decomposed_3 PROPERTIES PROCESSORS 3)
  # walls: plane Poiseuille flow, slabs along the flow on 2 ranks and across it on 3; the 2-rank
  # checkpoint restored on 3 ranks and on 1
  foreach(cut x_2 z_3)
    string(REGEX MATCH "^[xyz]" axis ${cut})
    string(REGEX MATCH "[0-9]+$" ranks ${cut})
    add_test(NAME mpi.test_decomposed_wall_${cut}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                     ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:hemodpd>
                     ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_wall.lua ${axis}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(mpi.test_decomposed_wall_${cut} PROPERTIES PROCESSORS ${ranks}
                         ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  endforeach()
  set_tests_properties(mpi.test_decomposed_wall_x_2 PROPERTIES FIXTURES_SETUP decomposed_wall_checkpoint)
  add_test(NAME mpi.test_restore_decomposed_wall_3
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                   ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:hemodpd>
                   ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_wall.lua z decomposed_wall_2.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME mpi.test_restore_decomposed_wall_1
           COMMAND hemodpd ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_wall.lua x decomposed_wall_2.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.test_restore_decomposed_wall_3 mpi.test_restore_decomposed_wall_1 PROPERTIES
                       FIXTURES_REQUIRED decomposed_wall_checkpoint
                       ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  set_tests_properties(mpi.test_restore_decomposed_wall_3 PROPERTIES PROCESSORS 3)
  # cells kept whole on the rank of their centre: slabs along x on 2 and 3 ranks; the 2-rank
  # checkpoint restored on 3 ranks and on 1
  foreach(ranks 2 3)
    add_test(NAME mpi.test_decomposed_cells_${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                     ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:hemodpd>
                     ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_cells.lua x
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(mpi.test_decomposed_cells_${ranks} PROPERTIES PROCESSORS ${ranks}
                         ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  endforeach()
  set_tests_properties(mpi.test_decomposed_cells_2 PROPERTIES FIXTURES_SETUP decomposed_cells_checkpoint)
  add_test(NAME mpi.test_restore_decomposed_cells_3
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                   ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:hemodpd>
                   ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_cells.lua y decomposed_cells_2.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME mpi.test_restore_decomposed_cells_1
           COMMAND hemodpd ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_cells.lua x decomposed_cells_2.h5
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.test_restore_decomposed_cells_3 mpi.test_restore_decomposed_cells_1 PROPERTIES
                       FIXTURES_REQUIRED decomposed_cells_checkpoint
                       ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  set_tests_properties(mpi.test_restore_decomposed_cells_3 PROPERTIES PROCESSORS 3)
  # a rigid bead glued to a cell, across the cut, on 2 ranks
  add_test(NAME mpi.test_decomposed_body_2
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                   ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:hemodpd>
                   ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_body.lua
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mpi.test_decomposed_body_2 PROPERTIES PROCESSORS 2
                       ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  # a white cell bonding to a wall across the cut, on 2 and 3 ranks
  foreach(ranks 2 3)
    add_test(NAME mpi.test_decomposed_adhesion_${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                     ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:hemodpd>
                     ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_decomposed_adhesion.lua
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(mpi.test_decomposed_adhesion_${ranks} PROPERTIES PROCESSORS ${ranks}
                         ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
  endforeach()
  # the experiments' smoke runs on 2 ranks against their outputs tests' runs on one
  foreach(experiment parachute blood_tube cytometry adhesion)
    if(experiment STREQUAL "parachute")
      set(csv shape.csv)
      set(files shape.png transition.csv frames/cell_2.4e-19_130.png
                vtu/cell_2.4e-19_130_000000.vtu movie_frames/frame_0000.png)
    elseif(experiment STREQUAL "cytometry")
      set(csv moduli.csv)
      set(files moduli.png response.csv)
    elseif(experiment STREQUAL "adhesion")
      set(csv states.csv)
      set(files state_diagram.png trajectories.csv)
    else()
      set(csv viscosity.csv)
      set(files profiles.csv series.csv viscosity.png)
    endif()
    add_test(NAME mpi.test_${experiment}_smoke_2
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                     ${MPIEXEC_NUMPROC_FLAG} 2 $<TARGET_FILE:hemodpd>
                     ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_experiment_smoke.lua ${experiment} ${csv}
                     out_test_${experiment} ${files}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(bindings.test_${experiment}_outputs PROPERTIES
                         FIXTURES_SETUP ${experiment}_one_rank)
    set_tests_properties(mpi.test_${experiment}_smoke_2 PROPERTIES PROCESSORS 2
                         FIXTURES_REQUIRED ${experiment}_one_rank
                         ENVIRONMENT "OMP_NUM_THREADS=1;ASAN_OPTIONS=detect_leaks=0")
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
