// arm_dh: a generic serial arm from a DH table, as a grasp arm driver (plugin.h).
//
// The driver's body (a simulated arm with teach mode) is common/serial_arm_driver.h. FK and
// the analytic Jacobian come from dh_chain.h; IK is kinematics::solve_ik (damped least squares
// with restarts, nearest solution to the seed, converged to 1e-9 m / 1e-9 rad, 80 iterations
// per start, 100 starts at most; see README.md for measured figures). Configuration: config.h;
// presets: presets.h.
//
// Built twice: grasp_arm_dh (with ik) and, for the host's numeric fallback tests,
// grasp_arm_dh_fk_only (GRASP_ARM_DH_FK_ONLY: the ik entry is NULL).
#include "common/serial_arm_driver.h"
#include "config.h"

namespace {

using Driver = grasp::driver::SerialArmDriver<grasp::arm_dh::ArmConfig, grasp::arm_dh::parse_config>;

#ifdef GRASP_ARM_DH_FK_ONLY
const grasp_arm_plugin_api kTable = Driver::table("arm_dh_fk_only", "1.0.0", false);
#else
const grasp_arm_plugin_api kTable = Driver::table("arm_dh", "1.0.0", true);
#endif

}  // namespace

extern "C" GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api* grasp_arm_plugin_v1(uint32_t host_abi_major,
                                                                              uint32_t /*host_api_minor*/) {
  if (host_abi_major != GRASP_PLUGIN_ABI_VERSION) return nullptr;
  return &kTable;
}
