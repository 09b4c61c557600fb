/* A program built against an installed grasp: creates a context and checks the version. */
#include <grasp/grasp.h>
#include <stdio.h>
#include <string.h>

int main(void) {
  grasp_ctx *ctx = NULL;
  if (grasp_abi_version() != GRASP_ABI_VERSION) {
    fprintf(stderr, "ABI %u, expected %u\n", grasp_abi_version(), GRASP_ABI_VERSION);
    return 1;
  }
  if (grasp_ctx_create(&ctx, GRASP_API_VERSION, NULL) != GRASP_OK) {
    fprintf(stderr, "grasp_ctx_create: %s\n", grasp_error_message());
    return 1;
  }
  grasp_ctx_destroy(ctx);
  printf("consumer: linked grasp %s\n", grasp_version());
  return strlen(grasp_version()) > 0 ? 0 : 1;
}
