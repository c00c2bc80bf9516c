// The closed loop for Python: its options, the simulated environments, and an environment
// written in Python (observe() and execute(action, target)) — how a user drives a real arm.

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "convert.hpp"
#include "symbolic_types.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/core/termination.hpp"
#include "tableclear/pipeline/experiment.hpp"
#include "tableclear/pipeline/loop.hpp"
#include "tableclear/pipeline/standard_backends.hpp"
#include "tableclear/pipeline/trace.hpp"
#include "tableclear/reach/arm_motion.hpp"

namespace tableclear::python {
namespace {

using pipeline::Environment;
using pipeline::ExecutionReport;

/// What a Python environment's execute() gets as `action`: the action and how to do it.
struct ActionCommand {
  NamedAction action;
  std::vector<geometry::Waypoint> waypoints;
  pipeline::ActionReach plan;
};

py::list segmentsOf(const pipeline::ActionReach& plan) {
  py::list out;
  for (const auto& s : plan.segments) {
    py::dict d;
    d["kind"] = pipeline::segmentKindName(s.kind);
    d["from"] = s.from;
    d["to"] = s.to;
    d["planner"] = s.planner;
    const int dof = s.path.empty() ? 0 : static_cast<int>(s.path.front().size());
    py::array_t<double> path({static_cast<py::ssize_t>(s.path.size()), py::ssize_t{dof}});
    auto p = path.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < p.shape(0); ++i)
      for (int j = 0; j < dof; ++j) p(i, j) = s.path[static_cast<std::size_t>(i)][j];
    d["path"] = path;
    out.append(d);
  }
  return out;
}

/// execute()'s answer: an ExecutionReport, a dict of its fields, True/None (done as commanded:
/// a grasp put the target in the bin, a push moved it) or False (the action failed, nothing
/// moved).
ExecutionReport reportFrom(const py::handle& r, const symbolic::Action& action,
                           const ObjectModel& target) {
  ExecutionReport out;
  if (py::isinstance<ExecutionReport>(r)) return r.cast<ExecutionReport>();
  if (r.is_none() || (py::isinstance<py::bool_>(r) && r.cast<bool>())) {
    if (action.kind == symbolic::Action::Kind::kGrasp) {
      out.grasp_succeeded = true;
      out.removed = {target.name};
    }
    out.moved = {target.name};
    return out;
  }
  if (py::isinstance<py::bool_>(r)) {
    out.completed = false;
    return out;
  }
  if (py::isinstance<py::dict>(r)) {
    const py::dict d = r.cast<py::dict>();
    for (const auto& [key, value] : d) {
      const std::string k = key.cast<std::string>();
      if (k == "completed")
        out.completed = value.cast<bool>();
      else if (k == "grasp_succeeded")
        out.grasp_succeeded = value.cast<bool>();
      else if (k == "moved")
        out.moved = value.cast<std::vector<std::string>>();
      else if (k == "removed")
        out.removed = value.cast<std::vector<std::string>>();
      else if (k == "fell_off_table")
        out.fell_off_table = value.cast<std::vector<std::string>>();
      else if (k == "message")
        out.message = value.cast<std::string>();
      else if (k == "fault")
        out.fault = value.cast<std::string>();
      else
        throw py::value_error("execute() returned a dict with the unknown key '" + k +
                              "' (expected completed, grasp_succeeded, moved, removed, "
                              "fell_off_table, message, fault)");
    }
    return out;
  }
  throw py::type_error(
      "execute() must return None, a bool, a dict or a tableclear.ExecutionReport");
}

/// An Environment whose methods are a Python object's: observe() -> Frame, execute(action,
/// target) -> report; optional observe_again() -> Frame | None, ground_truth() -> Scene | None,
/// arm_configuration() -> array | None. Each call takes the GIL (the loop runs without it).
class PythonEnvironment : public Environment {
 public:
  explicit PythonEnvironment(py::object env) : env_(std::move(env)) {
    for (const char* required : {"observe", "execute"}) {
      if (!py::hasattr(env_, required))
        throw py::type_error(std::string("the environment has no ") + required +
                             "() method (it needs observe() and execute(action, target))");
    }
  }
  ~PythonEnvironment() override {
    py::gil_scoped_acquire gil;
    env_ = py::object();
  }

