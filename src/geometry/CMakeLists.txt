add_library(tableclear_geometry gripper.cpp state_generator.cpp state_workspace.cpp state_on.cpp
  state_grasp.cpp state_push.cpp state_singulation.cpp waypoints.cpp state_json.cpp)
add_library(tableclear::geometry ALIAS tableclear_geometry)
target_include_directories(tableclear_geometry PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# FCL stays inside this module's .cpp files: public headers speak Eigen and our types.
target_link_libraries(tableclear_geometry
  PUBLIC tableclear_core tableclear_symbolic
  PRIVATE fcl nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)
set_target_properties(tableclear_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
