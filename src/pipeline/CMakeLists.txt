add_library(tableclear_pipeline reachability.cpp)
add_library(tableclear::pipeline ALIAS tableclear_pipeline)
target_include_directories(tableclear_pipeline PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_pipeline
  PUBLIC tableclear_geometry tableclear_kinematics tableclear_symbolic tableclear_core
  PRIVATE tableclear_warnings)
