/* All public headers together, twice each (include guards), as C99. */
#include <grasp/grasp.h>
#include <grasp/grasp.h>

/* Every *_INIT macro is a valid C initialiser. */
int grasp_all_headers_init_macros(void);
int grasp_all_headers_init_macros(void) {
  grasp_frame frame = GRASP_FRAME_INIT;
  grasp_ctx_options options = GRASP_CTX_OPTIONS_INIT;
  grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
  return (int)(frame.struct_size + options.struct_size + demo.struct_size);
}
