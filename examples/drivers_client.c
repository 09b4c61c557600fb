/*
 * A robot stack using grasp's drivers at run time: dlopen("libgrasp.so.1"), open the
 * camera_files driver on a real capture and the arm_dh driver with the Barrett WAM preset,
 * capture a frame, pick the measured point nearest the image centre, and solve inverse
 * kinematics for a top-down approach to it. (With a trained model, grasp_orient chooses the
 * hand orientation instead of the fixed top-down one used here.)
 *
 *   ./drivers_client path/to/libgrasp.so.1 path/to/capture_folder_or.pcd
 *
 * Exit status 0 when every step worked (an unreachable pose is a valid answer), 1 on an error.
 */
#include <dlfcn.h>
#include <grasp/grasp.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define RESOLVE(name)                                                    \
  do {                                                                   \
    *(void **)(&name##_p) = dlsym(lib, #name);                           \
    if (name##_p == NULL) {                                              \
      fprintf(stderr, "drivers_client: missing symbol %s\n", #name);    \
      return 1;                                                          \
    }                                                                    \
  } while (0)

static const char *(*grasp_error_message_p)(void);
static const char *(*grasp_status_name_p)(int);
static int (*grasp_camera_open_p)(const char *, const char *, grasp_camera **);
static int (*grasp_camera_capture_p)(grasp_camera *, grasp_frame *);
static void (*grasp_camera_close_p)(grasp_camera *);
static int (*grasp_arm_open_p)(const char *, const char *, grasp_arm **);
static int (*grasp_arm_ik_p)(grasp_arm *, const double *, const double *, double *, uint32_t);
static int (*grasp_arm_fk_p)(grasp_arm *, const double *, uint32_t, double *);
static void (*grasp_arm_close_p)(grasp_arm *);

int main(int argc, char **argv) {
  /* The camera 0.9 m in front of the arm, 0.7 m up, looking back at it and 45° down. */
  static const char *extrinsics =
      "[0, 0.7071067811865476, -0.7071067811865476, 0.9,"
      " 1, 0, 0, 0,"
      " 0, -0.7071067811865476, -0.7071067811865476, 0.7,"
      " 0, 0, 0, 1]";
  char config[4096];
  void *lib;
  grasp_camera *camera = NULL;
  grasp_arm *arm = NULL;
  grasp_frame frame = GRASP_FRAME_INIT;
  double best = INFINITY, target[3] = {0, 0, 0}, q[7], pose[16];
  uint32_t u, v;
  int rc, status = 1;
  if (argc != 3) {
    fprintf(stderr, "usage: drivers_client LIBGRASP CAPTURE\n");
    return 1;
  }
  lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (lib == NULL) {
    fprintf(stderr, "drivers_client: %s\n", dlerror());
    return 1;
  }
  RESOLVE(grasp_error_message);
  RESOLVE(grasp_status_name);
  RESOLVE(grasp_camera_open);
  RESOLVE(grasp_camera_capture);
  RESOLVE(grasp_camera_close);
  RESOLVE(grasp_arm_open);
  RESOLVE(grasp_arm_ik);
  RESOLVE(grasp_arm_fk);
  RESOLVE(grasp_arm_close);

  snprintf(config, sizeof config, "{\"path\": \"%s\", \"extrinsics\": %s}", argv[2], extrinsics);
  if (grasp_camera_open_p("camera_files", config, &camera) != GRASP_OK ||
      grasp_camera_capture_p(camera, &frame) != GRASP_OK ||
      grasp_arm_open_p("arm_dh", "{\"preset\": \"wam7\"}", &arm) != GRASP_OK) {
    fprintf(stderr, "drivers_client: %s\n", grasp_error_message_p());
    goto done;
  }
  for (v = 0; v < frame.height; ++v)
    for (u = 0; u < frame.width; ++u) {
      const float *p = (const float *)((const char *)frame.xyz + v * frame.xyz_stride) + 3 * u;
      const double du = (double)u - frame.width / 2.0, dv = (double)v - frame.height / 2.0;
      if (!isnan(p[0]) && du * du + dv * dv < best) {
        best = du * du + dv * dv;
        target[0] = p[0];
        target[1] = p[1];
        target[2] = p[2];
      }
    }
  if (isinf(best)) {
    fprintf(stderr, "drivers_client: the frame has no measured point\n");
    goto done;
  }
  printf("frame %ux%u; grasp point (base frame) %.3f %.3f %.3f m\n", frame.width, frame.height,
         target[0], target[1], target[2]);
  {
    /* Top-down approach 5 cm above the point: tool z down, fingers closing along base y. */
    const double tool[16] = {-1, 0, 0, target[0], 0, 1, 0, target[1], 0, 0, -1, target[2] + 0.05,
                             0, 0, 0, 1};
    memcpy(pose, tool, sizeof pose);
  }
  rc = grasp_arm_ik_p(arm, pose, NULL, q, 7);
  if (rc == GRASP_OK) {
    double reached[16];
    grasp_arm_fk_p(arm, q, 7, reached);
    printf("q = %.4f %.4f %.4f %.4f %.4f %.4f %.4f rad (tool at %.4f %.4f %.4f)\n", q[0], q[1], q[2],
           q[3], q[4], q[5], q[6], reached[3], reached[7], reached[11]);
    status = 0;
  } else if (rc == GRASP_E_UNREACHABLE) {
    printf("unreachable: %s\n", grasp_error_message_p());
    status = 0;
  } else {
    fprintf(stderr, "drivers_client: %s: %s\n", grasp_status_name_p(rc), grasp_error_message_p());
  }
done:
  grasp_arm_close_p(arm);
  grasp_camera_close_p(camera);
  return status;
}
