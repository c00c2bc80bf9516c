#pragma once
// The Python API's state, plan and action objects (bind_symbolic.cpp), shared with the loop's
// bindings (bind_loop.cpp).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tableclear/core/object_model.hpp"
#include "tableclear/core/scene.hpp"
#include "tableclear/geometry/state_generator.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::python {

/// A generated state with the models and table it came from (what its document and reach()
/// need), and the scene when it came from one (where the arm is mounted).
struct PyState {
  std::string name;
  std::vector<ObjectModel> models;
  TablePlane table;
  std::vector<std::string> unseen;
  double models_ms = 0.0;
  geometry::StateOptions options;
  geometry::StateResult result;
  std::optional<Scene> scene;
};

struct PyPlan {
  std::shared_ptr<PyState> state;  ///< names the plan's objects
  symbolic::PlanResult result;
};

/// An action by object name: states and perceptions number objects by themselves, names are
/// what a user (and the other documents) speak. `action.object` is meaningful only in the state
/// it was made for.
struct NamedAction {
  symbolic::Action action;
  std::string object;
  std::string text;  ///< "(grasp o1)", "(push o2 dir3)", …
};

const char* actionKindName(symbolic::Action::Kind kind);
NamedAction namedAction(const symbolic::Action& action, const symbolic::State& state);

}  // namespace tableclear::python
