# The Python package `mra`: a pybind11 module (_mra) over the host library, so Python loads
# plugins, checks input and runs trials with the same code as the `mra` CLI, plus a pure-Python
# layer (mra/__init__.py). The build tree holds an importable copy in build/python/mra.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The tests need an interpreter of the module's version with numpy, pandas and pytest (Debian's
# /usr/bin/python3 has them when another python3, such as a pyenv one, comes first in PATH).
set(mra_python_test "")
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  execute_process(COMMAND ${candidate} -c
    "import sys, numpy, pandas, pytest; print('%d.%d' % sys.version_info[:2])"
    OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed ERROR_QUIET)
  if(NOT failed AND version VERSION_EQUAL "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
    set(mra_python_test ${candidate})
    break()
  endif()
endforeach()
set(MRA_PYTHON_TEST_EXECUTABLE "${mra_python_test}" CACHE FILEPATH
  "Python ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR} with numpy, pandas and pytest")

set(mra_python_dir ${CMAKE_BINARY_DIR}/python/mra)
# NO_EXTRAS: no link-time optimisation (the host library is built without it).
pybind11_add_module(_mra NO_EXTRAS src/module.cpp)
target_link_libraries(_mra PRIVATE mra_host)
set_target_properties(_mra PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${mra_python_dir})

# Where the package is installed, relative to the prefix, and where the bundled plugins are
# relative to it (the module, not the interpreter, decides the plugin search path).
set(MRA_PYTHON_INSTALL_DIR lib/python3/dist-packages/mra CACHE STRING
  "Install directory of the Python package, relative to the prefix")
file(RELATIVE_PATH mra_build_plugins ${mra_python_dir} ${MRA_PLUGIN_OUTPUT_DIR})
file(RELATIVE_PATH mra_install_plugins
  /prefix/${MRA_PYTHON_INSTALL_DIR} /prefix/${MRA_PLUGIN_SUBDIR})

set(MRA_PLUGIN_RELATIVE_DIR ${mra_build_plugins})
configure_file(mra/_paths.py.in ${mra_python_dir}/_paths.py @ONLY)
set(MRA_PLUGIN_RELATIVE_DIR ${mra_install_plugins})
configure_file(mra/_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py @ONLY)
configure_file(mra/__init__.py ${mra_python_dir}/__init__.py COPYONLY)

install(TARGETS _mra LIBRARY DESTINATION ${MRA_PYTHON_INSTALL_DIR})
install(FILES mra/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py
  DESTINATION ${MRA_PYTHON_INSTALL_DIR})

# A sanitized module cannot be loaded by an interpreter built without the sanitizer runtime.
if(MRA_BUILD_TESTS AND MRA_SANITIZE)
  message(STATUS "python: the package's tests do not run in sanitizer builds")
elseif(MRA_BUILD_TESTS AND NOT MRA_PYTHON_TEST_EXECUTABLE)
  message(FATAL_ERROR "python: no python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR} with "
    "numpy, pandas and pytest (run scripts/install_deps.sh or set MRA_PYTHON_TEST_EXECUTABLE)")
elseif(MRA_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${MRA_PYTHON_TEST_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS python
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;\
MRA_TEST_FIXTURE_MISBEHAVING=$<TARGET_FILE:mra_host_fixture_misbehaving>")
endif()
