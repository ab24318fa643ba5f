cmake_minimum_required(VERSION 3.18)
# C is enabled because Debian's VTK 9.1 asks for MPI::MPI_C.
project(hemodpd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HEMODPD_NATIVE "Optimise for this machine's processor (-march=native)" ON)
option(HEMODPD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEMODPD_MPI "Run one simulation over several MPI ranks (Open MPI; off: one rank only)" ON)

add_compile_options(-Wall -Wextra -fno-math-errno)
if(HEMODPD_NATIVE)
  add_compile_options(-march=native)
endif()
if(HEMODPD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian packages, listed in scripts/deps)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML RenderingCore
             RenderingOpenGL2 RenderingFreeType RenderingContextOpenGL2 InteractionStyle
             ChartsCore ViewsContext2D IOImage FiltersCore)
find_package(X11 REQUIRED)  # one shared connection to the (private) X server
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4-c++)
pkg_check_modules(EDIT REQUIRED IMPORTED_TARGET libedit)
find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)
if(HEMODPD_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# ---- the physics core: no Lua, VTK or HDF5 below core/ except core/io and core/render
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS
     core/base/*.cpp core/system/*.cpp core/forces/*.cpp core/analysis/*.cpp core/mesh/*.cpp
     core/cells/*.cpp core/walls/*.cpp core/adhesion/*.cpp
     core/bodies/*.cpp core/parallel/*.cpp)
add_library(hemodpd_core STATIC ${CORE_SOURCES})
target_include_directories(hemodpd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hemodpd_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
if(HEMODPD_MPI)
  # only core/parallel/communicator.cpp includes mpi.h
  target_link_libraries(hemodpd_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(hemodpd_core PRIVATE HEMODPD_HAVE_MPI)
endif()

# ---- output: its own target, the one that links HDF5 and VTK
file(GLOB_RECURSE IO_SOURCES CONFIGURE_DEPENDS core/io/*.cpp)
add_library(hemodpd_io STATIC ${IO_SOURCES})
target_link_libraries(hemodpd_io PUBLIC hemodpd_core)
target_link_libraries(hemodpd_io PRIVATE ${VTK_LIBRARIES} HDF5::HDF5)
target_compile_definitions(hemodpd_io PRIVATE HEMODPD_VERSION="${PROJECT_VERSION}")

# ---- pictures: its own target, off-screen VTK rendering
file(GLOB_RECURSE RENDER_SOURCES CONFIGURE_DEPENDS core/render/*.cpp)
add_library(hemodpd_render STATIC ${RENDER_SOURCES})
target_link_libraries(hemodpd_render PUBLIC hemodpd_core)
target_link_libraries(hemodpd_render PRIVATE ${VTK_LIBRARIES} X11::X11)
vtk_module_autoinit(TARGETS hemodpd_render MODULES ${VTK_LIBRARIES})

# ---- Lua bindings and the executable
file(GLOB BINDING_SOURCES CONFIGURE_DEPENDS bindings/wrap_*.cpp bindings/module.cpp
     bindings/lua_helpers.cpp)
# the help system's Lua sources (help texts, help(), completion), built in
set(HELP_LUA ${CMAKE_CURRENT_SOURCE_DIR}/bindings/help/help.lua
             ${CMAKE_CURRENT_SOURCE_DIR}/bindings/help/api.lua)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/help_sources.cpp
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${HELP_LUA}" "-DNAMES=kHelpLua;kApiLua"
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/help_sources.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/bindings/help/embed.cmake
  DEPENDS ${HELP_LUA} ${CMAKE_CURRENT_SOURCE_DIR}/bindings/help/embed.cmake
  COMMENT "Embedding the help sources" VERBATIM)
# the source revision for run.json, looked at on every build
add_custom_target(hemodpd_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/revision.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/bindings/revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp VERBATIM)
add_library(hemodpd_lua STATIC ${BINDING_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/help_sources.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
add_dependencies(hemodpd_lua hemodpd_revision)
target_link_libraries(hemodpd_lua PUBLIC hemodpd_core hemodpd_io hemodpd_render PkgConfig::LUA)
target_compile_definitions(hemodpd_lua PRIVATE HEMODPD_VERSION="${PROJECT_VERSION}")

add_executable(hemodpd bindings/main.cpp bindings/repl.cpp)
target_link_libraries(hemodpd PRIVATE hemodpd_lua PkgConfig::EDIT)
target_compile_definitions(hemodpd PRIVATE HEMODPD_VERSION="${PROJECT_VERSION}"
                           HEMODPD_SHARE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/share")
vtk_module_autoinit(TARGETS hemodpd MODULES ${VTK_LIBRARIES})

# ---- tests and benchmarks
enable_testing()
add_subdirectory(tests)

# ---- install: <prefix>/bin/hemodpd finds <prefix>/share/hemodpd (Lua helpers, reference data,
# pictures) wherever it runs; the experiments go to <prefix>/share/hemodpd/experiments
install(TARGETS hemodpd RUNTIME DESTINATION bin)
install(DIRECTORY share/lua share/reference share/pictures DESTINATION share/hemodpd)
install(DIRECTORY scripts/experiments DESTINATION share/hemodpd FILES_MATCHING PATTERN "*.lua")
install(FILES README.md DESTINATION share/doc/hemodpd)
install(DIRECTORY docs/ DESTINATION share/doc/hemodpd/docs)
