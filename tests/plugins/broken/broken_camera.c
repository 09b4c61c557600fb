/* A camera driver with one deliberate defect, chosen by a -DDEFECT_* definition (none: a correct
 * 4x3 camera seeing a plane 1 m ahead). The host must refuse each defect with the right status
 * and message, and never crash. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "grasp/plugin.h"
#include "misbehave.h"



static float xyz[3 * 4 * 3];
static char error[128] = "";

static int cam_open(const char *config, void **out) {
  static int handle;
  (void)config;
  *out = &handle;
  return GRASP_PLUGIN_OK;
}

static void cam_close(void *h) { (void)h; }

static const char *cam_last_error(void *h) {
  (void)h;
  return error;
}

static int cam_describe(void *h, grasp_plugin_camera_info *info) {
  (void)h;
#if defined(DEFECT_BAD_DESCRIBE)
  info->width = 0;
#elif defined(DEFECT_HUGE_SIZE)
  info->width = 100000;
#else
  info->width = 4;
#endif
  info->height = 3;
  info->coords = GRASP_PLUGIN_COORDS_SENSOR;
#if defined(DEFECT_NAN_EXTRINSICS)
  {
    int i;
    info->coords = GRASP_PLUGIN_COORDS_BASE;
    info->has_extrinsics = 1;
    for (i = 0; i < 16; ++i) info->extrinsics[i] = (i % 5 == 0) ? 1.0 : 0.0;
    info->extrinsics[3] = NAN;
  }
#endif
  return GRASP_PLUGIN_OK;
}

static int cam_capture(void *h, grasp_plugin_frame *f) {
  int i;
  MISBEHAVE();
#if defined(DEFECT_FAIL_MIDWAY)
  /* Every second capture fails, as a camera dropping frames would. */
  static int calls;
  if (++calls % 2 == 0) {
    strcpy(error, "broken_camera: frame dropped (USB bandwidth)");
    return GRASP_PLUGIN_E_FAILED;
  }
#endif
  (void)h;
#if defined(DEFECT_CAPTURE_IO)
  (void)f;
  (void)i;
  strcpy(error, "broken_camera: cannot read recording.bin");
  return GRASP_PLUGIN_E_IO;
#else
  for (i = 0; i < 12; ++i) {
    xyz[3 * i] = 0.1f * (float)(i % 4);
    xyz[3 * i + 1] = 0.1f * (float)(i / 4);
    xyz[3 * i + 2] = 1.0f;
  }
#if defined(DEFECT_INF_POINT)
  xyz[7] = INFINITY;
#endif
  f->width = 4;
#if defined(DEFECT_WRONG_SIZE)
  f->height = 2;
#else
  f->height = 3;
#endif
  f->coords = GRASP_PLUGIN_COORDS_SENSOR;
#if defined(DEFECT_NULL_XYZ)
  f->xyz = NULL;
#elif defined(DEFECT_UNALIGNED_XYZ)
  f->xyz = (const float *)(const void *)((const char *)xyz + 2);
#else
  f->xyz = xyz;
#endif
#if defined(DEFECT_SMALL_STRIDE)
  f->xyz_stride = 8;
#else
  f->xyz_stride = 0;
#endif
#if defined(DEFECT_SMALL_RGB_STRIDE)
  f->rgb = (const uint8_t *)xyz;
  f->rgb_stride = 5;
#endif
#if defined(DEFECT_CHANGES_STRUCT_SIZE)
  f->struct_size = 8;
#endif
  return GRASP_PLUGIN_OK;
#endif
}

#if defined(DEFECT_NULL_CAPTURE)
#define CAPTURE_ENTRY NULL
#else
#define CAPTURE_ENTRY cam_capture
#endif

static const grasp_camera_plugin_api table = {
    {(uint32_t)sizeof(grasp_camera_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0,
     "broken_camera", "0.0.1"},
    cam_open, cam_close, cam_last_error, cam_describe, CAPTURE_ENTRY};

GRASP_PLUGIN_EXPORT const grasp_camera_plugin_api *grasp_camera_plugin_v1(uint32_t abi, uint32_t minor);
GRASP_PLUGIN_EXPORT const grasp_camera_plugin_api *grasp_camera_plugin_v1(uint32_t abi, uint32_t minor) {
  (void)abi;
  (void)minor;
  return &table;
}
