cmake_minimum_required(VERSION 3.16)
# C is enabled because PCL 1.13's CMake config pulls in VTK, which needs it (perception).
project(tableclear VERSION 0.1.0 LANGUAGES C CXX)

option(TABLECLEAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TABLECLEAR_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(TABLECLEAR_BUILD_EXAMPLES "Build the example programs under examples/" OFF)
option(TABLECLEAR_BUILD_PYTHON "Build the Python bindings (python/, pybind11)" ON)
option(TABLECLEAR_SANITIZE "Build everything with AddressSanitizer + UBSan (cmake/Sanitizers.cmake)" OFF)
option(TABLECLEAR_BUILD_FUZZERS "Build the libFuzzer harnesses under fuzz/ (Clang; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  endif()
endif()

include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Qhull REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(urdfdom REQUIRED)
# motion: Debian's OMPL 1.5 config defines OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (no imported target).
find_package(ompl REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters sample_consensus segmentation surface search kdtree features octree)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
# sim: Debian's libmujoco-dev ships a CMake config (mujoco::mujoco); OSMesa has none.
find_package(mujoco 2.2 REQUIRED)
find_library(TABLECLEAR_OSMESA_LIBRARY OSMesa REQUIRED)
find_path(TABLECLEAR_OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# Headers the modules share but users do not see (src/<module>/*.hpp included as
# "<module>/name.hpp", e.g. core/json_reader.hpp, which pulls in nlohmann-json): never installed,
# linked PRIVATE as $<BUILD_INTERFACE:tableclear_internal> so that no export names it.
add_library(tableclear_internal INTERFACE)
target_include_directories(tableclear_internal INTERFACE ${PROJECT_SOURCE_DIR}/src)
add_subdirectory(src/core)
add_subdirectory(src/symbolic)
add_subdirectory(src/geometry)
add_subdirectory(src/sim)
add_subdirectory(src/kinematics)
add_subdirectory(src/motion)
add_subdirectory(src/reach)
add_subdirectory(src/perception)
add_subdirectory(src/stereo)
add_subdirectory(src/calibration)
add_subdirectory(src/pipeline)
add_subdirectory(src/report)
add_subdirectory(apps/tableclear)

if(TABLECLEAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# After enable_testing(): python/ registers the pytest suite.
if(TABLECLEAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TABLECLEAR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(TABLECLEAR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# The readers' fuzz harnesses: libFuzzer programs (TABLECLEAR_BUILD_FUZZERS), or replay tests of
# their regression files and corpora in the ordinary build (fuzz/CMakeLists.txt).
if(TABLECLEAR_BUILD_FUZZERS OR TABLECLEAR_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# The installed package: one component per module, each with a targets file of its own
# (tableclear-<module>-targets.cmake), so that find_package(tableclear COMPONENTS core symbolic)
# loads those two and finds only the packages they need (cmake/tableclearConfig.cmake.in).
# Listed in dependency order: a module comes after every module it links.
set(TABLECLEAR_PACKAGE_COMPONENTS core symbolic geometry kinematics loop motion reach perception
    perception_evaluation stereo calibration sim calibration_sim pipeline experiment report)
# The public headers are C++17 (std::optional, structured bindings): consumers compile as such.
target_compile_features(tableclear_core PUBLIC cxx_std_17)
set(TABLECLEAR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tableclear)
install(EXPORT tableclear-warnings NAMESPACE tableclear:: DESTINATION ${TABLECLEAR_CMAKE_DIR}
        FILE tableclear-warnings-targets.cmake)
foreach(module IN LISTS TABLECLEAR_PACKAGE_COMPONENTS)
  set_target_properties(tableclear_${module} PROPERTIES EXPORT_NAME ${module})
  install(TARGETS tableclear_${module} EXPORT tableclear-${module}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT tableclear-${module} NAMESPACE tableclear:: DESTINATION ${TABLECLEAR_CMAKE_DIR}
          FILE tableclear-${module}-targets.cmake)
endforeach()
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(cmake/tableclearConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tableclearConfig.cmake INSTALL_DESTINATION ${TABLECLEAR_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tableclearConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tableclearConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tableclearConfigVersion.cmake
        DESTINATION ${TABLECLEAR_CMAKE_DIR})

# The package test: install into the build tree, then configure, build and run the consumer
# project tests/package/ against that prefix (tests/package/consume.cmake).
if(TABLECLEAR_BUILD_TESTS)
  add_test(NAME package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${PROJECT_SOURCE_DIR}/tests/package
      -DWORK_DIR=${PROJECT_BINARY_DIR}/package-test -DCONFIG=$<CONFIG>
      -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DC_COMPILER=${CMAKE_C_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -DPYTHON=$<$<BOOL:${TABLECLEAR_BUILD_PYTHON}>:${Python_EXECUTABLE}>
      -P ${PROJECT_SOURCE_DIR}/tests/package/consume.cmake)
  set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 900)
endif()