  DepthFrame observe() override {
    py::gil_scoped_acquire gil;
    py::object f = env_.attr("observe")();
    if (!py::isinstance<DepthFrame>(f))
      throw py::type_error("observe() must return a tableclear.Frame");
    return f.cast<DepthFrame>();
  }
  std::optional<DepthFrame> observeAgain() override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(env_, "observe_again")) return std::nullopt;
    py::object f = env_.attr("observe_again")();
    if (f.is_none()) return std::nullopt;
    return f.cast<DepthFrame>();
  }
  std::optional<Scene> groundTruth() const override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(env_, "ground_truth")) return std::nullopt;
    py::object s = env_.attr("ground_truth")();
    if (s.is_none()) return std::nullopt;
    return s.cast<Scene>();
  }
  ExecutionReport execute(const symbolic::Action& action, const ObjectModel& target,
                          const std::vector<geometry::Waypoint>& waypoints,
                          const pipeline::ActionReach& plan) override {
    py::gil_scoped_acquire gil;
    ActionCommand command;
    command.action.action = action;
    command.action.object = target.name;
    command.action.text = actionText(action, target.name);
    command.waypoints = waypoints;
    command.plan = plan;
    py::object r = env_.attr("execute")(command, target);
    return reportFrom(r, action, target);
  }
  std::optional<Eigen::VectorXd> armConfiguration() const override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(env_, "arm_configuration")) return std::nullopt;
    py::object q = env_.attr("arm_configuration")();
    if (q.is_none()) return std::nullopt;
    return q.cast<Eigen::VectorXd>();
  }

 private:
  static std::string actionText(const symbolic::Action& a, const std::string& name) {
    if (a.kind == symbolic::Action::Kind::kPush)
      return "(push " + name + " " + symbolic::directionName(a.dir) + ")";
    return std::string("(") + actionKindName(a.kind) + " " + name + ")";
  }
  py::object env_;
};

/// A simulated environment (pipeline::makeEnvironment), with the scene it was made from.
struct SimulatedEnvironment {
  std::shared_ptr<Environment> env;
  Scene scene;
  pipeline::ArmKind arm = pipeline::ArmKind::kWam;
  pipeline::PhysicsKind physics = pipeline::PhysicsKind::kMujoco;
  std::uint32_t seed = 1;
};

/// Ctrl-C while the loop runs without the GIL: a termination condition that, on the thread that
/// called into the loop and at most every 50 ms, takes the GIL and lets Python run its signal
/// handlers (PyErr_CheckSignals). When one raised — KeyboardInterrupt by default — the error is
/// kept and the loop told to stop; rethrow() raises it once the step has returned. Other threads
/// (the rollouts' workers) only read the flag.
class PythonSignals {
 public:
  PythonSignals() : owner_(std::this_thread::get_id()) {}
  PythonSignals(const PythonSignals&) = delete;
  PythonSignals& operator=(const PythonSignals&) = delete;
  ~PythonSignals() {
    if (type_ == nullptr) return;
    py::gil_scoped_acquire gil;
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }

  /// True once a signal handler raised.
  bool operator()() {
    if (raised_.load(std::memory_order_relaxed)) return true;
    if (std::this_thread::get_id() != owner_) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_check_ < std::chrono::milliseconds(50)) return false;
    last_check_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    PyErr_Fetch(&type_, &value_, &traceback_);  // kept, not left set while C++ runs
    raised_ = true;
    return true;
  }
  Termination termination() {
    return Termination::when([this] { return (*this)(); });
  }
  /// With the GIL held: raises what a signal handler raised, if one did.
  void rethrow() {
    if (type_ == nullptr) return;
    PyErr_Restore(type_, value_, traceback_);
    type_ = value_ = traceback_ = nullptr;
    throw py::error_already_set();
  }

 private:
  std::thread::id owner_;
  std::chrono::steady_clock::time_point last_check_{};
  std::atomic<bool> raised_{false};
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

