add_library(tableclear_symbolic state.cpp pddl_lexer.cpp pddl_problem_reader.cpp pddl_domain_reader.cpp
  pddl_writer.cpp planner.cpp backtracking.cpp fast_downward.cpp plan_json.cpp)
add_library(tableclear::symbolic ALIAS tableclear_symbolic)
target_include_directories(tableclear_symbolic PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# symbolic sees no geometry: it depends on core only for errors.
target_link_libraries(tableclear_symbolic PUBLIC tableclear_core PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:tableclear_internal> tableclear_warnings)
set_target_properties(tableclear_symbolic PROPERTIES POSITION_INDEPENDENT_CODE ON)
