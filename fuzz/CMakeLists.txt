# The readers' fuzz harnesses (docs/development.md, "Fuzzing"): fuzz_NAME.cpp defines
# LLVMFuzzerTestOneInput for one reader. They are built two ways:
#   - TABLECLEAR_BUILD_FUZZERS=ON (Clang, build-fuzz/, scripts/fuzz.sh): libFuzzer programs
#     fuzz_NAME, with ASan+UBSan (the libraries get fuzzer-no-link instrumentation from
#     cmake/Sanitizers.cmake);
#   - otherwise (the ordinary build, any compiler): replay programs fuzz_replay_NAME, the same
#     harness with replay_main.cpp, which ctest runs on regressions/NAME/ and corpus/NAME/, so
#     every reproducer is a regression test in every build.
# A harness's LIBS decide its ctest label: `fast` (also built by scripts/sanitize.sh) unless it
# links perception, sim, pipeline, report, stereo (OpenCV) or the CLI library.
set(TABLECLEAR_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

function(tableclear_fuzz_harness name)
  cmake_parse_arguments(H "" "" "LIBS;INCLUDES" ${ARGN})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  set(inputs ${TABLECLEAR_FUZZ_DIR}/regressions/${name} ${TABLECLEAR_FUZZ_DIR}/corpus/${name})
  if(TABLECLEAR_BUILD_FUZZERS)
    set(target fuzz_${name})
    add_executable(${target} ${src})
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(tableclear_fuzzers ${target})
    set(command ${target} -runs=0 ${inputs})
  else()
    set(target fuzz_replay_${name})
    add_executable(${target} ${src} replay_main.cpp)
    set(command ${target} ${inputs})
  endif()
  target_link_libraries(${target} PRIVATE ${H_LIBS} tableclear_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${H_INCLUDES})
  if(TABLECLEAR_BUILD_TESTS)
    set(label fast)
    foreach(lib IN LISTS H_LIBS)
      if(lib MATCHES "tableclear_(perception|sim|pipeline|report|stereo|calibration|cli_common)")
        set(label slow)
      endif()
    endforeach()
    add_test(NAME fuzz_replay_${name} COMMAND ${command})
    # Leaks of third-party parsers that are not ours to fix (fuzz/lsan.supp) do not fail the
    # replay under ASan (scripts/sanitize.sh).
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS ${label} TIMEOUT 300
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${TABLECLEAR_FUZZ_DIR}/lsan.supp")
    if(label STREQUAL "fast" AND TARGET tableclear_fast_tests)
      add_dependencies(tableclear_fast_tests ${target})
    endif()
  endif()
endfunction()

if(TABLECLEAR_BUILD_FUZZERS)
  add_custom_target(tableclear_fuzzers)
endif()
tableclear_fuzz_harness(scene LIBS tableclear_core)
tableclear_fuzz_harness(objects LIBS tableclear_core)
tableclear_fuzz_harness(state LIBS tableclear_geometry tableclear_symbolic)
tableclear_fuzz_harness(plan LIBS tableclear_geometry tableclear_symbolic)
tableclear_fuzz_harness(pddl LIBS tableclear_symbolic)
tableclear_fuzz_harness(pcd LIBS tableclear_perception tableclear_core)
tableclear_fuzz_harness(ply LIBS tableclear_perception tableclear_core)
tableclear_fuzz_harness(urdf LIBS tableclear_kinematics tableclear_core)
tableclear_fuzz_harness(calibration LIBS tableclear_stereo tableclear_core)
tableclear_fuzz_harness(tool_poses LIBS tableclear_calibration tableclear_core)
# The camera pose file's reader lives with the CLI (apps/tableclear/camera_pose_file.cpp).
tableclear_fuzz_harness(camera_pose LIBS tableclear_cli_common
  INCLUDES ${PROJECT_SOURCE_DIR}/apps/tableclear)
