# A project that uses an installed tableclear, as a user's would: find_package, link, run.
# Built by the package test (consume.cmake) against `cmake --install` of the build tree; also
# a template for your own project:
#   cmake -S tests/package -B build-consumer -DCMAKE_PREFIX_PATH=/where/tableclear/is/installed
cmake_minimum_required(VERSION 3.16)
# C++ only on purpose: tableclear's package config enables C itself where PCL's VTK needs it.
project(tableclear_consumer LANGUAGES CXX)

find_package(tableclear 0.1 REQUIRED)
message(STATUS "tableclear ${tableclear_VERSION} from ${tableclear_DIR}")

add_executable(consumer main.cpp)
# pipeline brings every module it uses (reach, sim, stereo, perception, geometry, kinematics,
# symbolic, core); report is added for its fmt dependency.
target_link_libraries(consumer PRIVATE tableclear::pipeline tableclear::report)