struct PyLoop {
  py::object python_object;          ///< the user's environment, kept alive
  std::shared_ptr<Environment> env;  ///< the adapter, or the simulated one
  std::shared_ptr<kinematics::RobotModel> robot;
  std::unique_ptr<pipeline::StandardLoop> loop;
  std::vector<std::string> trace;  ///< one tableclear trace line per iteration
  std::string scene_name;
  int objects_total = 0;
  std::string arm = "floating";
};

py::dict stepDict(const pipeline::Loop::Step& step) {
  py::dict d;
  d["stop"] = step.stop ? py::object(py::str(pipeline::stopReasonName(*step.stop))) : py::none();
  d["record"] = step.record
                    ? py::module_::import("json").attr("loads")(pipeline::traceLine(*step.record))
                    : py::none();
  return d;
}

void bindLoopOptions(py::module_& m) {
  using O = pipeline::StandardLoopOptions;
  py::class_<O> o(m, "LoopOptions",
                  "The loop's options (pipeline/loop_options.hpp). for_scene() assembles what "
                  "`tableclear run` uses for a scene.");
  o.def(py::init<>()).def("validate", &O::validate);
  o.def_static(
      "for_scene",
      [](const Scene& scene, const std::string& strategy, std::uint32_t seed,
         const std::string& arm, bool prediction, int rollouts, int max_iterations) {
        pipeline::RunSettings s;
        s.strategy = pipeline::strategyFromName(strategy);
        s.seed = seed;
        s.arm = pipeline::armFromName(arm);
        s.prediction = prediction;
        s.rollouts = rollouts;
        s.max_iterations = max_iterations;
        O out = pipeline::loopOptionsFor(s, scene);
        out.validate();
        return out;
      },
      py::arg("scene"), py::kw_only(), py::arg("strategy") = "planner", py::arg("seed") = 1,
      py::arg("arm") = "wam", py::arg("prediction") = true,
      py::arg("rollouts") = pipeline::PredictionOptions{}.rollouts,
      py::arg("max_iterations") = pipeline::kDefaultMaxIterations);
  o.def_property(
      "strategy", [](const O& x) { return pipeline::strategyName(x.strategy); },
      [](O& x, const std::string& s) { x.strategy = pipeline::strategyFromName(s); },
      "'planner', 'grasp-only' or 'reactive'");
  o.def_property(
      "perception_source",
      [](const O& x) { return pipeline::perceptionSourceName(x.perception_source); },
      [](O& x, const std::string& s) {
        x.perception_source = pipeline::perceptionSourceFromName(s);
      },
      "'point-cloud' (segment the observed frame) or 'ground-truth' (the environment's "
      "ground_truth(), modelled from above)");
  o.def_property(
      "prediction", [](const O& x) { return x.lookahead.enabled; },
      [](O& x, bool on) { x.lookahead.enabled = on; }, "the lookahead on predicted pushes");
  o.def_property(
      "rollouts", [](const O& x) { return x.prediction.rollouts; },
      [](O& x, int k) { x.prediction.rollouts = k; });
  o.def_property(
      "grasp_rollouts", [](const O& x) { return x.grasp_rollouts.enabled; },
      [](O& x, bool on) { x.grasp_rollouts.enabled = on; },
      "tight grasps checked by rollouts and taken when every rollout is clean (issue 32)");
  o.def_property(
      "grasp_rollout_min_clearance_m", [](const O& x) { return x.grasp_rollouts.min_clearance_m; },
      [](O& x, double m) { x.grasp_rollouts.min_clearance_m = m; },
      "the open gripper's clearance below which a blocked grasp is not rolled out");
  o.def_property(
      "plan_paths", [](const O& x) { return x.reach.motion.plan_paths; },
      [](O& x, bool on) { x.reach.motion.plan_paths = on; },
      "reachability plans the whole motion (needs the collision scene of for_scene())");
#define TC_FIELD(name) o.def_readwrite(#name, &O::name)
  TC_FIELD(perception);
  TC_FIELD(state);
  TC_FIELD(allow_pushes);
  TC_FIELD(seed);
  TC_FIELD(push_workspace_radius_m);
  TC_FIELD(push_workspace_min_radius_m);
  TC_FIELD(push_view_border_px);
  TC_FIELD(act_on_clipped_objects);
  TC_FIELD(grasp_width_tolerance_m);
  TC_FIELD(turned_grasps);
  TC_FIELD(grasp_yaw_step_deg);
  TC_FIELD(grasp_raise_step_m);
  TC_FIELD(low_pushes);
  TC_FIELD(missed_push_fraction);
  TC_FIELD(max_iterations);
  TC_FIELD(no_progress_limit);
  TC_FIELD(slipped_grasp_limit);
  TC_FIELD(perception_retries);
  TC_FIELD(table_height_m);
  TC_FIELD(stall_pushes);
  TC_FIELD(max_singulations);
  TC_FIELD(look_again);
#undef TC_FIELD
}

