# The default scene is compiled in, so the main job needs no file at run time.
set(TABLECLEAR_DEFAULT_SCENE_JSON ${PROJECT_SOURCE_DIR}/data/scenes/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TABLECLEAR_DEFAULT_SCENE_JSON})
file(READ ${TABLECLEAR_DEFAULT_SCENE_JSON} TABLECLEAR_DEFAULT_SCENE_TEXT)
configure_file(default_scene_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene_text.cpp @ONLY)

add_library(tableclear_core
  pose.cpp
  perception_status.cpp
  mesh.cpp
  mesh_io.cpp
  scene.cpp
  scene_io.cpp
  io.cpp
  object_model.cpp
  footprint.cpp
  raycast.cpp
  depth_camera.cpp
  perfect_perception.cpp
  random_scene.cpp
  designed_scenes.cpp
  benchmark_scenes.cpp
  objects_json.cpp
  parallel.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene_text.cpp)
add_library(tableclear::core ALIAS tableclear_core)
target_include_directories(tableclear_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(tableclear_core
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json Qhull::qhull_r $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)
set_target_properties(tableclear_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
