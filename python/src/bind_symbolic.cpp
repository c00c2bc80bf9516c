// State generation, planning and reachability for Python: state() -> State
// (tableclear-state/1), plan(state) -> Plan (tableclear-plan/1), reach(state, action) ->
// Reachability.

#include <chrono>
#include <memory>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "convert.hpp"
#include "symbolic_types.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/perfect_perception.hpp"
#include "tableclear/geometry/state_json.hpp"
#include "tableclear/geometry/waypoints.hpp"
#include "tableclear/kinematics/ik.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/reach/reachability.hpp"
#include "tableclear/symbolic/plan_json.hpp"
#include "tableclear/symbolic/planner.hpp"

namespace tableclear::python {

const char* actionKindName(symbolic::Action::Kind kind) {
  switch (kind) {
    case symbolic::Action::Kind::kGrasp:
      return "grasp";
    case symbolic::Action::Kind::kPush:
      return "push";
    case symbolic::Action::Kind::kSingulate:
      return "singulate";
  }
  return "?";
}

NamedAction namedAction(const symbolic::Action& action, const symbolic::State& state) {
  NamedAction a;
  a.action = action;
  a.object = state.objects.at(static_cast<std::size_t>(action.object)).name;
  a.text = symbolic::toString(action, state);
  return a;
}

namespace {

using symbolic::Action;

Action actionIn(const PyState& s, const py::handle& handle) {
  if (py::isinstance<NamedAction>(handle)) {
    const NamedAction& a = handle.cast<const NamedAction&>();
    const auto& objects = s.result.state.objects;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].name == a.object) {
        Action out = a.action;
        out.object = static_cast<int>(i);
        return out;
      }
    }
    throw InputError(ExitCode::kUsage,
                     "action " + a.text + ": no object '" + a.object + "' in the state");
  }
  throw InputError(ExitCode::kUsage,
                   "expected a tableclear.Action (from a Plan, or "
                   "tableclear.Action.grasp/push/singulate)");
}

PyState stateFromModels(std::vector<ObjectModel> models, TablePlane table,
                        const geometry::StateOptions& options, std::string name,
                        std::vector<std::string> unseen, double models_ms) {
  PyState s;
  s.name = std::move(name);
  s.models = std::move(models);
  s.table = std::move(table);
  s.unseen = std::move(unseen);
  s.models_ms = models_ms;
  s.options = options;
  py::gil_scoped_release release;
  s.result = geometry::generateState(s.models, s.table, options);
  return s;
}

void bindStateOptions(py::module_& m) {
  using O = geometry::StateOptions;
  py::class_<O> o(m, "StateOptions",
                  "State generation's options (geometry/state_generator.hpp): gripper, grasp "
                  "clearance, push step and limits, the cost rule.");
  o.def(py::init<>()).def("validate", &O::validate);
#define TC_FIELD(name) o.def_readwrite(#name, &O::name)
  TC_FIELD(grasp_depth_m);
  TC_FIELD(support_clearance_m);
  TC_FIELD(grasp_clearance_m);
  TC_FIELD(width_tolerance_m);
  TC_FIELD(push_step_m);
  TC_FIELD(push_max_length_m);
  TC_FIELD(pushing_offset_m);
  TC_FIELD(push_table_clearance_m);
  TC_FIELD(push_cost_gain);
  TC_FIELD(push_cost_safe_distance_m);
  TC_FIELD(table_margin_m);
  TC_FIELD(workspace_radius_m);
  TC_FIELD(workspace_min_radius_m);
  TC_FIELD(path_blocks_push);
  TC_FIELD(gripper_path_blocks_push);
  TC_FIELD(turned_grasps);
  TC_FIELD(grasp_yaw_step_deg);
  TC_FIELD(grasp_raise_step_m);
  TC_FIELD(grasp_yaw_width_margin_m);
  TC_FIELD(lift_neighbour_m);
  TC_FIELD(low_pushes);
  TC_FIELD(push_tilt_deg);
  TC_FIELD(push_palm_clearance_m);
  TC_FIELD(singulation);
#undef TC_FIELD
  o.def_property(
      "gripper_opening_m", [](const O& x) { return x.gripper.opening_m; },
      [](O& x, double v) { x.gripper.opening_m = v; });
  o.def_property(
      "gripper_closing_m", [](const O& x) { return x.gripper.closing_m; },
      [](O& x, double v) { x.gripper.closing_m = v; });
}

