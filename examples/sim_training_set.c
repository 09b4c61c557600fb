/*
 * The simulator from C: generate the paper's training set (6 classes x 36 views at 10°, teacher
 * demonstrations at 12 views at 30°) into a grasp_dataset, then render a batch of frames and
 * score the teacher's grasps with the grasp check, printing counts and wall-clock times.
 *
 *   ./sim_training_set            full training set (about 1 GB of frames in memory)
 *   ./sim_training_set 0.1        the same with 10 % of the demonstrations
 *
 * Exit status 0 when every call succeeded.
 */
#include <grasp/grasp.h>
#include <grasp/sim.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int check(int status, const char *what) {
  if (status != GRASP_OK) fprintf(stderr, "%s: %s (%s)\n", what, grasp_status_name(status), grasp_error_message());
  return status != GRASP_OK;
}

int main(int argc, char **argv) {
  grasp_sim_dataset_options options = GRASP_SIM_DATASET_OPTIONS_INIT;
  grasp_dataset *dataset = NULL;
  grasp_sim_object *object = NULL;
  grasp_sim_scene *scene = NULL;
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  grasp_sim_image image = GRASP_SIM_IMAGE_INIT;
  uint32_t views = 0, demos = 0, i, n = 0, ok = 0;
  double t0, t1;
  static double poses[16 * 400];
  float *xyz = malloc(640 * 480 * 3 * sizeof(float));
  uint8_t *rgb = malloc(640 * 480 * 3), *label = malloc(640 * 480);
  if (!xyz || !rgb || !label) return 1;
  if (argc > 1) options.demo_scale = atof(argv[1]);

  if (check(grasp_dataset_create(&dataset), "grasp_dataset_create")) return 1;
  t0 = now_s();
  if (check(grasp_sim_generate_dataset(dataset, NULL, NULL, 0, &options, &views, &demos), "generate")) return 1;
  t1 = now_s();
  printf("training set: %u views, %u demonstrations in %.2f s\n", views, demos, t1 - t0);

  if (check(grasp_sim_object_create_builtin(&object, "mug"), "builtin")) return 1;
  if (check(grasp_sim_scene_create(&scene, NULL), "scene")) return 1;
  image.width = 640;
  image.height = 480;
  image.xyz = xyz;
  image.rgb = rgb;
  image.label = label;
  t0 = now_s();
  for (i = 0; i < 216; ++i) {
    if (check(grasp_sim_scene_set_object(scene, object, 0.6, 0.0, 0.1745329 * i), "set_object")) return 1;
    if (check(grasp_sim_render(scene, &noise, i, &image, NULL), "render")) return 1;
  }
  t1 = now_s();
  printf("render: 216 noisy 640x480 frames in %.2f s (%.1f ms per frame)\n", t1 - t0, 1000 * (t1 - t0) / 216);
  t0 = now_s();
  for (i = 0; i < 216; ++i)
    if (check(grasp_sim_render(scene, NULL, i, &image, NULL), "render")) return 1;
  t1 = now_s();
  printf("render: 216 ideal frames in %.2f s (%.1f ms per frame)\n", t1 - t0, 1000 * (t1 - t0) / 216);

  {
    grasp_sim_teacher_options teacher = GRASP_SIM_TEACHER_OPTIONS_INIT;
    teacher.count = 400;
    t0 = now_s();
    if (check(grasp_sim_teach(scene, &teacher, poses, 400, &n), "teach")) return 1;
    t1 = now_s();
    printf("teacher: %u mug demonstrations in %.3f s\n", n, t1 - t0);
  }
  t0 = now_s();
  for (i = 0; i < n; ++i) {
    grasp_sim_grasp_result r = GRASP_SIM_GRASP_RESULT_INIT;
    if (check(grasp_sim_check_grasp(scene, NULL, poses + 16 * i, &r), "check")) return 1;
    ok += r.reason == GRASP_SIM_GRASP_OK;
  }
  t1 = now_s();
  printf("grasp check: %u of %u hold, %.3f ms per check\n", ok, n, n ? 1000 * (t1 - t0) / n : 0.0);

  grasp_sim_scene_destroy(scene);
  grasp_sim_object_destroy(object);
  grasp_dataset_destroy(dataset);
  free(xyz);
  free(rgb);
  free(label);
  return ok == n ? 0 : 1;
}
