# calibration: camera-to-robot (hand-eye) calibration. OpenCV stays inside hand_eye.cpp: the
# public headers speak Eigen and our types. The simulated data generator is a target of its own
# (calibration_sim) so that the calibration itself never pulls in MuJoCo.
add_library(tableclear_calibration hand_eye.cpp tool_poses.cpp)
add_library(tableclear::calibration ALIAS tableclear_calibration)
target_include_directories(tableclear_calibration PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(tableclear_calibration SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tableclear_calibration
  PUBLIC tableclear_stereo tableclear_core
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)
set_target_properties(tableclear_calibration PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(tableclear_calibration_sim hand_eye_sim.cpp)
add_library(tableclear::calibration_sim ALIAS tableclear_calibration_sim)
target_include_directories(tableclear_calibration_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_calibration_sim
  PUBLIC tableclear_calibration tableclear_kinematics tableclear_stereo tableclear_core
  PRIVATE tableclear_sim tableclear_warnings)
set_target_properties(tableclear_calibration_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