void bindState(py::module_& m) {
  py::class_<PyState, std::shared_ptr<PyState>>(
      m, "State",
      "A generated symbolic state: objects, facts (on, block_grasp, block_push), push lengths and "
      "costs, with the models it came from. `document` (tableclear-state/1 as a dict) has every "
      "field; to_json() is `tableclear state --json`'s text.")
      .def_property_readonly("name", [](const PyState& s) { return s.name; })
      .def_property_readonly("object_names",
                             [](const PyState& s) {
                               std::vector<std::string> names;
                               for (const auto& o : s.result.state.objects) names.push_back(o.name);
                               return names;
                             })
      .def_property_readonly("models", [](const PyState& s) { return s.models; })
      .def_property_readonly("table", [](const PyState& s) { return s.table; })
      .def_property_readonly("unseen", [](const PyState& s) { return s.unseen; })
      .def_property_readonly(
          "on",
          [](const PyState& s) {
            std::vector<std::pair<std::string, std::string>> out;
            const auto& st = s.result.state;
            for (const auto& f : st.on)
              out.emplace_back(st.objects[static_cast<std::size_t>(f.top)].name,
                               st.objects[static_cast<std::size_t>(f.bottom)].name);
            return out;
          },
          "on(top, bottom) facts as (top, bottom) names")
      .def_property_readonly(
          "block_grasp",
          [](const PyState& s) {
            std::vector<std::pair<std::string, std::string>> out;
            const auto& st = s.result.state;
            for (const auto& f : st.block_grasp)
              out.emplace_back(st.objects[static_cast<std::size_t>(f.blocker)].name,
                               st.objects[static_cast<std::size_t>(f.blocked)].name);
            return out;
          },
          "block_grasp(blocker, blocked) facts")
      .def_property_readonly(
          "block_push",
          [](const PyState& s) {
            std::vector<std::tuple<std::string, std::string, std::string>> out;
            const auto& st = s.result.state;
            for (const auto& f : st.block_push)
              out.emplace_back(st.objects[static_cast<std::size_t>(f.blocker)].name,
                               st.objects[static_cast<std::size_t>(f.pushed)].name,
                               symbolic::directionName(f.dir));
            return out;
          },
          "block_push(blocker, pushed, dir) facts")
      .def("to_json", [](const PyState& s) {
        return geometry::stateToJson(
            geometry::stateDocument(s.name, s.models, s.result, s.unseen, s.models_ms));
      });

  m.def(
      "_state_from_scene",
      [](const Scene& scene, const std::optional<geometry::StateOptions>& options,
         const std::optional<std::string>& name) {
        const auto t0 = std::chrono::steady_clock::now();
        PerfectPerceptionResult seen = perceiveGroundTruth(scene);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        auto s = std::make_shared<PyState>(
            stateFromModels(std::move(seen.models), std::move(seen.table),
                            options ? *options : geometry::StateOptions{},
                            name ? *name : scene.name, std::move(seen.unseen), ms));
        s->scene = scene;
        return s;
      },
      py::arg("scene"), py::arg("options") = py::none(), py::arg("name") = py::none());
  m.def(
      "_state_from_objects",
      [](const std::vector<ObjectModel>& objects, const TablePlane& table,
         const std::optional<geometry::StateOptions>& options, const std::string& name) {
        return std::make_shared<PyState>(stateFromModels(
            objects, table, options ? *options : geometry::StateOptions{}, name, {}, 0.0));
      },
      py::arg("objects"), py::arg("table"), py::arg("options") = py::none(),
      py::arg("name") = "objects");
}