void bindEnvironments(py::module_& m) {
  py::class_<ExecutionReport>(m, "ExecutionReport",
                              "What executing one action did (what a Python environment's "
                              "execute() may return). Names are the environment's.")
      .def(py::init([](bool completed, bool grasp_succeeded, std::vector<std::string> moved,
                       std::vector<std::string> removed, std::vector<std::string> fell_off_table,
                       std::string message) {
             ExecutionReport r;
             r.completed = completed;
             r.grasp_succeeded = grasp_succeeded;
             r.moved = std::move(moved);
             r.removed = std::move(removed);
             r.fell_off_table = std::move(fell_off_table);
             r.message = std::move(message);
             return r;
           }),
           py::kw_only(), py::arg("completed") = true, py::arg("grasp_succeeded") = false,
           py::arg("moved") = std::vector<std::string>{},
           py::arg("removed") = std::vector<std::string>{},
           py::arg("fell_off_table") = std::vector<std::string>{}, py::arg("message") = "")
      .def_readwrite("completed", &ExecutionReport::completed)
      .def_readwrite("grasp_succeeded", &ExecutionReport::grasp_succeeded)
      .def_readwrite("moved", &ExecutionReport::moved)
      .def_readwrite("removed", &ExecutionReport::removed)
      .def_readwrite("fell_off_table", &ExecutionReport::fell_off_table)
      .def_readwrite("message", &ExecutionReport::message)
      .def_readwrite("fault", &ExecutionReport::fault,
                     "\"grasp_slip\" when the gripper closed on nothing or lost the object: "
                     "the loop counts the grasp as slipped, not idle");

  py::class_<ActionCommand>(m, "ActionCommand",
                            "The action a Python environment's execute() must carry out, and "
                            "how: the gripper waypoints (scene frame) and, where reachability "
                            "was checked, the arm's joint values at them and the planned motion.")
      .def_property_readonly(
          "kind", [](const ActionCommand& c) { return actionKindName(c.action.action.kind); })
      .def_property_readonly("object", [](const ActionCommand& c) { return c.action.object; })
      .def_property_readonly("direction",
                             [](const ActionCommand& c) -> py::object {
                               if (c.action.action.kind != symbolic::Action::Kind::kPush)
                                 return py::none();
                               return py::str(symbolic::directionName(c.action.action.dir));
                             })
      .def_property_readonly("text", [](const ActionCommand& c) { return c.action.text; })
      .def_property_readonly(
          "waypoints",
          [](const ActionCommand& c) {
            std::vector<std::pair<std::string, py::array_t<double>>> out;
            for (const auto& w : c.waypoints) out.emplace_back(w.name, poseToArray(w.pose));
            return out;
          },
          "[(name, 4 x 4 gripper pose)]: grasp approach, grasp, post-grasp; "
          "push pre-push, pushing, midway, final, post-push")
      .def_property_readonly("joints",
                             [](const ActionCommand& c) {
                               std::vector<py::array_t<double>> out;
                               for (const auto& q : c.plan.joints) out.push_back(vectorToArray(q));
                               return out;
                             })
      .def_property_readonly("flipped", [](const ActionCommand& c) { return c.plan.flipped; })
      .def_property_readonly(
          "segments", [](const ActionCommand& c) { return segmentsOf(c.plan); },
          "the planned motion: [{kind, from, to, planner, path (K x dof)}]")
      .def("__repr__", [](const ActionCommand& c) {
        return "<tableclear.ActionCommand " + c.action.text + ">";
      });

  py::class_<SimulatedEnvironment>(m, "SimEnvironment",
                                   "A simulated table: MuJoCo physics (the WAM or the floating "
                                   "gripper) or kinematic (objects moved by decree), its camera "
                                   "with Kinect-like noise seeded by `seed`.")
      .def(py::init([](const Scene& scene, const std::string& physics, const std::string& arm,
                       std::uint32_t seed, bool noise) {
             SimulatedEnvironment s;
             s.scene = scene;
             s.physics = pipeline::physicsFromName(physics);
             s.arm = pipeline::armFromName(arm);
             s.seed = seed;
             DepthNoiseOptions n;
             n.enabled = noise;
             n.seed = seed;
             std::shared_ptr<const kinematics::RobotModel> robot;
             if (s.arm == pipeline::ArmKind::kWam && s.physics == pipeline::PhysicsKind::kMujoco)
               robot = std::make_shared<const kinematics::RobotModel>(pipeline::sceneRobot(scene));
             py::gil_scoped_release release;
             s.env = pipeline::makeEnvironment(s.physics, scene, n, robot);
             return s;
           }),
           py::arg("scene"), py::kw_only(), py::arg("physics") = "mujoco", py::arg("arm") = "wam",
           py::arg("seed") = 1, py::arg("noise") = true)
      .def("observe",
           [](SimulatedEnvironment& s) {
             py::gil_scoped_release release;
             return s.env->observe();
           })
      .def("ground_truth", [](const SimulatedEnvironment& s) { return s.env->groundTruth(); });
}

