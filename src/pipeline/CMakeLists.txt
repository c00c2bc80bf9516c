add_library(tableclear_pipeline loop.cpp decision.cpp faults.cpp push_prediction.cpp rollout_scene.cpp lookahead.cpp experiment.cpp reactive.cpp trace.cpp kinematic_environment.cpp sim_environment.cpp
  stereo_sim_environment.cpp)
add_library(tableclear::pipeline ALIAS tableclear_pipeline)
target_include_directories(tableclear_pipeline PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_pipeline
  PUBLIC tableclear_reach tableclear_sim tableclear_stereo tableclear_perception tableclear_geometry tableclear_kinematics tableclear_symbolic tableclear_core
  PRIVATE nlohmann_json::nlohmann_json tableclear_warnings)
set_target_properties(tableclear_pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)
