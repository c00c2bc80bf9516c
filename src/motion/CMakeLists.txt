add_library(tableclear_motion collision_world.cpp path_planner.cpp trajectory.cpp cartesian.cpp)
add_library(tableclear::motion ALIAS tableclear_motion)
target_include_directories(tableclear_motion PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# OMPL and FCL stay inside this module's .cpp files: public headers speak Eigen and our types.
# Debian's OMPL 1.5 config gives variables only (OMPL_INCLUDE_DIRS, OMPL_LIBRARIES), no target.
target_include_directories(tableclear_motion SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(tableclear_motion
  PUBLIC tableclear_kinematics tableclear_core
  PRIVATE fcl ${OMPL_LIBRARIES} tableclear_warnings)
set_target_properties(tableclear_motion PROPERTIES POSITION_INDEPENDENT_CODE ON)
