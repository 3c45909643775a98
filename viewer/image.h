#pragma once
// RGB images as the viewer produces them (rows top to bottom, 3 bytes a pixel), the statistics the
// tests judge frames by, side-by-side composition for filmstrips, and PNG files through libpng.

#include <cstdint>
#include <string>
#include <vector>

namespace hbmpc::viewer {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // height rows of width × 3 bytes, top row first

  Image() = default;
  Image(int w, int h, uint8_t fill = 0) : width(w), height(h), rgb(3 * w * h, fill) {}
  uint8_t* Row(int y) { return rgb.data() + 3 * width * y; }
  const uint8_t* Row(int y) const { return rgb.data() + 3 * width * y; }
};

// Variance of all channel values (0 for a blank, single-colour image).
double PixelVariance(const Image& image);

// Mean absolute difference per channel value of two images of the same size (throws otherwise).
double MeanAbsDifference(const Image& a, const Image& b);

// The images in a row, top-aligned, `gap` pixels of `background` between them.
Image HStack(const std::vector<Image>& images, int gap, uint8_t background = 255);

// Throws std::runtime_error naming the file when it cannot be written or read.
void WritePng(const std::string& path, const Image& image);
Image ReadPng(const std::string& path);

}  // namespace hbmpc::viewer
