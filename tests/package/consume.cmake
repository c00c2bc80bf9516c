# The package test (ctest: package_consumer), run with cmake -P from the top-level
# CMakeLists.txt: install the build tree into WORK_DIR/prefix, then configure, build and run the
# consumer project of this folder against that prefix only.
# Variables: BUILD_DIR CONSUMER_DIR WORK_DIR CONFIG GENERATOR CXX_COMPILER C_COMPILER LAUNCHER,
# PYTHON (the bindings' interpreter; empty without them).
cmake_minimum_required(VERSION 3.16)

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package test: ${what} failed (${rc})\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

if(NOT CONFIG)
  set(CONFIG Release)
endif()
set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer)
file(REMOVE_RECURSE ${WORK_DIR})

step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG})
if(NOT EXISTS ${prefix}/lib/cmake/tableclear/tableclearConfig.cmake)
  message(FATAL_ERROR "package test: no ${prefix}/lib/cmake/tableclear/tableclearConfig.cmake")
endif()
# The Python package, where the bindings were built: importable from the prefix alone.
if(PYTHON)
  file(GLOB python_dirs ${prefix}/lib/python3*/dist-packages)
  if(NOT python_dirs)
    message(FATAL_ERROR "package test: no ${prefix}/lib/python3*/dist-packages")
  endif()
  step("import the installed tableclear" ${CMAKE_COMMAND} -E env PYTHONPATH=${python_dirs}
       ${PYTHON} -c "import tableclear, sys; assert tableclear.__file__.startswith('${prefix}'), tableclear.__file__; print(tableclear.__version__)")
endif()

# consumer(WHAT SOURCE BUILD EXE [configure arguments…]): configures the consumer project SOURCE
# against the prefix only (no package registry, no build tree; it must say it found tableclear
# there), builds it and runs its program EXE; the program's output is left in `step_output`.
function(consumer what source build exe_name)
  set(args -S ${source} -B ${build} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=${CONFIG}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${ARGN})
  if(LAUNCHER)
    list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
  endif()
  step("configuring ${what}" ${CMAKE_COMMAND} ${args})
  string(FIND "${step_output}" "from ${prefix}/lib/cmake/tableclear" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "package test: ${what} did not find tableclear in ${prefix}\n${step_output}")
  endif()
  step("building ${what}" ${CMAKE_COMMAND} --build ${build} --config ${CONFIG})
  set(exe ${build}/${exe_name})
  if(EXISTS ${build}/${CONFIG}/${exe_name})
    set(exe ${build}/${CONFIG}/${exe_name})
  endif()
  step("running ${what}" ${exe})
  set(step_output "${step_output}" PARENT_SCOPE)
  set(consumer_exe ${exe} PARENT_SCOPE)
endfunction()

set(c_compiler_arg)
if(C_COMPILER)
  set(c_compiler_arg -DCMAKE_C_COMPILER=${C_COMPILER})
endif()
consumer("the consumer" ${CONSUMER_DIR} ${consumer_build} consumer ${c_compiler_arg})
set(consumer_output "${step_output}")
message(STATUS "consumer output:\n${consumer_output}")
# The installed CLI: the dispatcher, and one command it hands to a program in libexec/tableclear.
step("installed tableclear --version" ${prefix}/bin/tableclear --version)
step("installed tableclear perceive --help" ${prefix}/bin/tableclear perceive --help)

foreach(line "plan: solved, [0-9]+ actions" "svg: [0-9]+ bytes" "loop: cleared after [0-9]+ actions")
  if(NOT consumer_output MATCHES "${line}")
    message(FATAL_ERROR "package test: the consumer printed no line matching '${line}'")
  endif()
endforeach()

# The symbolic layer alone (core_symbolic/): COMPONENTS core symbolic, with PCL's, OpenCV's,
# MuJoCo's and OMPL's CMake configs hidden — the package must not look for them — and a program
# whose ldd names none of their libraries.
set(hidden_configs)
foreach(hidden PCL OpenCV mujoco ompl VTK)
  list(APPEND hidden_configs -DCMAKE_DISABLE_FIND_PACKAGE_${hidden}=ON)
endforeach()
consumer("the core + symbolic consumer" ${CONSUMER_DIR}/core_symbolic ${WORK_DIR}/core_consumer
         core_consumer ${hidden_configs})
set(core_exe ${consumer_exe})
message(STATUS "core + symbolic consumer output:\n${step_output}")
foreach(line "scene: [0-9]+ objects" "plan: solved, 3 actions, cost 3" "pddl: [0-9]+ bytes")
  if(NOT step_output MATCHES "${line}")
    message(FATAL_ERROR "package test: the core + symbolic consumer printed no line matching '${line}'")
  endif()
endforeach()
# no_heavy_libraries(WHAT EXE): ldd of EXE names none of PCL, OpenCV, MuJoCo, OMPL, VTK, OSMesa.
function(no_heavy_libraries what exe)
  step("ldd of ${what}" ldd ${exe})
  string(TOLOWER "${step_output}" ldd_lower)
  foreach(heavy pcl opencv mujoco ompl vtk OSMesa)
    string(TOLOWER "${heavy}" heavy_lower)
    if(ldd_lower MATCHES "lib${heavy_lower}")
      message(FATAL_ERROR "package test: ${what} loads ${heavy}:\n${step_output}")
    endif()
  endforeach()
  message(STATUS "${what}: ldd names no PCL, OpenCV, MuJoCo, OMPL, VTK or OSMesa")
endfunction()
no_heavy_libraries("the core + symbolic consumer" ${core_exe})

# The loop core alone (loop_core/): COMPONENTS loop, the same configs hidden, a closed loop run
# with backends of the consumer's own.
consumer("the loop-core consumer" ${CONSUMER_DIR}/loop_core ${WORK_DIR}/loop_consumer
         loop_consumer ${hidden_configs})
set(loop_exe ${consumer_exe})
message(STATUS "loop-core consumer output:\n${step_output}")
if(NOT step_output MATCHES "loop core: cleared after 3 actions")
  message(FATAL_ERROR "package test: the loop-core consumer printed no 'loop core: cleared after 3 actions'")
endif()
no_heavy_libraries("the loop-core consumer" ${loop_exe})
