/*
 * Peak memory of an orienting process (issue 8: <= 100 MB). Loads a model file, renders one
 * simulated 640x480 frame (the mug at 35 degrees), orients on it 100 times and prints the
 * process's peak resident set (getrusage ru_maxrss) — before the model load, after it, and at
 * the end.
 *   grasp_orient_rss MODEL_FILE
 * Exit status 0 when every call succeeded.
 */
#include <grasp/grasp.h>
#include <grasp/sim.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>

static double peak_mb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / 1024.0; /* ru_maxrss is in KiB on Linux */
}

static int check(int status, const char *what) {
  if (status != GRASP_OK) fprintf(stderr, "%s: %s (%s)\n", what, grasp_status_name(status), grasp_error_message());
  return status != GRASP_OK;
}

int main(int argc, char **argv) {
  grasp_ctx *ctx = NULL;
  grasp_sim_object *obj = NULL;
  grasp_sim_scene *scene = NULL;
  grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  grasp_frame frame = GRASP_FRAME_INIT;
  grasp_orient_result r;
  double gp[3] = {0, 0, 0}, before, loaded;
  uint8_t *label;
  size_t i, n = 0;
  int k;
  if (argc != 2) {
    fprintf(stderr, "usage: %s MODEL_FILE\n", argv[0]);
    return 2;
  }
  img.width = 640;
  img.height = 480;
  img.xyz = malloc(640 * 480 * 3 * sizeof(float));
  label = malloc(640 * 480);
  img.label = label;
  if (!img.xyz || !label) return 1;
  before = peak_mb();
  if (check(grasp_ctx_create(&ctx, GRASP_API_VERSION, NULL), "grasp_ctx_create")) return 1;
  if (check(grasp_model_load(ctx, argv[1]), "grasp_model_load")) return 1;
  loaded = peak_mb();
  if (check(grasp_sim_object_create_builtin(&obj, "mug"), "object")) return 1;
  if (check(grasp_sim_scene_create(&scene, NULL), "scene")) return 1;
  if (check(grasp_sim_scene_set_object(scene, obj, 0.6, 0.0, 0.6108652), "set_object")) return 1;
  if (check(grasp_sim_render(scene, &noise, 7, &img, &frame), "render")) return 1;
  for (i = 0; i < 640u * 480u; ++i) /* grasp point: mean of the object pixels' points */
    if (label[i] == GRASP_SIM_LABEL_OBJECT && img.xyz[3 * i] == img.xyz[3 * i]) {
      for (k = 0; k < 3; ++k) gp[k] += img.xyz[3 * i + k];
      ++n;
    }
  if (n == 0) return 1;
  for (k = 0; k < 3; ++k) gp[k] /= (double)n;
  { /* snap to the nearest object point */
    double best = 1e30, q[3];
    for (i = 0; i < 640u * 480u; ++i)
      if (label[i] == GRASP_SIM_LABEL_OBJECT && img.xyz[3 * i] == img.xyz[3 * i]) {
        double d = 0;
        for (k = 0; k < 3; ++k) d += (img.xyz[3 * i + k] - gp[k]) * (img.xyz[3 * i + k] - gp[k]);
        if (d < best) {
          best = d;
          for (k = 0; k < 3; ++k) q[k] = img.xyz[3 * i + k];
        }
      }
    for (k = 0; k < 3; ++k) gp[k] = q[k];
  }
  for (i = 0; i < 100; ++i) {
    r.struct_size = sizeof r;
    if (check(grasp_orient(ctx, &frame, gp, NULL, &r), "grasp_orient")) return 1;
  }
  printf("peak RSS: %.1f MB at start, %.1f MB after grasp_model_load, %.1f MB after 100 orients "
         "(class %s, %u points kept)\n",
         before, loaded, peak_mb(), r.class_name, r.kept_points);
  grasp_sim_scene_destroy(scene);
  grasp_sim_object_destroy(obj);
  grasp_ctx_destroy(ctx);
  free(img.xyz);
  free(label);
  return 0;
}
