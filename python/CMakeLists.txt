# The Python bindings (issue 19): the extension `tableclear._tableclear` (pybind11, Debian's
# pybind11-dev) and the package `tableclear` around it, assembled in ${PROJECT_BINARY_DIR}/python
# so that `PYTHONPATH=build/python python3 -c "import tableclear"` works after the build, and
# installed into the interpreter's path by `cmake --install` (TABLECLEAR_PYTHON_INSTALL_DIR).
#
# The interpreter is Debian's /usr/bin/python3 where it exists: pybind11, NumPy and pytest come
# from Debian's packages (python3-pybind11, python3-numpy, python3-pytest), which only that
# interpreter sees (a pyenv or conda python3 first on PATH would build a module it cannot import
# NumPy into). Override with -DPython_EXECUTABLE=….
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(TABLECLEAR_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(tableclear_python MODULE
  src/module.cpp src/bind_perception.cpp src/bind_scene.cpp src/bind_symbolic.cpp src/bind_loop.cpp
  src/bind_calibration.cpp)
set_target_properties(tableclear_python PROPERTIES
  OUTPUT_NAME _tableclear
  LIBRARY_OUTPUT_DIRECTORY ${TABLECLEAR_PYTHON_DIR}/tableclear)
target_compile_definitions(tableclear_python PRIVATE TABLECLEAR_VERSION="${PROJECT_VERSION}")
target_link_libraries(tableclear_python PRIVATE tableclear_experiment tableclear_pipeline tableclear_calibration tableclear_warnings)

# The pure-Python part of the package, copied beside the extension at every build.
set(TABLECLEAR_PY_SOURCES tableclear/__init__.py tableclear/errors.py)
foreach(f ${TABLECLEAR_PY_SOURCES})
  add_custom_command(TARGET tableclear_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f}
            ${TABLECLEAR_PYTHON_DIR}/${f})
endforeach()

# Relative to the install prefix: lib/python3.X/dist-packages, on Debian's interpreter's path
# under /usr/local (`sudo cmake --install build --prefix /usr/local`) and under /usr.
set(TABLECLEAR_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages CACHE STRING
    "Where `cmake --install` puts the tableclear package (relative: under the prefix)")
install(TARGETS tableclear_python LIBRARY DESTINATION ${TABLECLEAR_PYTHON_INSTALL_DIR}/tableclear
        COMPONENT python)
install(FILES ${TABLECLEAR_PY_SOURCES} DESTINATION ${TABLECLEAR_PYTHON_INSTALL_DIR}/tableclear
        COMPONENT python)

if(TABLECLEAR_BUILD_TESTS)
  # pytest from Debian's python3-pytest; the tests find the data folder and the CLI through
  # the environment.
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${TABLECLEAR_PYTHON_DIR};TABLECLEAR_CLI=$<TARGET_FILE:tableclear>;TABLECLEAR_SOURCE_DIR=${PROJECT_SOURCE_DIR};TABLECLEAR_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  # The example clears the default scene through its Python environment (exit 0 = cleared).
  add_test(NAME python_example
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/clear_table.py)
  set_tests_properties(python_example PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${TABLECLEAR_PYTHON_DIR}")
endif()
