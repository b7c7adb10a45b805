// Compares two PNG screenshots of the same size pixel by pixel (tests/report/browser_test.sh):
// prints how many pixels differ in colour and how many there are, "DIFFERING TOTAL"; exit status
// 2 when a file cannot be read as PNG or the sizes differ. libpng reads them (any PNG, as RGB).
// Usage: png_diff A.png B.png
#include <png.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct Image {
  unsigned width = 0, height = 0;
  std::vector<unsigned char> rgb;  // 3 bytes a pixel, row by row
};

bool read_png(const char* path, Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path)) {
    std::fprintf(stderr, "png_diff: %s: %s\n", path, png.message);
    return false;
  }
  png.format = PNG_FORMAT_RGB;
  image.width = png.width;
  image.height = png.height;
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    std::fprintf(stderr, "png_diff: %s: %s\n", path, png.message);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: png_diff A.png B.png\n");
    return 2;
  }
  Image a, b;
  if (!read_png(argv[1], a) || !read_png(argv[2], b)) return 2;
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "png_diff: the sizes differ: %ux%u and %ux%u\n", a.width, a.height, b.width,
                 b.height);
    return 2;
  }
  std::size_t differing = 0;
  for (std::size_t i = 0; i + 2 < a.rgb.size(); i += 3) {
    differing += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2];
  }
  std::printf("%zu %zu\n", differing, static_cast<std::size_t>(a.width) * a.height);
  return 0;
}
