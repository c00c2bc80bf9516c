add_library(tableclear_sim
  world.cpp
  world_execution.cpp
  world_snapshots.cpp
  world_rendering.cpp
  model_builder.cpp
  arm.cpp
  offscreen.cpp
  mujoco_errors.cpp)
add_library(tableclear::sim ALIAS tableclear_sim)
target_include_directories(tableclear_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# MuJoCo and OSMesa stay inside this module's .cpp files: public headers speak Eigen and our
# types (tableclear/sim/world.hpp holds the World by pimpl).
target_link_libraries(tableclear_sim
  PUBLIC tableclear_core tableclear_geometry tableclear_kinematics
  PRIVATE mujoco::mujoco ${TABLECLEAR_OSMESA_LIBRARY} tableclear_warnings)
target_include_directories(tableclear_sim PRIVATE ${TABLECLEAR_OSMESA_INCLUDE_DIR})
set_target_properties(tableclear_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