void bindActions(py::module_& m) {
  py::class_<NamedAction>(m, "Action",
                          "A planner action: grasp(o), push(o, dir) or singulate(o), by object "
                          "name.")
      .def_property_readonly("kind",
                             [](const NamedAction& a) { return actionKindName(a.action.kind); })
      .def_readonly("object", &NamedAction::object)
      .def_property_readonly("direction",
                             [](const NamedAction& a) -> py::object {
                               if (a.action.kind != symbolic::Action::Kind::kPush)
                                 return py::none();
                               return py::str(symbolic::directionName(a.action.dir));
                             })
      .def_readonly("text", &NamedAction::text)
      .def_static("grasp",
                  [](const std::string& o) {
                    return NamedAction{Action::grasp(0), o, "(grasp " + o + ")"};
                  })
      .def_static("push",
                  [](const std::string& o, const std::string& dir) {
                    const int d = symbolic::directionFromName(dir);
                    if (d < 0)
                      throw InputError(ExitCode::kUsage,
                                       "push: direction '" + dir + "' is not dir1 … dir4");
                    return NamedAction{Action::push(0, d), o, "(push " + o + " " + dir + ")"};
                  })
      .def_static("singulate",
                  [](const std::string& o) {
                    return NamedAction{Action::singulate(0), o, "(singulate " + o + ")"};
                  })
      .def("__eq__",
           [](const NamedAction& a, const NamedAction& b) {
             return a.object == b.object && a.action.kind == b.action.kind &&
                    (a.action.kind != Action::Kind::kPush || a.action.dir == b.action.dir);
           })
      .def("__str__", [](const NamedAction& a) { return a.text; })
      .def("__repr__", [](const NamedAction& a) { return "<tableclear.Action " + a.text + ">"; });
}

void bindPlan(py::module_& m) {
  using O = symbolic::PlannerOptions;
  py::class_<O>(m, "PlannerOptions", "The optimal planner's options (symbolic/planner.hpp).")
      .def(py::init<>())
      .def_property(
          "heuristic",
          [](const O& o) { return o.heuristic == O::Heuristic::kCycles ? "cycles" : "blind"; },
          [](O& o, const std::string& h) {
            if (h == "cycles")
              o.heuristic = O::Heuristic::kCycles;
            else if (h == "blind")
              o.heuristic = O::Heuristic::kBlind;
            else
              throw InputError(ExitCode::kUsage, "heuristic: expected 'cycles' or 'blind'");
          })
      .def_property(
          "deadline_s", [](const O& o) { return o.deadline.count() / 1000.0; },
          [](O& o, double s) {
            if (!(s > 0.0) || s > 1e7)
              throw InputError(ExitCode::kUsage,
                               "deadline_s: expected a positive number of seconds");
            o.deadline = std::chrono::milliseconds(static_cast<long long>(s * 1000.0));
          })
      .def_readwrite("max_expansions", &O::max_expansions)
      .def("validate", &O::validate);

  py::class_<PyPlan>(m, "Plan",
                     "The planner's answer: status ('solved', 'unsolvable', 'timeout'), cost, "
                     "the actions; to_json() is `tableclear plan --json`'s text.")
      .def_property_readonly(
          "status", [](const PyPlan& p) { return symbolic::planStatusName(p.result.status); })
      .def_property_readonly(
          "solved",
          [](const PyPlan& p) { return p.result.status == symbolic::PlanStatus::kSolved; })
      .def_property_readonly("cost", [](const PyPlan& p) { return p.result.cost; })
      .def_property_readonly("message", [](const PyPlan& p) { return p.result.message; })
      .def_property_readonly("expanded", [](const PyPlan& p) { return p.result.expanded; })
      .def_property_readonly("time_ms", [](const PyPlan& p) { return p.result.time_ms; })
      .def_property_readonly("actions",
                             [](const PyPlan& p) {
                               std::vector<NamedAction> out;
                               for (const auto& a : p.result.plan)
                                 out.push_back(namedAction(a, p.state->result.state));
                               return out;
                             })
      .def_property_readonly(
          "plan",
          [](const PyPlan& p) {
            std::vector<std::string> out;
            for (const auto& a : p.result.plan)
              out.push_back(symbolic::toString(a, p.state->result.state));
            return out;
          },
          "the actions as text: '(grasp o1)', '(push o2 dir3)' …")
      .def("to_json", [](const PyPlan& p) {
        return symbolic::planToJson(symbolic::planDocument(p.result, "tableclear"),
                                    p.state->result.state);
      });

  m.def(
      "plan",
      [](const std::shared_ptr<PyState>& state, const std::optional<O>& options) {
        PyPlan p;
        p.state = state;
        const O o = options ? *options : O{};
        py::gil_scoped_release release;
        p.result = symbolic::plan(state->result.state, o);
        return p;
      },
      py::arg("state"), py::arg("options") = py::none(),
      "The cheapest plan that clears the state (exactly optimal A*). The GIL is released.");
}

