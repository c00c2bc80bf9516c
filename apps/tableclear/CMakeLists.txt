# The CLI: a dispatcher and one program per group of commands, each linked with only the
# modules its commands need (commands.hpp; docs/cli.md, "Start-up"):
#   tableclear           state, plan, reach, scene; --help, --version  (core, symbolic, geometry,
#                        kinematics, reach: no PCL, VTK, MuJoCo, OSMesa or OpenCV)
#   tableclear-perceive  perceive, perception-bench                   (+ perception: PCL)
#   tableclear-render    render                                       (+ report: OpenCV)
#   tableclear-sim       run, bench, stereo, calibrate                (everything)
# --as-needed keeps each program's DT_NEEDED list to the shared libraries it really calls.

# What every program shares: the CLI's main (option parsing, exit codes) and scene → state.
set(TABLECLEAR_CLI_COMMON cli_main.cpp scene_state.cpp camera_pose_file.cpp interrupt.cpp)
add_library(tableclear_cli_common STATIC ${TABLECLEAR_CLI_COMMON})
target_link_libraries(tableclear_cli_common
  PUBLIC tableclear_geometry tableclear_kinematics tableclear_symbolic tableclear_core CLI11::CLI11
         nlohmann_json::nlohmann_json fmt::fmt
         tableclear_internal
  PRIVATE tableclear_warnings)

function(tableclear_cli_program name)
  cmake_parse_arguments(P "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${P_SOURCES})
  target_link_libraries(${name} PRIVATE ${P_LIBS} tableclear_cli_common tableclear_warnings)
  target_link_options(${name} PRIVATE LINKER:--as-needed)
endfunction()

tableclear_cli_program(tableclear
  SOURCES main.cpp state_command.cpp plan_command.cpp reach_command.cpp scene_command.cpp
  LIBS tableclear_reach)
tableclear_cli_program(tableclear-perceive
  SOURCES perceive_main.cpp perceive_command.cpp perception_bench_command.cpp
  LIBS tableclear_perception_evaluation tableclear_perception)
tableclear_cli_program(tableclear-render
  SOURCES render_main.cpp render_command.cpp
  LIBS tableclear_report)
tableclear_cli_program(tableclear-sim
  SOURCES sim_main.cpp run_command.cpp run_environment.cpp bench_command.cpp bench_merge.cpp
          stereo_command.cpp calibrate_command.cpp path_list.cpp
  LIBS tableclear_report tableclear_experiment tableclear_pipeline tableclear_calibration_sim tableclear_calibration
       tableclear_stereo tableclear_perception_evaluation tableclear_perception)
# Building the dispatcher builds every program: `tableclear run` needs tableclear-sim beside it.
add_dependencies(tableclear tableclear-perceive tableclear-render tableclear-sim)

include(GNUInstallDirs)
install(TARGETS tableclear RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS tableclear-perceive tableclear-render tableclear-sim
        RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/tableclear)
