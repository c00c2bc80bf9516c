# The loop core (tableclear::loop): the closed loop, its decision, memory, records and trace, the
# lookahead's search and the contracts of its backends (backends.hpp). It links no perception,
# motion-planning or physics library (PCL, OpenCV, OMPL, MuJoCo): those enter through the
# backends the caller provides (docs/design.md, modules).
add_library(tableclear_loop loop.cpp decision.cpp lookahead.cpp action_check.cpp faults.cpp
  reactive.cpp trace.cpp)
add_library(tableclear::loop ALIAS tableclear_loop)
target_include_directories(tableclear_loop PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_loop
  PUBLIC tableclear_geometry tableclear_kinematics tableclear_symbolic tableclear_core
  PRIVATE nlohmann_json::nlohmann_json tableclear_warnings)
set_target_properties(tableclear_loop PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The standard backends and the simulated environments (tableclear::pipeline): point-cloud
# perception, the arm's checker (reach), MuJoCo push prediction, the MuJoCo and kinematic
# environments and the stereo camera.
add_library(tableclear_pipeline standard_backends.cpp push_prediction.cpp rollout_scene.cpp
  kinematic_environment.cpp sim_environment.cpp stereo_sim_environment.cpp)
add_library(tableclear::pipeline ALIAS tableclear_pipeline)
target_include_directories(tableclear_pipeline PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_pipeline
  PUBLIC tableclear_loop tableclear_reach tableclear_sim tableclear_stereo tableclear_perception
    tableclear_geometry tableclear_kinematics tableclear_symbolic tableclear_core
  PRIVATE nlohmann_json::nlohmann_json tableclear_warnings)
set_target_properties(tableclear_pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The bench harness (tableclear::experiment): one run's options from its settings
# (loopOptionsFor), runs over scenes and strategies, shards.
add_library(tableclear_experiment experiment.cpp)
add_library(tableclear::experiment ALIAS tableclear_experiment)
target_include_directories(tableclear_experiment PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_experiment
  PUBLIC tableclear_pipeline
  PRIVATE nlohmann_json::nlohmann_json tableclear_warnings)
set_target_properties(tableclear_experiment PROPERTIES POSITION_INDEPENDENT_CODE ON)