std::unique_ptr<PyLoop> makeLoop(const py::object& environment,
                                 std::shared_ptr<kinematics::RobotModel> robot,
                                 const std::optional<pipeline::StandardLoopOptions>& options) {
  auto l = std::make_unique<PyLoop>();
  pipeline::StandardLoopOptions o;
  if (py::isinstance<SimulatedEnvironment>(environment)) {
    const SimulatedEnvironment& s = environment.cast<const SimulatedEnvironment&>();
    l->env = s.env;
    l->scene_name = s.scene.name;
    l->objects_total = static_cast<int>(s.scene.objects.size());
    if (!robot) robot = std::make_shared<kinematics::RobotModel>(pipeline::sceneRobot(s.scene));
    const bool arm =
        s.arm == pipeline::ArmKind::kWam && s.physics == pipeline::PhysicsKind::kMujoco;
    l->arm = arm ? "wam7" : "floating";
    if (!options) {
      pipeline::RunSettings settings;
      settings.seed = s.seed;
      // As `tableclear run`: the arm's motion is checked even where the kinematic world moves
      // objects by decree; that world has nothing for physics to predict.
      settings.arm = s.arm;
      settings.prediction = s.physics == pipeline::PhysicsKind::kMujoco;
      o = pipeline::loopOptionsFor(settings, s.scene);
    }
  } else {
    l->env = std::make_shared<PythonEnvironment>(environment);
    if (!robot) robot = std::make_shared<kinematics::RobotModel>(pipeline::sceneRobot(Scene{}));
    l->arm = robot->source();
  }
  if (options) o = *options;
  l->python_object = environment;
  l->robot = std::move(robot);
  PyLoop* raw = l.get();
  o.on_iteration = [raw](const pipeline::IterationRecord& r) {
    raw->trace.push_back(pipeline::traceLine(r));
  };
  l->loop = std::make_unique<pipeline::StandardLoop>(*l->env, *l->robot, std::move(o));
  return l;
}

