# The reach stage (thesis §3.5): IK of an action's waypoints, the planner's reachability oracle.
# A module of its own, apart from pipeline, so that `tableclear plan` and `tableclear reach` link
# no perception or simulation libraries. It answers in the loop core's contract types
# (pipeline/action_check.hpp): ArmChecker is the loop's action checker for an arm.
add_library(tableclear_reach reachability.cpp arm_checker.cpp arm_motion.cpp reach_json.cpp)
add_library(tableclear::reach ALIAS tableclear_reach)
target_include_directories(tableclear_reach PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_reach
  PUBLIC tableclear_loop tableclear_motion tableclear_geometry tableclear_kinematics tableclear_symbolic tableclear_core
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)
set_target_properties(tableclear_reach PROPERTIES POSITION_INDEPENDENT_CODE ON)
