add_library(tableclear_perception cloud.cpp cloud_headers.cpp perceive.cpp filter_stage.cpp table_stage.cpp segment_stage.cpp
  model_stage.cpp options.cpp views.cpp)
add_library(tableclear::perception ALIAS tableclear_perception)
target_include_directories(tableclear_perception PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# PCL and OpenCV stay inside this module's .cpp files: public headers speak Eigen and our types.
target_include_directories(tableclear_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(tableclear_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(tableclear_perception
  PUBLIC tableclear_core
  PRIVATE ${PCL_LIBRARIES} ${OpenCV_LIBS} nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)

# Perception scored against ground truth and the perception benchmark (evaluation.hpp): a target
# of its own, because scoring facts needs state generation (geometry, FCL) and perception itself
# must not depend on it (docs/design.md, modules).
add_library(tableclear_perception_evaluation evaluation.cpp evaluation_report.cpp
  evaluation_view.cpp)
add_library(tableclear::perception_evaluation ALIAS tableclear_perception_evaluation)
target_include_directories(tableclear_perception_evaluation PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(tableclear_perception_evaluation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tableclear_perception_evaluation
  PUBLIC tableclear_perception tableclear_core
  PRIVATE tableclear_geometry ${OpenCV_LIBS} nlohmann_json::nlohmann_json fmt::fmt
          tableclear_warnings)
set_target_properties(tableclear_perception PROPERTIES POSITION_INDEPENDENT_CODE ON)
