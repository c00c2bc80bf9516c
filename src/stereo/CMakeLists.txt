add_library(tableclear_stereo stereo.cpp storage_layout.cpp)
add_library(tableclear::stereo ALIAS tableclear_stereo)
target_include_directories(tableclear_stereo PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# OpenCV stays inside this module's .cpp files: the public header speaks Eigen and our types.
target_include_directories(tableclear_stereo SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tableclear_stereo
  PUBLIC tableclear_core
  PRIVATE ${OpenCV_LIBS} tableclear_warnings)
set_target_properties(tableclear_stereo PROPERTIES POSITION_INDEPENDENT_CODE ON)
