#include "env/terrain.h"

#include <algorithm>
#include <cmath>

namespace strider::env {
namespace {

enum State { kGrass = 0, kStump = 1, kStairs = 2, kPit = 3, kNumStates = 4 };

// Wraps the Generator so that each call can be traced with its tag.
class TracedRng {
 public:
  TracedRng(Generator& rng, std::vector<RngCall>* trace) : rng_(rng), trace_(trace) {}

  double Uniform(double low, double high, const char* what, int index) {
    const double v = rng_.Uniform(low, high);
    Record(RngCall::Method::kUniform, low, high, v, what, index);
    return v;
  }
  double Random(const char* what, int index) {
    const double v = rng_.Random();
    Record(RngCall::Method::kRandom, 0, 0, v, what, index);
    return v;
  }
  int64_t Integers(int64_t low, int64_t high, const char* what, int index) {
    const int64_t v = rng_.Integers(low, high);
    Record(RngCall::Method::kIntegers, static_cast<double>(low), static_cast<double>(high),
           static_cast<double>(v), what, index);
    return v;
  }

 private:
  // Tags "what@index" for terrain calls, or `what` alone when index < 0.
  void Record(RngCall::Method method, double low, double high, double value, const char* what,
              int index) {
    if (trace_ == nullptr) return;
    std::string tag = what;
    if (index >= 0) tag += "@" + std::to_string(index);
    trace_->push_back(RngCall{method, low, high, value, std::move(tag)});
  }
  Generator& rng_;
  std::vector<RngCall>* trace_;
};

double Sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

// Every expression below keeps the reference's evaluation order and int/double
// mix (Python ints times doubles), so the doubles come out bit-identical.
void GenerateProfile(TracedRng& rng, bool hardcore, Terrain& t) {
  constexpr double kStep = kTerrainStep;
  int state = kGrass;
  double velocity = 0.0;
  double y = kTerrainHeight;
  int64_t counter = kTerrainStartpad;
  bool oneshot = false;
  int64_t stair_steps = 0, stair_width = 0, stair_height = 0;
  double original_y = 0;
  auto add = [&t](ObstacleKind kind, int i, int step, std::array<Point, 4> v) {
    t.obstacles.push_back(Obstacle{kind, i, step, v});
  };

  for (int i = 0; i < kTerrainLength; ++i) {
    const double x = i * kStep;
    t.x[i] = x;
    if (state == kGrass && !oneshot) {
      velocity = 0.8 * velocity + 0.01 * Sign(kTerrainHeight - y);
      if (i > kTerrainStartpad) velocity += rng.Uniform(-1, 1, "grass", i) / kScale;
      y += velocity;
    } else if (state == kPit && oneshot) {
      counter = rng.Integers(3, 5, "pit", i);
      const std::array<Point, 4> poly{Point{x, y}, Point{x + kStep, y},
                                      Point{x + kStep, y - 4 * kStep}, Point{x, y - 4 * kStep}};
      add(ObstacleKind::kPitLeftWall, i, 0, poly);
      std::array<Point, 4> right = poly;
      for (Point& p : right) p.x = p.x + kStep * static_cast<double>(counter);
      add(ObstacleKind::kPitRightWall, i, 0, right);
      counter += 2;
      original_y = y;
    } else if (state == kPit && !oneshot) {
      y = original_y;
      if (counter > 1) y -= 4 * kStep;
    } else if (state == kStump && oneshot) {
      counter = rng.Integers(1, 3, "stump", i);
      const double c = static_cast<double>(counter);
      add(ObstacleKind::kStump, i, 0,
          {Point{x, y}, Point{x + c * kStep, y}, Point{x + c * kStep, y + c * kStep},
           Point{x, y + c * kStep}});
    } else if (state == kStairs && oneshot) {
      stair_height = rng.Random("stair_dir", i) > 0.5 ? +1 : -1;
      stair_width = rng.Integers(4, 5, "stair_width", i);
      stair_steps = rng.Integers(3, 5, "stair_steps", i);
      original_y = y;
      for (int64_t s = 0; s < stair_steps; ++s) {
        const auto x0 = static_cast<double>(s * stair_width);
        const auto x1 = static_cast<double>((1 + s) * stair_width);
        const auto y0 = static_cast<double>(s * stair_height);
        const auto y1 = static_cast<double>(-1 + s * stair_height);
        add(ObstacleKind::kStair, i, static_cast<int>(s),
            {Point{x + x0 * kStep, y + y0 * kStep}, Point{x + x1 * kStep, y + y0 * kStep},
             Point{x + x1 * kStep, y + y1 * kStep}, Point{x + x0 * kStep, y + y1 * kStep}});
      }
      counter = stair_steps * stair_width;
    } else if (state == kStairs && !oneshot) {
      const auto s = static_cast<double>(stair_steps * stair_width - counter - stair_height);
      const double n = s / static_cast<double>(stair_width);
      y = original_y + (n * static_cast<double>(stair_height)) * kStep;
    }
    oneshot = false;
    t.y[i] = y;
    counter -= 1;
    if (counter == 0) {
      counter = rng.Integers(kTerrainGrass / 2, kTerrainGrass, "counter", i);
      if (state == kGrass && hardcore) {
        state = static_cast<int>(rng.Integers(1, kNumStates, "state", i));
      } else {
        state = kGrass;
      }
      oneshot = true;
    }
  }
}

void GenerateClouds(TracedRng& rng, Terrain& t) {
  for (int c = 0; c < static_cast<int>(t.clouds.size()); ++c) {
    const std::string name = "cloud" + std::to_string(c);
    const double x = rng.Uniform(0, kTerrainLength, (name + ".x").c_str(), -1) * kTerrainStep;
    const double y = kViewportH / kScale * 3 / 4;
    Cloud& cloud = t.clouds[c];
    for (int a = 0; a < 5; ++a) {
      const std::string v = name + ".v" + std::to_string(a);
      const double angle = 3.14 * 2 * a / 5;
      const double px = x + 15 * kTerrainStep * std::sin(angle) +
                        rng.Uniform(0, 5 * kTerrainStep, (v + ".dx").c_str(), -1);
      const double py = y + 5 * kTerrainStep * std::cos(angle) +
                        rng.Uniform(0, 5 * kTerrainStep, (v + ".dy").c_str(), -1);
      cloud.poly[a] = Point{px, py};
    }
    const auto [lo, hi] = std::minmax_element(cloud.poly.begin(), cloud.poly.end(),
                                              [](Point p, Point q) { return p.x < q.x; });
    cloud.x1 = lo->x;
    cloud.x2 = hi->x;
  }
}

}  // namespace

const char* ObstacleKindName(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kStump:
      return "stump";
    case ObstacleKind::kStair:
      return "stair";
    case ObstacleKind::kPitLeftWall:
      return "pit_left_wall";
    case ObstacleKind::kPitRightWall:
      return "pit_right_wall";
  }
  return "unknown";
}

Terrain GenerateTerrain(Generator& rng, bool hardcore, std::vector<RngCall>* trace) {
  Terrain t;
  t.hardcore = hardcore;
  TracedRng traced(rng, trace);
  GenerateProfile(traced, hardcore, t);
  GenerateClouds(traced, t);
  t.init_force_x = traced.Uniform(-kInitialRandom, kInitialRandom, "force", -1);
  return t;
}

Terrain GenerateTerrain(uint64_t seed, bool hardcore) {
  Generator rng(seed);
  return GenerateTerrain(rng, hardcore);
}

}  // namespace strider::env
