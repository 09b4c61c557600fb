// Writes the seed inputs that need the library to make: a small trained model file (2 classes ×
// 3 views, grid 2, one demonstration per view) for corpus/model_file. Run it after a change of
// the model file format:  fuzz_make_seeds tests/fuzz/corpus
#include <cstdio>
#include <string>

#include "../capi/height_map_scenes.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_FOLDER\n", argv[0]);
    return 2;
  }
  grasp_test::Ds d;
  grasp_test::Ctx c;
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < 3; ++i) {
      const grasp_test::Shape& shape = grasp_test::kShapes[s == 0 ? 0 : 2];
      const double alpha = i * 2 * M_PI / 3;
      grasp_test::Scene scene(shape, alpha);
      grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
      demo.class_name = shape.name;
      demo.alpha = alpha;
      const double pose[16] = {0, 1, 0, 0.62, 1, 0, 0, 0, 0, 0, -1, shape.height, 0, 0, 0, 1};
      std::memcpy(demo.pose, pose, sizeof pose);
      if (grasp_dataset_add_view(d.ds, shape.name, alpha, &scene.frame, nullptr) != GRASP_OK ||
          grasp_dataset_add_demonstration(d.ds, &demo, nullptr) != GRASP_OK) {
        std::fprintf(stderr, "%s\n", grasp_error_message());
        return 1;
      }
    }
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  o.svm_select = 0;
  o.grid_size = 2;
  o.rotation_candidates = 2;
  const std::string path = std::string(argv[1]) + "/model_file/small.graspmodel";
  if (grasp_train(c.ctx, d.ds, &o, nullptr, nullptr) != GRASP_OK || grasp_model_save(c.ctx, path.c_str()) != GRASP_OK) {
    std::fprintf(stderr, "%s\n", grasp_error_message());
    return 1;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}
