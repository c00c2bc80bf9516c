# A consumer of the symbolic layer alone, as a user planning over facts of their own would be:
# find_package with COMPONENTS core symbolic must not look for PCL, OpenCV, MuJoCo or OMPL. The
# package test (consume.cmake) configures it with those packages' configs hidden
# (CMAKE_DISABLE_FIND_PACKAGE_*) and checks with ldd that the program loads none of them.
cmake_minimum_required(VERSION 3.16)
project(tableclear_core_consumer LANGUAGES CXX)

find_package(tableclear 0.1 REQUIRED COMPONENTS core symbolic)
message(STATUS "tableclear ${tableclear_VERSION} from ${tableclear_DIR}")
foreach(heavy pipeline perception sim motion report)
  if(TARGET tableclear::${heavy})
    message(FATAL_ERROR "COMPONENTS core symbolic defined tableclear::${heavy}")
  endif()
endforeach()

add_executable(core_consumer main.cpp)
target_link_libraries(core_consumer PRIVATE tableclear::symbolic tableclear::core)
