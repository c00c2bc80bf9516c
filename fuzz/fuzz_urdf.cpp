// RobotModel::fromUrdfString (kinematics/robot_model.hpp): the XML depth check, urdfdom (and
// TinyXML under it), then the chain wam_base -> wam_tool_plate (the names of data/robots/wam7.urdf
// and of the small robots in the corpus). Property: an accepted model has 1..kMaxDof joints.
#include "fuzz_common.hpp"
#include "tableclear/kinematics/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  const std::string input = fuzz::text(data, size);
  fuzz::accepts([&] {
    const kinematics::RobotModel model =
        kinematics::RobotModel::fromUrdfString(input, "<fuzz>", "wam_base", "wam_tool_plate");
    fuzz::check(model.dof() >= 1 && model.dof() <= kinematics::kMaxDof,
                "an accepted chain without joints or with more than kMaxDof");
  });
  return 0;
}
