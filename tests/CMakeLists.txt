include(GoogleTest)
# tableclear_test(NAME SOURCES... LIBS ...): one GoogleTest executable, tests discovered by ctest.
function(tableclear_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main tableclear_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    TABLECLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TABLECLEAR_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    TABLECLEAR_CLI="$<TARGET_FILE:tableclear>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

tableclear_test(test_core
  SOURCES core/test_pose.cpp core/test_mesh.cpp core/test_mesh_io.cpp core/test_scene_io.cpp
          core/test_object_model.cpp core/test_random_scene.cpp core/test_objects_json.cpp
  LIBS tableclear_core nlohmann_json::nlohmann_json)
tableclear_test(test_symbolic
  SOURCES symbolic/test_state.cpp symbolic/test_pddl.cpp symbolic/test_planner.cpp
          symbolic/test_backtracking.cpp symbolic/test_pddl_thesis.cpp
          symbolic/test_fast_downward.cpp symbolic/test_plan_json.cpp
  LIBS tableclear_symbolic)
tableclear_test(test_geometry
  SOURCES geometry/test_gripper.cpp geometry/test_state_generator.cpp geometry/test_state_json.cpp
  LIBS tableclear_geometry)
tableclear_test(test_cli
  SOURCES apps/test_cli.cpp
  LIBS tableclear_symbolic tableclear_core nlohmann_json::nlohmann_json)
add_dependencies(test_cli tableclear)
tableclear_test(test_bench_cli
  SOURCES apps/test_bench_cli.cpp
  LIBS tableclear_core nlohmann_json::nlohmann_json)
add_dependencies(test_bench_cli tableclear)
tableclear_test(test_kinematics
  SOURCES kinematics/test_kinematics.cpp
  LIBS tableclear_kinematics)
tableclear_test(test_reach
  SOURCES reach/test_reachability.cpp reach/test_reach_json.cpp
  LIBS tableclear_reach)
tableclear_test(test_pipeline
  SOURCES pipeline/test_loop.cpp pipeline/test_run_sim.cpp pipeline/test_reactive.cpp
  LIBS tableclear_pipeline)
tableclear_test(test_perception
  SOURCES perception/test_perception.cpp perception/test_perceive_cli.cpp
  LIBS tableclear_perception tableclear_geometry tableclear_core nlohmann_json::nlohmann_json)
add_dependencies(test_perception tableclear)
tableclear_test(test_sim
  SOURCES sim/test_world.cpp
  LIBS tableclear_sim tableclear_geometry tableclear_core)
tableclear_test(test_report
  SOURCES report/test_report.cpp report/test_render_cli.cpp
  LIBS tableclear_report nlohmann_json::nlohmann_json)
add_dependencies(test_report tableclear)
tableclear_test(test_stereo
  SOURCES stereo/test_stereo.cpp stereo/test_stereo_cli.cpp
  LIBS tableclear_pipeline tableclear_stereo tableclear_perception tableclear_sim tableclear_core)
add_dependencies(test_stereo tableclear)
