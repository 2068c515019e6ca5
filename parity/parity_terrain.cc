#include "parity/parity_terrain.h"

#include <algorithm>
#include <string>

#include "env/bodies.h"
#include "env/constants.h"
#include "parity/parity_rng.h"

namespace strider::parity {
namespace {

const char* MethodName(env::RngCall::Method m) {
  switch (m) {
    case env::RngCall::Method::kUniform:
      return "uniform";
    case env::RngCall::Method::kIntegers:
      return "integers";
    case env::RngCall::Method::kRandom:
      return "random";
  }
  return "?";
}

constexpr env::ObstacleKind kKinds[] = {env::ObstacleKind::kStump, env::ObstacleKind::kStair,
                                        env::ObstacleKind::kPitLeftWall,
                                        env::ObstacleKind::kPitRightWall};

void ExpectPoint(CheckGroup& group, const env::Point& ours, const Field& golden) {
  if (!golden.ExpectSize(2)) return;
  group.ExpectF64(ours.x, golden[0]);
  group.ExpectF64(ours.y, golden[1]);
}

void ExpectProfile(CheckGroup& group, const env::Terrain& ours, const Field& golden) {
  for (const char* key : {"terrain_x", "terrain_y"}) {
    const Field f = golden[key];
    if (!f.ExpectSize(env::kTerrainLength)) continue;
    const auto& v = key[8] == 'x' ? ours.x : ours.y;
    for (int i = 0; i < env::kTerrainLength; ++i) group.ExpectF64(v[i], f[i]);
  }
}

void ExpectObstacles(CheckGroup& group, const env::Terrain& ours, const TerrainFixtures& fixtures,
                     const Field& golden) {
  const Field obstacles = golden["obstacles"];
  const size_t n = obstacles.Size();
  if (!obstacles.ok()) return;
  group.Expect(n == ours.obstacles.size(), obstacles.Where() + ": ours " +
                                               std::to_string(ours.obstacles.size()) +
                                               " obstacles, golden " + std::to_string(n));
  for (size_t k = 0; k < std::min(n, ours.obstacles.size()); ++k) {
    const env::Obstacle& o = ours.obstacles[k];
    const Field g = obstacles[k];
    group.ExpectStr(env::ObstacleKindName(o.kind), g["kind"]);
    group.ExpectInt(o.i, g["i"]);
    if (g.Has("step")) group.ExpectInt(o.step, g["step"]);
    const Field input = g["input_vertices"];
    if (input.ExpectSize(4)) {
      for (size_t v = 0; v < 4; ++v) ExpectPoint(group, o.vertices[v], input[v]);
    }
    if (k < fixtures.obstacles.size()) ExpectFixture(group, *fixtures.obstacles[k], g);
  }
}

void ExpectGroundEdges(CheckGroup& group, const TerrainFixtures& fixtures, const Field& golden) {
  const Field edges = golden["vertices_f32"];
  if (!edges.ExpectSize(env::kTerrainLength - 1)) return;
  group.Expect(
      fixtures.edges.size() == env::kTerrainLength - 1,
      edges.Where() + ": the world has " + std::to_string(fixtures.edges.size()) + " ground edges");
  const bool has_fixture = golden.Has("fixture");
  for (size_t i = 0; i < fixtures.edges.size() && i + 1 < env::kTerrainLength; ++i) {
    ExpectShapeVertices(group, *fixtures.edges[i]->GetShape(), edges[i]);
    if (has_fixture) ExpectFixture(group, *fixtures.edges[i], golden["fixture"]);
  }
}

void ExpectTerrainPoly(CheckGroup& group, const env::Terrain& ours, const Field& golden) {
  if (!golden.ExpectSize(env::kTerrainLength - 1)) return;
  for (int i = 0; i + 1 < env::kTerrainLength; ++i) {
    const env::Point want[4] = {{ours.x[i], ours.y[i]},
                                {ours.x[i + 1], ours.y[i + 1]},
                                {ours.x[i + 1], 0.0},
                                {ours.x[i], 0.0}};
    const Field poly = golden[i];
    if (!poly.ExpectSize(4)) continue;
    for (size_t v = 0; v < 4; ++v) ExpectPoint(group, want[v], poly[v]);
  }
}

void ExpectClouds(CheckGroup& group, const env::Terrain& ours, const Field& golden) {
  if (!golden.ExpectSize(ours.clouds.size())) return;
  for (size_t c = 0; c < ours.clouds.size(); ++c) {
    const Field cloud = golden[c];
    const Field poly = cloud["poly"];
    if (poly.ExpectSize(ours.clouds[c].poly.size())) {
      for (size_t v = 0; v < ours.clouds[c].poly.size(); ++v) {
        ExpectPoint(group, ours.clouds[c].poly[v], poly[v]);
      }
    }
    group.ExpectF64(ours.clouds[c].x1, cloud["x1"]);
    group.ExpectF64(ours.clouds[c].x2, cloud["x2"]);
  }
}

}  // namespace

void ExpectTerrain(CheckGroup& group, const env::Terrain& ours, const TerrainFixtures& fixtures,
                   const Field& golden) {
  ExpectProfile(group, ours, golden);
  ExpectObstacles(group, ours, fixtures, golden);
  if (golden.Has("ground_edges")) ExpectGroundEdges(group, fixtures, golden["ground_edges"]);
  if (golden.Has("terrain_poly")) ExpectTerrainPoly(group, ours, golden["terrain_poly"]);
  if (golden.Has("clouds")) ExpectClouds(group, ours, golden["clouds"]);
}

void ExpectRngTrace(CheckGroup& group, const std::vector<env::RngCall>& ours, const Field& golden) {
  const size_t n = golden.Size();
  if (!golden.ok()) return;
  group.Expect(n == ours.size(), golden.Where() + ": ours " + std::to_string(ours.size()) +
                                     " Generator calls, golden " + std::to_string(n));
  for (size_t k = 0; k < std::min(n, ours.size()); ++k) {
    const Field call = golden[k];
    if (!call.ExpectSize(5)) continue;
    group.ExpectStr(MethodName(ours[k].method), call[0]);
    if (ours[k].method != env::RngCall::Method::kRandom) {
      group.ExpectF64(ours[k].low, call[1]);
      group.ExpectF64(ours[k].high, call[2]);
    }
    group.ExpectF64(ours[k].value, call[3]);
    group.ExpectStr(ours[k].tag, call[4]);
  }
}

void ExpectRngCallCounts(CheckGroup& group, const std::vector<env::RngCall>& ours,
                         const Field& golden) {
  int64_t uniform = 0, random = 0, drawing = 0, no_draw = 0;
  for (const env::RngCall& c : ours) {
    switch (c.method) {
      case env::RngCall::Method::kUniform:
        ++uniform;
        break;
      case env::RngCall::Method::kRandom:
        ++random;
        break;
      case env::RngCall::Method::kIntegers:
        ++(c.high - c.low == 1 ? no_draw : drawing);
        break;
    }
  }
  group.ExpectInt(uniform, golden["uniform"]);
  group.ExpectInt(random, golden["random"]);
  group.ExpectInt(drawing, golden["integers_drawing"]);
  group.ExpectInt(no_draw, golden["integers_no_draw"]);
}

void CheckTerrainCase(const Field& root, CaseReport& report) {
  const uint64_t seed = root["seed"].UInt();
  const bool hardcore = root["hardcore"].Bool();
  report.label = std::string(hardcore ? "hardcore" : "normal") + " seed=" + std::to_string(seed);
  if (!root["seed"].ok() || !root["hardcore"].ok()) return;

  CheckGroup& rng_group = report.Group("rng");
  if (root.Has("seed_sequence_pool")) {
    const env::SeedSequence seq(seed);
    const Field pool = root["seed_sequence_pool"];
    if (pool.ExpectSize(4)) {
      for (size_t k = 0; k < 4; ++k) rng_group.ExpectInt(seq.pool()[k], pool[k]);
    }
  }
  env::Generator rng(seed);
  if (root.Has("pcg64_initial")) ExpectPcgState(rng_group, rng.state(), root["pcg64_initial"]);
  std::vector<env::RngCall> trace;
  const env::Terrain terrain = env::GenerateTerrain(rng, hardcore, &trace);
  ExpectRngTrace(rng_group, trace, root["rng_trace"]);
  ExpectPcgState(rng_group, rng.state(), root["rng_state_after_reset"]);

  CheckGroup& terrain_group = report.Group("terrain");
  b2World world(b2Vec2(0.0f, -10.0f));
  env::CreateTerrainBodies(world, terrain);
  const TerrainFixtures fixtures =
      ReadTerrainFixtures(world, terrain.obstacles.size(), terrain_group);
  ExpectTerrain(terrain_group, terrain, fixtures, root);
  terrain_group.ExpectF64(terrain.init_force_x, root["init_force_x"]);
}

env::Terrain TerrainFromGolden(const Field& golden, bool hardcore, double init_force_x) {
  env::Terrain t;
  t.hardcore = hardcore;
  t.init_force_x = init_force_x;
  for (const char* key : {"terrain_x", "terrain_y"}) {
    const Field f = golden[key];
    if (!f.ExpectSize(env::kTerrainLength)) continue;
    auto& v = key[8] == 'x' ? t.x : t.y;
    for (int i = 0; i < env::kTerrainLength; ++i) v[i] = f[i].F64();
  }
  const Field obstacles = golden["obstacles"];
  const size_t n = obstacles.Size();
  for (size_t k = 0; k < n; ++k) {
    const Field g = obstacles[k];
    env::Obstacle o;
    const std::string kind = g["kind"].Str();
    const auto* it = std::find_if(std::begin(kKinds), std::end(kKinds), [&](env::ObstacleKind c) {
      return kind == env::ObstacleKindName(c);
    });
    if (it == std::end(kKinds)) {
      if (g["kind"].ok()) {
        g["kind"].Error("unknown obstacle kind '" + kind +
                        "' (stump, stair, pit_left_wall or pit_right_wall)");
      }
      continue;
    }
    o.kind = *it;
    o.i = static_cast<int>(g["i"].Int());
    if (g.Has("step")) o.step = static_cast<int>(g["step"].Int());
    const Field input = g["input_vertices"];
    if (input.ExpectSize(4)) {
      for (size_t v = 0; v < 4; ++v) {
        if (!input[v].ExpectSize(2)) continue;
        o.vertices[v] = env::Point{input[v][0].F64(), input[v][1].F64()};
      }
    }
    t.obstacles.push_back(o);
  }
  return t;
}

}  // namespace strider::parity
