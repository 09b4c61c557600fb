/* All public headers together, twice each (include guards), as C99. */
#include <grasp/grasp.h>
#include <grasp/plugin.h>
#include <grasp/grasp.h>
#include <grasp/plugin.h>

/* Every *_INIT macro is a valid C initialiser. */
int grasp_all_headers_init_macros(void);
int grasp_all_headers_init_macros(void) {
  grasp_frame frame = GRASP_FRAME_INIT;
  grasp_ctx_options options = GRASP_CTX_OPTIONS_INIT;
  grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
  grasp_camera_info camera = GRASP_CAMERA_INFO_INIT;
  grasp_arm_info arm = GRASP_ARM_INFO_INIT;
  grasp_plugin_frame plugin_frame = {sizeof(grasp_plugin_frame), 0, 0, GRASP_PLUGIN_COORDS_SENSOR, NULL, 0, NULL, 0, 0.0, 0};
  return (int)(frame.struct_size + options.struct_size + demo.struct_size + camera.struct_size +
               arm.struct_size + plugin_frame.struct_size);
}
