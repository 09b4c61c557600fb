// arm_urdf: any serial chain of a URDF file, as a grasp arm driver (plugin.h).
//
// The driver's body (a simulated arm with teach mode) is common/serial_arm_driver.h; the chain
// (FK and analytic Jacobian) is serial_chain.h, read from the URDF by urdfdom (config.h); IK is
// kinematics::solve_ik, the solver arm_dh uses, with the URDF's joint limits.
#include "common/serial_arm_driver.h"
#include "config.h"

namespace {

using Driver = grasp::driver::SerialArmDriver<grasp::arm_urdf::ArmConfig, grasp::arm_urdf::parse_config>;
const grasp_arm_plugin_api kTable = Driver::table("arm_urdf", "1.0.0", true);

}  // namespace

extern "C" GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api* grasp_arm_plugin_v1(uint32_t host_abi_major,
                                                                              uint32_t /*host_api_minor*/) {
  if (host_abi_major != GRASP_PLUGIN_ABI_VERSION) return nullptr;
  return &kTable;
}
