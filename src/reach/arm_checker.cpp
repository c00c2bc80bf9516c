#include "tableclear/reach/arm_checker.hpp"

#include "tableclear/core/error.hpp"

namespace tableclear::reach {

ArmChecker::ArmChecker(const kinematics::RobotModel& robot, ReachOptions options)
    : robot_(robot), options_(std::move(options)) {
  options_.ik.validate();
  if (options_.motion.plan_paths) options_.motion.validate();
}

std::unique_ptr<pipeline::ActionOracle> ArmChecker::oracleFor(
    const pipeline::ActionCheckRequest& request) {
  if (!request.state || !request.table || !request.objects)
    throw InvalidArgument("ArmChecker: a request needs its state, table and objects");
  ReachOptions o = options_;
  o.waypoints = request.waypoints;
  o.motion.push_may_shove = request.push_may_shove;
  o.motion.grasp_may_touch = request.grasp_may_touch;
  return std::make_unique<ArmOracle>(robot_, *request.state, *request.table, std::move(o),
                                     *request.objects, request.start);
}

void ArmChecker::setStop(const Termination& stop) {
  options_.ik.stop = stop;
  options_.motion.path.stop = stop;
}

}  // namespace tableclear::reach
