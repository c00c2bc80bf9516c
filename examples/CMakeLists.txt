# Short programs for a newcomer, each a walk through one part of the library (docs/development.md).
# Built with -DTABLECLEAR_BUILD_EXAMPLES=ON (scripts/build.sh turns it on); they link the same
# tableclear::<module> targets an installed package offers (tests/package/ shows that side).
# TABLECLEAR_DATA_DIR lets 01 find the sample clouds of data/captures without an argument.
foreach(example 01_perceive_cloud 02_state_and_plan 03_run_loop)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE tableclear_warnings)
  target_compile_definitions(${example} PRIVATE TABLECLEAR_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
target_link_libraries(01_perceive_cloud PRIVATE tableclear::perception)
target_link_libraries(02_state_and_plan PRIVATE tableclear::geometry tableclear::symbolic)
target_link_libraries(03_run_loop PRIVATE tableclear::pipeline)
