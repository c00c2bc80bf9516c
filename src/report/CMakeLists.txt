add_library(tableclear_report canvas.cpp top_view.cpp documents.cpp run_report.cpp experiment_report.cpp)
add_library(tableclear::report ALIAS tableclear_report)
target_include_directories(tableclear_report PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# OpenCV stays inside this module's .cpp files: the headers speak Eigen and our types.
target_include_directories(tableclear_report SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tableclear_report
  PUBLIC tableclear_experiment
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json fmt::fmt $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)
set_target_properties(tableclear_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
