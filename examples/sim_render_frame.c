/*
 * Render one simulated stereo frame of a built-in object on the table and write its depth
 * image (optical-frame z, float32, NaN where nothing was measured) for scripts/sim_vs_real.py.
 *
 *   ./sim_render_frame OUT.bin [OBJECT [FX EYE_X EYE_Y EYE_Z TARGET_X TARGET_Y TARGET_Z]]
 *
 * Defaults: the mug at (0.6, 0), the default camera (GRASP_SIM_CAMERA_INIT). OUT.bin holds a
 * text line "width height fx fy cx cy" and then width*height float32 depths.
 */
#include <grasp/grasp.h>
#include <grasp/sim.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
  grasp_sim_object *object = NULL;
  grasp_sim_scene *scene = NULL;
  grasp_sim_camera camera = GRASP_SIM_CAMERA_INIT;
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  grasp_sim_image image = GRASP_SIM_IMAGE_INIT;
  float *xyz, *depth;
  FILE *out;
  int status;
  if (argc < 2) {
    fprintf(stderr, "usage: %s OUT.bin [OBJECT [FX EYE(3) TARGET(3)]]\n", argv[0]);
    return 2;
  }
  if (argc >= 10) {
    double eye[3], target[3];
    int i;
    camera.fx = camera.fy = atof(argv[3]);
    for (i = 0; i < 3; ++i) {
      eye[i] = atof(argv[4 + i]);
      target[i] = atof(argv[7 + i]);
    }
    if (grasp_sim_camera_look_at(&camera, eye, target) != GRASP_OK) {
      fprintf(stderr, "%s\n", grasp_error_message());
      return 1;
    }
  }
  status = grasp_sim_object_create_builtin(&object, argc >= 3 ? argv[2] : "mug");
  if (status == GRASP_OK) status = grasp_sim_scene_create(&scene, NULL);
  if (status == GRASP_OK) status = grasp_sim_scene_set_camera(scene, &camera);
  if (status == GRASP_OK) status = grasp_sim_scene_set_object(scene, object, 0.6, 0.0, 0.3);
  xyz = malloc(sizeof(float) * 3 * camera.width * camera.height);
  depth = malloc(sizeof(float) * camera.width * camera.height);
  if (!xyz || !depth) return 1;
  image.width = camera.width;
  image.height = camera.height;
  image.xyz = xyz;
  image.depth = depth;
  if (status == GRASP_OK) status = grasp_sim_render(scene, &noise, 1, &image, NULL);
  if (status != GRASP_OK) {
    fprintf(stderr, "%s: %s\n", grasp_status_name(status), grasp_error_message());
    return 1;
  }
  out = fopen(argv[1], "wb");
  if (!out) return 1;
  fprintf(out, "%u %u %.17g %.17g %.17g %.17g\n", camera.width, camera.height, camera.fx, camera.fy, camera.cx,
          camera.cy);
  fwrite(depth, sizeof(float), (size_t)camera.width * camera.height, out);
  fclose(out);
  grasp_sim_scene_destroy(scene);
  grasp_sim_object_destroy(object);
  free(xyz);
  free(depth);
  return 0;
}
