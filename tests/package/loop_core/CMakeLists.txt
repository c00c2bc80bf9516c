# A consumer of the loop core alone, as a user with their own perception and motion planning
# would be (e.g. MoveIt): find_package with COMPONENTS loop must not look for PCL, OpenCV, MuJoCo
# or OMPL. The package test (consume.cmake) configures it with those packages' configs hidden
# (CMAKE_DISABLE_FIND_PACKAGE_*) and checks with ldd that the program loads none of them.
cmake_minimum_required(VERSION 3.16)
project(tableclear_loop_consumer LANGUAGES CXX)

find_package(tableclear 0.1 REQUIRED COMPONENTS loop)
message(STATUS "tableclear ${tableclear_VERSION} from ${tableclear_DIR}")
foreach(heavy pipeline perception sim motion reach report experiment)
  if(TARGET tableclear::${heavy})
    message(FATAL_ERROR "COMPONENTS loop defined tableclear::${heavy}")
  endif()
endforeach()

add_executable(loop_consumer main.cpp)
target_link_libraries(loop_consumer PRIVATE tableclear::loop)
