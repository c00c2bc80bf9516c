add_executable(tableclear main.cpp state_command.cpp plan_command.cpp reach_command.cpp run_command.cpp run_environment.cpp scene_state.cpp state_json.cpp
  perceive_command.cpp objects_json.cpp
  scene_command.cpp bench_command.cpp bench_report.cpp render_command.cpp stereo_command.cpp)
target_link_libraries(tableclear PRIVATE tableclear_report tableclear_perception tableclear_stereo tableclear_pipeline tableclear_geometry tableclear_symbolic tableclear_core
  CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt tableclear_warnings)
install(TARGETS tableclear RUNTIME DESTINATION bin)
