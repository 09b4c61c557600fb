// PNG files through libpng directly: its errors and warnings become the driver's message
// instead of lines on the host's stderr ("libpng error: IDAT: invalid distance too far back",
// printed by a decoder that installs libpng's default handlers, with the driver then saying
// only "cannot read"). libpng reports errors by longjmp: between setjmp and the end of the
// decode no C++ object is created, and every buffer is sized before it.
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "capture.h"

namespace grasp::camera_files {
namespace {

struct PngErrorText {
  char text[256] = {};
};

void on_error(png_structp png, png_const_charp message) {
  auto* e = static_cast<PngErrorText*>(png_get_error_ptr(png));
  std::snprintf(e->text, sizeof e->text, "%s", message ? message : "unknown libpng error");
  std::longjmp(png_jmpbuf(png), 1);
}

// Warnings (an sRGB profile libpng finds inexact, a text chunk it skips) do not stop a decode.
void on_warning(png_structp, png_const_charp) {}

// The size the IHDR chunk claims, read before decoding: a 100-byte file claiming 60000 x 60000
// pixels would otherwise be allocated for. Throws FormatError when the file is not a PNG.
void require_png_of_size(const std::string& file, uint32_t width, uint32_t height) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ReadError("cannot open '" + file + "'");
  unsigned char head[24] = {};
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) || std::memcmp(head, kSignature, 8) != 0 ||
      std::memcmp(head + 12, "IHDR", 4) != 0)
    throw FormatError("'" + file + "' is not a PNG file");
  auto be32 = [&](int at) {
    return uint32_t(head[at]) << 24 | uint32_t(head[at + 1]) << 16 | uint32_t(head[at + 2]) << 8 | head[at + 3];
  };
  if (be32(16) != width || be32(20) != height)
    throw FormatError("'" + file + "' is " + std::to_string(be32(16)) + "x" + std::to_string(be32(20)) +
                      " but intrinsics.json says " + std::to_string(width) + "x" + std::to_string(height));
}

enum class Want { kGray16, kRgb8 };

// Decodes `file` (width x height, checked) into rows of `row_bytes` at `pixels`. For kGray16
// the PNG must be 16-bit greyscale (host byte order out); for kRgb8 any colour type is
// converted to 8-bit RGB. Returns "" or what was wrong.
std::string decode(const std::string& file, uint32_t width, uint32_t height, Want want, unsigned char* pixels,
                   size_t row_bytes, std::vector<png_bytep>& rows) {
  FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) return "cannot open it";
  for (uint32_t v = 0; v < height; ++v) rows[v] = pixels + size_t(v) * row_bytes;
  PngErrorText error;
  std::string problem;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return "out of memory";
  }
  volatile int failed = 0;
  const char* volatile wrong = nullptr;  // volatile: set between setjmp and a possible longjmp
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, f);
    png_set_user_limits(png, GRASP_PLUGIN_MAX_FRAME_SIDE, GRASP_PLUGIN_MAX_FRAME_SIDE);
    png_read_info(png, info);
    const png_byte type = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
    if (png_get_image_width(png, info) != width || png_get_image_height(png, info) != height) {
      wrong = "its size changed while it was read";
    } else if (want == Want::kGray16) {
      if (type != PNG_COLOR_TYPE_GRAY || depth != 16) wrong = "it is not a 16-bit single-channel (greyscale) PNG";
      else png_set_swap(png);  // PNG is big-endian; the host little-endian
    } else {
      if (depth == 16) png_set_strip_16(png);
      if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
      if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) {
        if (depth < 8) png_set_expand_gray_1_2_4_to_8(png);
        png_set_gray_to_rgb(png);
      }
      if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
      if ((type & PNG_COLOR_MASK_ALPHA) || png_get_valid(png, info, PNG_INFO_tRNS)) png_set_strip_alpha(png);
    }
    if (wrong == nullptr) {
      png_set_interlace_handling(png);
      png_read_update_info(png, info);
      if (png_get_rowbytes(png, info) != row_bytes) wrong = "its rows do not decode to the expected size";
      else png_read_image(png, rows.data());
    }
  } else {
    failed = 1;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  if (failed) problem = std::string("libpng: ") + error.text;
  else if (wrong != nullptr) problem = const_cast<const char*>(wrong);
  return problem;
}

}  // namespace

void read_png_gray16(const std::string& file, uint32_t width, uint32_t height, std::vector<uint16_t>& out) {
  require_png_of_size(file, width, height);
  out.assign(size_t(width) * height, 0);
  std::vector<png_bytep> rows(height);
  const std::string problem =
      decode(file, width, height, Want::kGray16, reinterpret_cast<unsigned char*>(out.data()), size_t(width) * 2, rows);
  if (!problem.empty()) throw FormatError("cannot read '" + file + "': " + problem);
}

void read_png_rgb8(const std::string& file, uint32_t width, uint32_t height, std::vector<uint8_t>& out) {
  require_png_of_size(file, width, height);
  out.assign(size_t(width) * height * 3, 0);
  std::vector<png_bytep> rows(height);
  const std::string problem = decode(file, width, height, Want::kRgb8, out.data(), size_t(width) * 3, rows);
  if (!problem.empty()) throw FormatError("cannot read '" + file + "': " + problem);
}

}  // namespace grasp::camera_files
