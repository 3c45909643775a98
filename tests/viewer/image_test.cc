// The image statistics the rendering tests rely on, the filmstrip composition and PNG files.

#include "viewer/image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace hbmpc::viewer {
namespace {

Image Checker(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint8_t v = ((x / 4 + y / 4) % 2) ? 200 : 20;
      im.Row(y)[3 * x] = v;
      im.Row(y)[3 * x + 1] = static_cast<uint8_t>(x);
      im.Row(y)[3 * x + 2] = static_cast<uint8_t>(y);
    }
  }
  return im;
}

TEST(Image, ABlankImageHasNoVarianceAndAPatternHasSome) {
  EXPECT_EQ(PixelVariance(Image(32, 16, 77)), 0.0);
  // Half the values 0, half 255: variance (255/2)^2.
  Image half(2, 1);
  half.rgb = {0, 0, 0, 255, 255, 255};
  EXPECT_NEAR(PixelVariance(half), 127.5 * 127.5, 1e-9);
  EXPECT_GT(PixelVariance(Checker(32, 16)), 100.0);
}

TEST(Image, MeanAbsDifferenceIsZeroOnlyForEqualImages) {
  const Image a = Checker(8, 8);
  Image b = a;
  EXPECT_EQ(MeanAbsDifference(a, b), 0.0);
  b.rgb[0] = static_cast<uint8_t>(b.rgb[0] + 30);
  EXPECT_NEAR(MeanAbsDifference(a, b), 30.0 / (8 * 8 * 3), 1e-12);
  EXPECT_THROW(MeanAbsDifference(a, Checker(8, 9)), std::runtime_error);
}

TEST(Image, HStackPlacesImagesSideBySideWithGaps) {
  const Image a(3, 2, 10), b(2, 4, 20);
  const Image s = HStack({a, b}, 1, 255);
  EXPECT_EQ(s.width, 3 + 1 + 2);
  EXPECT_EQ(s.height, 4);
  EXPECT_EQ(s.Row(0)[0], 10);
  EXPECT_EQ(s.Row(0)[3 * 3], 255);  // the gap
  EXPECT_EQ(s.Row(3)[3 * 4], 20);
  EXPECT_EQ(s.Row(3)[0], 255);  // below the shorter image
}

TEST(Image, PngRoundTripKeepsEveryPixel) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("viewer_png_" + std::to_string(getpid()) + ".png"))
          .string();
  const Image a = Checker(37, 19);
  WritePng(path, a);
  const Image b = ReadPng(path);
  EXPECT_EQ(b.width, 37);
  EXPECT_EQ(b.height, 19);
  EXPECT_EQ(b.rgb, a.rgb);
  std::filesystem::remove(path);
}

TEST(Image, PngErrorsNameTheFile) {
  try {
    ReadPng("/nonexistent/x.png");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePng("/nonexistent/y.png", Checker(4, 4)), std::runtime_error);
  EXPECT_THROW(WritePng("/tmp/empty.png", Image()), std::runtime_error);
}

}  // namespace
}  // namespace hbmpc::viewer
