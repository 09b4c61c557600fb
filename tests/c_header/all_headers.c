/* All public headers together, twice each (include guards), as C99. */
#include <grasp/grasp.h>
#include <grasp/plugin.h>
#include <grasp/sim.h>
#include <grasp/physics.h>
#include <grasp/eval.h>
#include <grasp/grasp.h>
#include <grasp/plugin.h>
#include <grasp/sim.h>
#include <grasp/physics.h>
#include <grasp/eval.h>

/* Every *_INIT macro is a valid C initialiser. */
int grasp_all_headers_init_macros(void);
int grasp_all_headers_init_macros(void) {
  grasp_frame frame = GRASP_FRAME_INIT;
  grasp_ctx_options options = GRASP_CTX_OPTIONS_INIT;
  grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
  grasp_camera_info camera = GRASP_CAMERA_INFO_INIT;
  grasp_arm_info arm = GRASP_ARM_INFO_INIT;
  grasp_plugin_frame plugin_frame = {sizeof(grasp_plugin_frame), 0, 0, GRASP_PLUGIN_COORDS_SENSOR, NULL, 0, NULL, 0, 0.0, 0};
  grasp_sim_builtin_info info = GRASP_SIM_BUILTIN_INFO_INIT;
  grasp_sim_camera sim_camera = GRASP_SIM_CAMERA_INIT;
  grasp_sim_scene_options scene = GRASP_SIM_SCENE_OPTIONS_INIT;
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  grasp_sim_image image = GRASP_SIM_IMAGE_INIT;
  grasp_sim_hand hand = GRASP_SIM_HAND_INIT;
  grasp_sim_grasp_result result = GRASP_SIM_GRASP_RESULT_INIT;
  grasp_sim_teacher_options teacher = GRASP_SIM_TEACHER_OPTIONS_INIT;
  grasp_sim_dataset_options dataset = GRASP_SIM_DATASET_OPTIONS_INIT;
  grasp_physics_options physics = GRASP_PHYSICS_OPTIONS_INIT;
  grasp_physics_result trial = GRASP_PHYSICS_RESULT_INIT;
  grasp_eval_runner_options runner = GRASP_EVAL_RUNNER_OPTIONS_INIT;
  grasp_eval_verdict verdict = GRASP_EVAL_VERDICT_INIT;
  return (int)(frame.struct_size + options.struct_size + demo.struct_size + camera.struct_size +
               arm.struct_size + plugin_frame.struct_size + info.struct_size +
               sim_camera.struct_size + scene.struct_size + noise.struct_size + image.struct_size +
               hand.struct_size + result.struct_size + teacher.struct_size + dataset.struct_size +
               physics.struct_size + trial.struct_size + runner.struct_size + verdict.struct_size);
}