void bindReach(py::module_& m) {
  py::class_<pipeline::ActionReach>(
      m, "Reachability",
      "Whether the arm reaches every waypoint of an action (IK within "
      "the joint limits, each seeded from the previous one).")
      .def_readonly("reachable", &pipeline::ActionReach::reachable)
      .def_readonly("flipped", &pipeline::ActionReach::flipped)
      .def_readonly("failed_waypoint", &pipeline::ActionReach::failed_waypoint)
      .def_readonly("why", &pipeline::ActionReach::why)
      .def_readonly("time_ms", &pipeline::ActionReach::time_ms)
      .def_property_readonly("joints", [](const pipeline::ActionReach& r) {
        std::vector<py::array_t<double>> out;
        for (const auto& q : r.joints) out.push_back(vectorToArray(q));
        return out;
      });

  m.def(
      "waypoints",
      [](const std::shared_ptr<PyState>& state, const py::handle& action) {
        const auto wps =
            geometry::actionWaypoints(state->result, actionIn(*state, action), state->table);
        std::vector<std::pair<std::string, py::array_t<double>>> out;
        for (const auto& w : wps) out.emplace_back(w.name, poseToArray(w.pose));
        return out;
      },
      py::arg("state"), py::arg("action"),
      "The action's gripper waypoints (name, 4 x 4 pose in the scene frame): grasp: approach, "
      "grasp, post-grasp; push: pre-push, pushing, midway, final, post-push, then the grasp's.");

  m.def(
      "reach",
      [](const std::shared_ptr<PyState>& state, const py::handle& action,
         std::shared_ptr<kinematics::RobotModel> robot) {
        if (!robot)
          robot = std::make_shared<kinematics::RobotModel>(
              pipeline::sceneRobot(state->scene ? *state->scene : Scene{}));
        const auto wps =
            geometry::actionWaypoints(state->result, actionIn(*state, action), state->table);
        py::gil_scoped_release release;
        kinematics::IkWorkspace workspace(*robot);
        return reach::reachWaypoints(*robot, workspace, wps, robot->home(), reach::ReachOptions{});
      },
      py::arg("state"), py::arg("action"), py::arg("robot") = nullptr,
      "Whether `robot` (default: the WAM, mounted as the state's scene says) reaches every "
      "waypoint of `action` from its home configuration (`tableclear reach`).");
}

}  // namespace

void bindSymbolic(py::module_& m) {
  bindStateOptions(m);
  bindState(m);
  bindActions(m);
  bindPlan(m);
  bindReach(m);
}

}  // namespace tableclear::python
