# The WAM's URDF is compiled in, so barrettWam() reads no file at run time.
set(TABLECLEAR_WAM7_URDF ${PROJECT_SOURCE_DIR}/data/robots/wam7.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TABLECLEAR_WAM7_URDF})
file(READ ${TABLECLEAR_WAM7_URDF} TABLECLEAR_WAM7_URDF_TEXT)
configure_file(wam7_urdf_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/wam7_urdf_text.cpp @ONLY)

add_library(tableclear_kinematics
  robot_model.cpp
  ik.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/wam7_urdf_text.cpp)
add_library(tableclear::kinematics ALIAS tableclear_kinematics)
target_include_directories(tableclear_kinematics PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# urdfdom (and its TinyXML and console_bridge) stay inside this module's .cpp files: public
# headers speak Eigen and our types.
target_link_libraries(tableclear_kinematics
  PUBLIC tableclear_core
  PRIVATE urdfdom::urdfdom_model tableclear_warnings)
set_target_properties(tableclear_kinematics PROPERTIES POSITION_INDEPENDENT_CODE ON)
