# The Python module swarm_dds (docs/python.md): the C++ core _core (pybind11)
# and the package's Python files, laid out in build/python/swarm_dds so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import swarm_dds"
# works straight from the build tree. Debian's numpy, pytest and torch are
# /usr/bin/python3's, whatever python3 comes first on PATH, so that is the
# interpreter the module is built for.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(STATUS "Python module: off (needs pybind11-dev and python3-dev; scripts/setup.sh installs them)")
  return()
endif()
message(STATUS "Python module: on (${Python_EXECUTABLE}, pybind11 ${pybind11_VERSION})")

set(SWARM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# NO_EXTRAS: no LTO and no stripping, like the rest of the build (profiles keep their names).
pybind11_add_module(swarm_python_core MODULE NO_EXTRAS src/module.cpp)
target_include_directories(swarm_python_core PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_python_core PRIVATE swarm_policies swarm_render swarm_sim swarm_warnings)
set_target_properties(swarm_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${SWARM_PYTHON_DIR}/swarm_dds)

# The package's Python files, copied beside _core on every build.
file(GLOB SWARM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swarm_dds/*.py)
set(copied)
foreach(source ${SWARM_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${SWARM_PYTHON_DIR}/swarm_dds/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${SWARM_PYTHON_DIR}/swarm_dds/${name}
                     DEPENDS ${source} COMMENT "swarm_dds/${name}")
  list(APPEND copied ${SWARM_PYTHON_DIR}/swarm_dds/${name})
endforeach()
configure_file(pyproject.toml.in ${SWARM_PYTHON_DIR}/pyproject.toml @ONLY)
add_custom_target(swarm_python ALL DEPENDS ${copied} swarm_python_core)
set(SWARM_PYTHON_BUILT ON PARENT_SCOPE)