void bindRun(py::module_& m) {
  using pipeline::RunResult;
  py::class_<RunResult>(m, "Run", "A run of the loop: its outcome and counts.")
      .def_readonly("success", &RunResult::success,
                    "every object in the bin: cleared and nothing on the floor")
      .def_readonly("cleared", &RunResult::cleared)
      .def_property_readonly("stop",
                             [](const RunResult& r) { return pipeline::stopReasonName(r.stop); })
      .def_readonly("iterations", &RunResult::iterations)
      .def_readonly("actions", &RunResult::actions)
      .def_readonly("pushes", &RunResult::pushes)
      .def_readonly("grasps", &RunResult::grasps)
      .def_readonly("failed_grasps", &RunResult::failed_grasps)
      .def_readonly("backtracks", &RunResult::backtracks)
      .def_readonly("removed", &RunResult::removed)
      .def_readonly("fell_off_table", &RunResult::fell_off_table)
      .def_readonly("on_floor", &RunResult::on_floor);

  py::class_<PyLoop>(m, "Loop",
                     "The closed loop: observe, perceive, state, plan, reach, execute the first "
                     "action, again. `environment` is a SimEnvironment or any Python object with "
                     "observe() -> Frame and execute(action: ActionCommand, target: Object) "
                     "(optional: observe_again(), ground_truth(), arm_configuration()). robot: "
                     "the arm whose reach is checked (default: the WAM at the scene's mount, or "
                     "at the origin for a Python environment).")
      .def(py::init(&makeLoop), py::arg("environment"), py::arg("robot") = nullptr,
           py::arg("options") = py::none())
      .def(
          "step",
          [](PyLoop& l) {
            pipeline::Loop::Step s;
            PythonSignals signals;
            {
              py::gil_scoped_release release;
              const Termination stop = signals.termination();
              s = l.loop->step([&stop] { return stop(); });
            }
            signals.rethrow();
            return stepDict(s);
          },
          "One iteration: {'stop': reason or None, 'record': the iteration's trace record "
          "(docs/loop.md) or None}. Ctrl-C stops it within a moment (planning, IK, motion "
          "planning, rollouts and a simulated action are cut short) and raises "
          "KeyboardInterrupt; the loop is then done, stopped as 'cancelled'.")
      .def(
          "run",
          [](PyLoop& l, const std::optional<double>& timeout_s) {
            PythonSignals signals;
            const Termination stop =
                signals.termination() |
                (timeout_s ? Termination::afterSeconds(*timeout_s) : Termination());
            while (!l.loop->done()) {
              {
                py::gil_scoped_release release;
                l.loop->step([&stop] { return stop(); });
              }
              signals.rethrow();
            }
            return l.loop->run();
          },
          py::arg("timeout_s") = py::none(),
          "Steps until the stop rule (or timeout_s of wall time) stops the loop; returns the Run. "
          "timeout_s and Ctrl-C stop the step in progress within a moment; Ctrl-C then raises "
          "KeyboardInterrupt (the loop is done, stopped as 'cancelled').")
      .def_property_readonly("done", [](const PyLoop& l) { return l.loop->done(); })
      .def_property_readonly("result", [](const PyLoop& l) { return l.loop->run(); })
      .def_property_readonly(
          "trace", [](const PyLoop& l) { return l.trace; },
          "the trace lines so far (trace.jsonl's), one per iteration")
      .def("summary_json", [](const PyLoop& l) {
        pipeline::RunInfo info;
        info.scene = l.scene_name;
        info.objects_total = l.objects_total;
        info.strategy = pipeline::strategyName(l.loop->options().strategy);
        info.perception =
            l.loop->options().perception_source == pipeline::PerceptionSource::kGroundTruth
                ? "ground_truth"
                : "point_cloud";  // summary.json's spelling (tableclear run)
        info.seed = l.loop->options().seed;
        info.arm = l.arm;
        return pipeline::summaryJson(l.loop->run(), info);
      });
}

}  // namespace

void bindLoop(py::module_& m) {
  bindLoopOptions(m);
  bindEnvironments(m);
  bindRun(m);
}

}  // namespace tableclear::python
