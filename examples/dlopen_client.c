/*
 * How another robot stack loads grasp at run time: dlopen("libgrasp.so.1"), resolve the C ABI
 * with dlsym, check the versions, and use it. Only <grasp/grasp.h> is included, for the types
 * and constants; nothing is linked.
 *
 *   cc -std=c99 -I include examples/dlopen_client.c -ldl -o dlopen_client
 *   ./dlopen_client [path/to/libgrasp.so.1]
 *
 * Exit status 0 when every step worked.
 */
#include <dlfcn.h>
#include <grasp/grasp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Resolve a symbol into a function pointer of the declared type. */
#define RESOLVE(lib, name)                                                     \
  name##_fn name##_p;                                                          \
  do {                                                                         \
    void *sym_ = dlsym(lib, #name);                                            \
    if (sym_ == NULL) {                                                        \
      fprintf(stderr, "dlopen_client: missing symbol %s\n", #name);           \
      return 1;                                                                \
    }                                                                          \
    *(void **)(&name##_p) = sym_;                                              \
  } while (0)

typedef const char *(*grasp_version_fn)(void);
typedef uint32_t (*grasp_abi_version_fn)(void);
typedef const char *(*grasp_error_message_fn)(void);
typedef int (*grasp_ctx_create_fn)(grasp_ctx **, uint32_t, const grasp_ctx_options *);
typedef void (*grasp_ctx_destroy_fn)(grasp_ctx *);
typedef int (*grasp_dataset_create_fn)(grasp_dataset **);
typedef void (*grasp_dataset_destroy_fn)(grasp_dataset *);
typedef int (*grasp_dataset_add_view_fn)(grasp_dataset *, const char *, double,
                                         const grasp_frame *, uint32_t *);
typedef int (*grasp_dataset_view_count_fn)(const grasp_dataset *, uint32_t *);

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "libgrasp.so.1";
  void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  grasp_ctx *ctx = NULL;
  grasp_dataset *ds = NULL;
  grasp_frame frame = GRASP_FRAME_INIT;
  float *xyz;
  uint32_t i, n = 0;
  int rc;
  if (lib == NULL) {
    fprintf(stderr, "dlopen_client: %s\n", dlerror());
    return 1;
  }
  {
    RESOLVE(lib, grasp_version);
    RESOLVE(lib, grasp_abi_version);
    RESOLVE(lib, grasp_error_message);
    RESOLVE(lib, grasp_ctx_create);
    RESOLVE(lib, grasp_ctx_destroy);
    RESOLVE(lib, grasp_dataset_create);
    RESOLVE(lib, grasp_dataset_destroy);
    RESOLVE(lib, grasp_dataset_add_view);
    RESOLVE(lib, grasp_dataset_view_count);

    if (grasp_abi_version_p() != GRASP_ABI_VERSION) {
      fprintf(stderr, "dlopen_client: library ABI %u, built for %u\n", grasp_abi_version_p(),
              GRASP_ABI_VERSION);
      return 1;
    }
    printf("loaded grasp %s (ABI %u)\n", grasp_version_p(), grasp_abi_version_p());

    rc = grasp_ctx_create_p(&ctx, GRASP_API_VERSION, NULL);
    if (rc != GRASP_OK) {
      fprintf(stderr, "grasp_ctx_create: %s\n", grasp_error_message_p());
      return 1;
    }
    /* A bad call reports a status and a message, and the process goes on. */
    rc = grasp_ctx_create_p(NULL, GRASP_API_VERSION, NULL);
    printf("expected failure: %d \"%s\"\n", rc, grasp_error_message_p());
    if (rc != GRASP_E_INVALID_ARGUMENT) return 1;

    /* A 64x48 view of a tilted plane, NaN in one corner. */
    frame.width = 64;
    frame.height = 48;
    xyz = (float *)malloc(sizeof(float) * 3 * frame.width * frame.height);
    if (xyz == NULL) return 1;
    for (i = 0; i < frame.width * frame.height; ++i) {
      xyz[3 * i + 0] = 0.5f + 0.001f * (float)(i / frame.width);
      xyz[3 * i + 1] = 0.001f * (float)(i % frame.width);
      xyz[3 * i + 2] = (i < 10) ? NAN : 0.01f * (float)(i % 7);
    }
    frame.xyz = xyz;
    if (grasp_dataset_create_p(&ds) != GRASP_OK ||
        grasp_dataset_add_view_p(ds, "plane", 0.0, &frame, NULL) != GRASP_OK ||
        grasp_dataset_add_view_p(ds, "plane", 0.17453292519943295 /* 10 degrees */, &frame, NULL) != GRASP_OK ||
        grasp_dataset_view_count_p(ds, &n) != GRASP_OK) {
      fprintf(stderr, "dataset: %s\n", grasp_error_message_p());
      return 1;
    }
    free(xyz); /* the dataset keeps its own copy */
    printf("dataset holds %u views\n", n);
    grasp_dataset_destroy_p(ds);
    grasp_ctx_destroy_p(ctx);
  }
  dlclose(lib);
  return n == 2 ? 0 : 1;
}
