include(GoogleTest)
# Labels: `fast` for quick suites that need neither the CLI binary nor rendering (OSMesa), the
# ones scripts/sanitize.sh builds (target tableclear_fast_tests) and runs under ASan+UBSan
# (`ctest -L fast`); `slow` for the rest. A test listed here must link none of perception, sim,
# pipeline, report, and not run the CLI.
set(TABLECLEAR_FAST_TESTS test_core test_symbolic test_geometry test_kinematics test_motion test_reach
    test_termination test_loop_core)
add_custom_target(tableclear_fast_tests)

# tableclear_test(NAME SOURCES... LIBS ...): one GoogleTest executable, tests discovered by ctest.
function(tableclear_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main tableclear_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    TABLECLEAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TABLECLEAR_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    TABLECLEAR_CLI="$<TARGET_FILE:tableclear>")
  set(label slow)
  if(name IN_LIST TABLECLEAR_FAST_TESTS)
    set(label fast)
    add_dependencies(tableclear_fast_tests ${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${label})
endfunction()

tableclear_test(test_core
  SOURCES core/test_pose.cpp core/test_mesh.cpp core/test_mesh_io.cpp core/test_scene_io.cpp
          core/test_object_model.cpp core/test_random_scene.cpp core/test_objects_json.cpp
          core/test_benchmark_scenes.cpp core/test_designed_scenes.cpp core/test_footprint.cpp
          core/test_splitmix.cpp core/test_parallel.cpp
  LIBS tableclear_core tableclear_internal nlohmann_json::nlohmann_json)
# One termination condition through the planner, IK and OMPL (core/termination.hpp).
tableclear_test(test_termination
  SOURCES core/test_termination.cpp
  LIBS tableclear_motion tableclear_kinematics tableclear_symbolic tableclear_core)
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
# Hostile input at every boundary of the real binary (issue 20): crashes, hangs, huge claims.
tableclear_test(test_hostile_input
  SOURCES apps/test_hostile_input.cpp
  LIBS tableclear_core nlohmann_json::nlohmann_json)
add_dependencies(test_hostile_input tableclear)
tableclear_test(test_bench_cli
  SOURCES apps/test_bench_cli.cpp apps/test_bench_shard.cpp
  LIBS tableclear_core nlohmann_json::nlohmann_json)
add_dependencies(test_bench_cli tableclear)
tableclear_test(test_kinematics
  SOURCES kinematics/test_kinematics.cpp kinematics/test_collision_geometry.cpp
  LIBS tableclear_kinematics)
tableclear_test(test_motion
  SOURCES motion/test_motion.cpp motion/test_trajectory.cpp motion/test_cartesian.cpp
  LIBS tableclear_motion)
tableclear_test(test_reach
  SOURCES reach/test_reachability.cpp reach/test_reach_json.cpp reach/test_arm_motion.cpp
  LIBS tableclear_reach)
tableclear_test(test_pipeline
  SOURCES pipeline/test_loop.cpp pipeline/test_decision.cpp pipeline/test_run_sim.cpp pipeline/test_reactive.cpp
    pipeline/test_run_arm.cpp pipeline/test_singulation.cpp pipeline/test_push_prediction.cpp
    pipeline/test_step_deadline.cpp
  LIBS tableclear_experiment tableclear_pipeline)
# The loop core with the caller's own backends: links tableclear_loop only (issue 31, item 2).
tableclear_test(test_loop_core
  SOURCES pipeline/test_loop_core.cpp
  LIBS tableclear_loop)
# Injected faults (issue 20): their own executable, so that it builds and runs apart.
tableclear_test(test_faults
  SOURCES pipeline/test_faults.cpp
  LIBS tableclear_experiment tableclear_pipeline)
# The soak (issue 20, tests/soak/soak.cpp): consecutive runs in one process with faults, the
# resident memory sampled. ctest runs a short one; the full one is
# `build/tests/tableclear_soak --runs 500 --every 50` (docs/loop.md#faults).
add_executable(tableclear_soak soak/soak.cpp)
target_link_libraries(tableclear_soak PRIVATE tableclear_experiment tableclear_pipeline tableclear_warnings)
add_test(NAME soak_short COMMAND tableclear_soak --runs 30 --every 10 --seed 1)
set_tests_properties(soak_short PROPERTIES TIMEOUT 900 LABELS slow)
tableclear_test(test_perception
  SOURCES perception/test_perception.cpp perception/test_perceive_cli.cpp
  LIBS tableclear_perception_evaluation tableclear_perception tableclear_geometry tableclear_core
    nlohmann_json::nlohmann_json)
add_dependencies(test_perception tableclear)
tableclear_test(test_evaluation
  SOURCES perception/test_evaluation.cpp
  LIBS tableclear_perception_evaluation tableclear_perception tableclear_core
    nlohmann_json::nlohmann_json)
add_dependencies(test_evaluation tableclear)
tableclear_test(test_sim
  SOURCES sim/test_world.cpp sim/test_arm.cpp sim/test_designed_rest.cpp
  LIBS tableclear_sim tableclear_kinematics tableclear_geometry tableclear_core)
tableclear_test(test_report
  SOURCES report/test_report.cpp report/test_render_cli.cpp report/test_experiment_report.cpp
  LIBS tableclear_report nlohmann_json::nlohmann_json)
add_dependencies(test_report tableclear)
tableclear_test(test_stereo
  SOURCES stereo/test_stereo.cpp stereo/test_stereo_cli.cpp
  LIBS tableclear_pipeline tableclear_stereo tableclear_perception tableclear_sim tableclear_core
    nlohmann_json::nlohmann_json)
add_dependencies(test_stereo tableclear)
# `stereo compare` scores as perception-bench does (scorePerception on the same frame).
tableclear_test(test_stereo_compare
  SOURCES stereo/test_stereo_compare.cpp
  LIBS tableclear_pipeline tableclear_perception_evaluation tableclear_perception tableclear_sim
    tableclear_core)
add_dependencies(test_stereo_compare tableclear)
tableclear_test(test_calibration
  SOURCES calibration/test_hand_eye.cpp calibration/test_calibrate_cli.cpp
          calibration/test_tool_poses.cpp
  LIBS tableclear_calibration_sim tableclear_calibration tableclear_sim tableclear_core
    nlohmann_json::nlohmann_json)
add_dependencies(test_calibration tableclear)

# Golden traces: the main job's runs on fixed seeds (default scene, four thesis scenes, a
# generated 10-object scene) must give the stored traces byte for byte, timings aside
# (scripts/check_golden.sh; re-recorded with --update only by a change meant to alter behaviour).
add_test(NAME golden_traces COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_golden.sh ${PROJECT_BINARY_DIR})
set_tests_properties(golden_traces PROPERTIES TIMEOUT 1800 LABELS golden)

# Issues 15 and 31: no function longer than 100 lines in the project's C++ — src/, include/,
# apps/, python/src/, bench/, examples/, fuzz/, headers included (the checker's defaults;
# scripts/check_function_length.py names the offender); long functions are where the next
# change goes wrong. function_length_checker: the checker itself (a 101-line function fails, a
# 100-line one passes, header inline functions count, the defaults cover every folder).
add_test(NAME function_length COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py)
set_tests_properties(function_length PROPERTIES LABELS fast)
add_test(NAME function_length_checker
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/scripts/test_function_length.py)
set_tests_properties(function_length_checker PROPERTIES LABELS fast)

# Issue 19: scripts/slurm_bench.sh on a single-node Slurm the test starts here (munged,
# slurmctld, slurmd in a temporary folder, ports of their own): 2 shards and their merge equal an
# unsharded bench, wall times aside. Skipped (77) where the daemons cannot start (not root, no
# Slurm or MUNGE). About 15 s.
add_test(NAME slurm_bench
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/apps/test_slurm_bench.sh $<TARGET_FILE:tableclear> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_bench PROPERTIES TIMEOUT 900 LABELS slurm SKIP_RETURN_CODE 77)

# Issue 31: the repository stands alone — no file points into a shared folder outside it
# (scripts/check_standalone.sh names the file and line); and the check itself can fail.
add_test(NAME standalone COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_standalone.sh)
add_test(NAME standalone_check_fails_when_it_should
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_check_standalone.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(standalone standalone_check_fails_when_it_should PROPERTIES LABELS fast)

# Issue 31: SIGINT stops `run` and `bench` mid-work with exit 21, their files marked interrupted
# (tests/apps/test_interrupt.sh; the time from the signal to the exit is printed, not asserted).
add_test(NAME interrupt_run_and_bench
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/apps/test_interrupt.sh $<TARGET_FILE:tableclear>)
set_tests_properties(interrupt_run_and_bench PROPERTIES LABELS slow TIMEOUT 600)
