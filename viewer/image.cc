#include "viewer/image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hbmpc::viewer {

double PixelVariance(const Image& image) {
  if (image.rgb.empty()) return 0.0;
  double sum = 0.0, sum_sq = 0.0;
  for (const uint8_t c : image.rgb) {
    sum += c;
    sum_sq += static_cast<double>(c) * c;
  }
  const double n = static_cast<double>(image.rgb.size());
  const double mean = sum / n;
  return std::max(0.0, sum_sq / n - mean * mean);
}

double MeanAbsDifference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) {
    throw std::runtime_error("cannot compare images of different sizes (" +
                             std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                             std::to_string(b.width) + "x" + std::to_string(b.height) + ")");
  }
  if (a.rgb.empty()) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

Image HStack(const std::vector<Image>& images, int gap, uint8_t background) {
  if (images.empty()) return {};
  int width = gap * (static_cast<int>(images.size()) - 1), height = 0;
  for (const Image& im : images) {
    width += im.width;
    height = std::max(height, im.height);
  }
  Image out(width, height, background);
  int x = 0;
  for (const Image& im : images) {
    for (int y = 0; y < im.height; ++y) {
      std::memcpy(out.Row(y) + 3 * x, im.Row(y), 3 * static_cast<size_t>(im.width));
    }
    x += im.width + gap;
  }
  return out;
}

// libpng's simplified API: no setjmp/longjmp across C++ frames, errors come back as text.
void WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0) {
    throw std::runtime_error("cannot write " + path + ": the image is empty");
  }
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot write " + path + ": " + why);
  }
}

Image ReadPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot read " + path + ": " + why);
  }
  png.format = PNG_FORMAT_RGB;  // whatever the file holds, hand back 8-bit RGB
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot read " + path + ": " + why);
  }
  return image;
}

}  // namespace hbmpc::viewer
