// Stands in for OpenCV when bench_envpool_walker compiles EnvPool's
// BipedalWalker alone: only its Render() draws with it, and the benchmark
// never renders, so these are declarations that compile and do nothing.
#pragma once

#include <vector>

inline constexpr int CV_8UC3 = 16;

namespace cv {
inline constexpr int LINE_AA = 16;
inline constexpr int COLOR_BGR2RGB = 4;
struct Scalar {
  Scalar(double = 0, double = 0, double = 0, double = 0) {}
};
struct Point {
  Point(int = 0, int = 0) {}
  Point(double, double) {}
};
struct Size {
  Size(int = 0, int = 0) {}
};
struct Rect {
  Rect(int = 0, int = 0, int = 0, int = 0) {}
};
struct Mat {
  Mat() = default;
  Mat(int, int, int, void* = nullptr) {}
  Mat(int, int, int, const Scalar&) {}
  Mat operator()(const Rect&) const { return {}; }
  void copyTo(const Mat&) const {}
  unsigned char* data = nullptr;
  int rows = 0, cols = 0;
};
// Drawing and colour calls, which a bench without rendering never makes.
inline constexpr auto cvtColor = [](auto&&...) {};
inline constexpr auto fillConvexPoly = [](auto&&...) {};
inline constexpr auto flip = [](auto&&...) {};
inline constexpr auto line = [](auto&&...) {};
inline constexpr auto polylines = [](auto&&...) {};
inline constexpr auto resize = [](auto&&...) {};
}  // namespace cv
