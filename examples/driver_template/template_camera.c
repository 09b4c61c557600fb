/*
 * template_camera.c — a minimal, complete grasp camera driver: start here for your own sensor.
 *
 * It "sees" a synthetic scene: a 64x48 depth camera looking at a table 1.0 m away with a box
 * 0.8 m away in the middle, and no measurement along the image border (NaN), as real sensors
 * have. No extrinsics are known, so frames are in the camera optical frame
 * (GRASP_PLUGIN_COORDS_SENSOR) and grasp estimates "up" from the data. Replace capture() with
 * your sensor's read-out.
 *
 * Contract highlights (grasp/plugin.h): include only <grasp/plugin.h>; export
 * grasp_camera_plugin_v1; the buffers capture() hands out belong to the driver and stay valid
 * until the next capture() or close(); explain failures through last_error().
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grasp/plugin.h"

#define WIDTH 64
#define HEIGHT 48

static const double kFx = 60.0, kFy = 60.0, kCx = 31.5, kCy = 23.5; /* pixels */

typedef struct {
  float xyz[HEIGHT][WIDTH][3]; /* the frame buffer handed to the host */
  uint8_t rgb[HEIGHT][WIDTH][3];
  uint64_t sequence;
  char error[256];
} template_camera;

static char open_error[256] = ""; /* make it _Thread_local in a real driver */

static int looks_like_json_object(const char *text) {
  size_t n = strlen(text);
  while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\n' || text[n - 1] == '\t')) --n;
  while (*text == ' ' || *text == '\n' || *text == '\t') ++text, --n;
  return n >= 2 && text[0] == '{' && text[n - 1] == '}';
}

static int cam_open(const char *config_json, void **out_handle) {
  template_camera *cam;
  if (!looks_like_json_object(config_json)) {
    snprintf(open_error, sizeof open_error, "template_camera: the configuration must be a JSON object");
    return GRASP_PLUGIN_E_INVALID_ARGUMENT;
  }
  cam = (template_camera *)calloc(1, sizeof *cam);
  if (cam == NULL) {
    snprintf(open_error, sizeof open_error, "template_camera: out of memory");
    return GRASP_PLUGIN_E_FAILED;
  }
  *out_handle = cam;
  return GRASP_PLUGIN_OK;
}

static void cam_close(void *handle) { free(handle); }

static const char *cam_last_error(void *handle) {
  return handle ? ((template_camera *)handle)->error : open_error;
}

static int cam_describe(void *handle, grasp_plugin_camera_info *info) {
  grasp_plugin_camera_info full;
  size_t size = info->struct_size < sizeof full ? info->struct_size : sizeof full;
  int i;
  (void)handle;
  memset(&full, 0, sizeof full);
  full.width = WIDTH;
  full.height = HEIGHT;
  full.coords = GRASP_PLUGIN_COORDS_SENSOR;
  full.has_intrinsics = 1;
  full.has_extrinsics = 0;
  full.fx = kFx;
  full.fy = kFy;
  full.cx = kCx;
  full.cy = kCy;
  for (i = 0; i < 16; ++i) full.extrinsics[i] = (i % 5 == 0) ? 1.0 : 0.0;
  if (size > sizeof(uint32_t))
    memcpy((char *)info + sizeof(uint32_t), (const char *)&full + sizeof(uint32_t), size - sizeof(uint32_t));
  return GRASP_PLUGIN_OK;
}

static int cam_capture(void *handle, grasp_plugin_frame *frame) {
  template_camera *cam = (template_camera *)handle;
  grasp_plugin_frame f;
  size_t size = frame->struct_size < sizeof f ? frame->struct_size : sizeof f;
  int u, v;
  for (v = 0; v < HEIGHT; ++v)
    for (u = 0; u < WIDTH; ++u) {
      float *p = cam->xyz[v][u];
      const int border = u < 2 || v < 2 || u >= WIDTH - 2 || v >= HEIGHT - 2;
      const int box = u >= 24 && u < 40 && v >= 16 && v < 32;
      const double z = box ? 0.8 : 1.0;
      if (border) {
        p[0] = p[1] = p[2] = NAN;
      } else {
        p[0] = (float)((u - kCx) * z / kFx);
        p[1] = (float)((v - kCy) * z / kFy);
        p[2] = (float)z;
      }
      cam->rgb[v][u][0] = box ? 200 : 120;
      cam->rgb[v][u][1] = box ? 40 : 90;
      cam->rgb[v][u][2] = box ? 40 : 60;
    }
  memset(&f, 0, sizeof f);
  f.width = WIDTH;
  f.height = HEIGHT;
  f.coords = GRASP_PLUGIN_COORDS_SENSOR;
  f.xyz = &cam->xyz[0][0][0];
  f.xyz_stride = sizeof cam->xyz[0];
  f.rgb = &cam->rgb[0][0][0];
  f.rgb_stride = sizeof cam->rgb[0];
  f.timestamp = 0.0;
  f.sequence = cam->sequence++;
  if (size > sizeof(uint32_t))
    memcpy((char *)frame + sizeof(uint32_t), (const char *)&f + sizeof(uint32_t), size - sizeof(uint32_t));
  return GRASP_PLUGIN_OK;
}

static const grasp_camera_plugin_api table = {
    {(uint32_t)sizeof(grasp_camera_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0,
     "template_camera", "1.0.0"},
    cam_open, cam_close, cam_last_error, cam_describe, cam_capture};

GRASP_PLUGIN_EXPORT const grasp_camera_plugin_api *grasp_camera_plugin_v1(uint32_t host_abi_major,
                                                                         uint32_t host_api_minor);
GRASP_PLUGIN_EXPORT const grasp_camera_plugin_api *grasp_camera_plugin_v1(uint32_t host_abi_major,
                                                                         uint32_t host_api_minor) {
  (void)host_api_minor;
  return host_abi_major == GRASP_PLUGIN_ABI_VERSION ? &table : NULL;
}
