#include "parity/parity_box2d.h"

#include <algorithm>
#include <string>
#include "base/enum_names.h"

namespace strider::parity {
namespace {

const char* ShapeName(b2Shape::Type type) {
  static constexpr EnumName<b2Shape::Type> kNames[] = {
      {b2Shape::e_circle, "circle"},
      {b2Shape::e_edge, "edge"},
      {b2Shape::e_polygon, "polygon"},
      {b2Shape::e_chain, "chain"},
  };
  return NameOf(kNames, type);
}

}  // namespace

TerrainFixtures ReadTerrainFixtures(const b2World& world, size_t obstacles, CheckGroup& group) {
  // Box2D prepends each new body to the world's list: walk it, then reverse.
  std::vector<const b2Body*> bodies;
  for (const b2Body* b = world.GetBodyList(); b != nullptr; b = b->GetNext()) {
    if (b->GetType() == b2_staticBody) bodies.push_back(b);
  }
  std::reverse(bodies.begin(), bodies.end());
  TerrainFixtures out;
  for (size_t k = 0; k < bodies.size(); ++k) {
    const b2Fixture* f = bodies[k]->GetFixtureList();
    const bool want_polygon = k < obstacles;
    const b2Shape::Type want = want_polygon ? b2Shape::e_polygon : b2Shape::e_edge;
    const bool one = f != nullptr && f->GetNext() == nullptr;
    group.Expect(one && f->GetType() == want,
                 "static body " + std::to_string(k) + " of the world is not a single " +
                     (want_polygon ? "polygon (obstacle)" : "edge (ground)") + " fixture");
    if (!one || f->GetType() != want) continue;
    (want_polygon ? out.obstacles : out.edges).push_back(f);
  }
  return out;
}

void ExpectVec2(CheckGroup& group, b2Vec2 ours, const Field& golden) {
  if (!golden.ExpectSize(2)) return;
  group.ExpectF32(ours.x, golden[0]);
  group.ExpectF32(ours.y, golden[1]);
}

void ExpectShapeVertices(CheckGroup& group, const b2Shape& shape, const Field& golden) {
  std::vector<b2Vec2> ours;
  if (shape.GetType() == b2Shape::e_polygon) {
    const auto& p = static_cast<const b2PolygonShape&>(shape);
    ours.assign(p.m_vertices, p.m_vertices + p.m_count);
  } else if (shape.GetType() == b2Shape::e_edge) {
    const auto& e = static_cast<const b2EdgeShape&>(shape);
    ours = {e.m_vertex1, e.m_vertex2};
  }
  const size_t n = golden.Size();
  if (!golden.ok()) return;
  group.Expect(n == ours.size(), golden.Where() + ": ours " + std::to_string(ours.size()) +
                                     " vertices, golden " + std::to_string(n));
  for (size_t k = 0; k < std::min(n, ours.size()); ++k) ExpectVec2(group, ours[k], golden[k]);
}

void ExpectFixture(CheckGroup& group, const b2Fixture& fixture, const Field& golden) {
  const b2Shape& shape = *fixture.GetShape();
  const b2Filter& filter = fixture.GetFilterData();
  if (golden.Has("shape")) group.ExpectStr(ShapeName(shape.GetType()), golden["shape"]);
  if (golden.Has("radius")) group.ExpectF32(shape.m_radius, golden["radius"]);
  if (golden.Has("density")) group.ExpectF32(fixture.GetDensity(), golden["density"]);
  if (golden.Has("friction")) group.ExpectF32(fixture.GetFriction(), golden["friction"]);
  if (golden.Has("restitution")) group.ExpectF32(fixture.GetRestitution(), golden["restitution"]);
  if (golden.Has("categoryBits")) group.ExpectInt(filter.categoryBits, golden["categoryBits"]);
  if (golden.Has("maskBits")) group.ExpectInt(filter.maskBits, golden["maskBits"]);
  if (golden.Has("groupIndex")) group.ExpectInt(filter.groupIndex, golden["groupIndex"]);
  if (golden.Has("isSensor")) group.ExpectBool(fixture.IsSensor(), golden["isSensor"]);
  if (shape.GetType() == b2Shape::e_edge) {
    // No ghost vertices: pybox2d's two-vertex setter clears both flags.
    const auto& edge = static_cast<const b2EdgeShape&>(shape);
    if (golden.Has("hasVertex0")) group.ExpectBool(edge.m_hasVertex0, golden["hasVertex0"]);
    if (golden.Has("hasVertex3")) group.ExpectBool(edge.m_hasVertex3, golden["hasVertex3"]);
  }
  if (golden.Has("vertices_f32") && shape.GetType() == b2Shape::e_polygon) {
    ExpectShapeVertices(group, shape, golden["vertices_f32"]);
  }
}

}  // namespace strider::parity
