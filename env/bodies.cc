#include "env/bodies.h"

#include "env/constants.h"

namespace strider::env {
namespace {

b2Vec2 ToVec(double x, double y) { return b2Vec2(static_cast<float>(x), static_cast<float>(y)); }

b2FixtureDef TerrainFixture(const b2Shape* shape) {
  b2FixtureDef fd;
  fd.shape = shape;
  fd.density = 0.0f;
  fd.friction = static_cast<float>(kFriction);
  fd.restitution = 0.0f;
  fd.filter.categoryBits = kTerrainCategory;  // mask stays 0xFFFF
  return fd;
}

b2FixtureDef WalkerFixture(const b2Shape* shape, float density, float friction) {
  b2FixtureDef fd;
  fd.shape = shape;
  fd.density = density;
  fd.friction = friction;
  fd.restitution = 0.0f;
  fd.filter.categoryBits = kWalkerCategory;
  fd.filter.maskBits = kTerrainCategory;
  return fd;
}

b2Body* CreateDynamic(b2World& world, b2Vec2 position, float angle, const b2FixtureDef& fd) {
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position = position;
  bd.angle = angle;
  b2Body* body = world.CreateBody(&bd);
  body->CreateFixture(&fd);
  return body;
}

// pybox2d's b2RevoluteJointDef sets referenceAngle = angleB - angleA itself
// (in Python, so in double); plain Box2D leaves it 0, which would shift every
// joint angle.
b2RevoluteJoint* CreateLegJoint(b2World& world, b2Body* a, b2Body* b, double anchor_a_y,
                                double anchor_b_y, float motor_speed, float lower, float upper) {
  b2RevoluteJointDef jd;
  jd.bodyA = a;
  jd.bodyB = b;
  jd.localAnchorA = ToVec(0, anchor_a_y);
  jd.localAnchorB = ToVec(0, anchor_b_y);
  jd.referenceAngle =
      static_cast<float>(static_cast<double>(b->GetAngle()) - static_cast<double>(a->GetAngle()));
  jd.enableMotor = true;
  jd.enableLimit = true;
  jd.maxMotorTorque = static_cast<float>(kMotorsTorque);
  jd.motorSpeed = motor_speed;
  jd.lowerAngle = lower;
  jd.upperAngle = upper;
  return static_cast<b2RevoluteJoint*>(world.CreateJoint(&jd));
}

}  // namespace

std::vector<b2Body*> CreateTerrainBodies(b2World& world, const Terrain& terrain) {
  std::vector<b2Body*> bodies;
  bodies.reserve(terrain.obstacles.size() + kTerrainLength - 1);
  b2BodyDef bd;  // static, at the origin
  for (const Obstacle& o : terrain.obstacles) {
    b2Vec2 v[4];
    for (int k = 0; k < 4; ++k) v[k] = ToVec(o.vertices[k].x, o.vertices[k].y);
    b2PolygonShape poly;
    poly.Set(v, 4);
    const b2FixtureDef fd = TerrainFixture(&poly);
    bodies.push_back(world.CreateBody(&bd));
    bodies.back()->CreateFixture(&fd);
  }
  for (int i = 0; i + 1 < kTerrainLength; ++i) {
    b2EdgeShape edge;
    edge.Set(ToVec(terrain.x[i], terrain.y[i]), ToVec(terrain.x[i + 1], terrain.y[i + 1]));
    const b2FixtureDef fd = TerrainFixture(&edge);
    bodies.push_back(world.CreateBody(&bd));
    bodies.back()->CreateFixture(&fd);
  }
  return bodies;
}

WalkerBodies CreateWalker(b2World& world, double init_force_x) {
  WalkerBodies w;
  static constexpr double kHullPoly[5][2] = {{-30, +9}, {+6, +9}, {+34, +1}, {+34, -8}, {-30, -8}};
  b2Vec2 hull_vertices[5];
  for (int k = 0; k < 5; ++k)
    hull_vertices[k] = ToVec(kHullPoly[k][0] / kScale, kHullPoly[k][1] / kScale);
  b2PolygonShape hull_shape;
  hull_shape.Set(hull_vertices, 5);
  w.hull =
      CreateDynamic(world, ToVec(kInitX, kInitY), 0.0f, WalkerFixture(&hull_shape, 5.0f, 0.1f));
  w.hull->ApplyForceToCenter(ToVec(init_force_x, 0), true);

  b2PolygonShape thigh_shape;
  thigh_shape.SetAsBox(static_cast<float>(kLegW / 2), static_cast<float>(kLegH / 2));
  b2PolygonShape shin_shape;
  shin_shape.SetAsBox(static_cast<float>(0.8 * kLegW / 2), static_cast<float>(kLegH / 2));
  const b2FixtureDef thigh_fd = WalkerFixture(&thigh_shape, 1.0f, 0.2f);
  const b2FixtureDef shin_fd = WalkerFixture(&shin_shape, 1.0f, 0.2f);

  for (int side = 0; side < 2; ++side) {
    const int i = side == 0 ? -1 : +1;
    const auto angle = static_cast<float>(i * 0.05);
    b2Body* thigh =
        CreateDynamic(world, ToVec(kInitX, kInitY - kLegH / 2 - kLegDown), angle, thigh_fd);
    b2RevoluteJoint* hip = CreateLegJoint(world, w.hull, thigh, kLegDown, kLegH / 2,
                                          static_cast<float>(i), -0.8f, 1.1f);
    b2Body* shin =
        CreateDynamic(world, ToVec(kInitX, kInitY - kLegH * 3 / 2 - kLegDown), angle, shin_fd);
    b2RevoluteJoint* knee =
        CreateLegJoint(world, thigh, shin, -kLegH / 2, kLegH / 2, 1.0f, -1.6f, -0.1f);
    w.legs[2 * side] = thigh;
    w.legs[2 * side + 1] = shin;
    w.joints[2 * side] = hip;
    w.joints[2 * side + 1] = knee;
  }
  return w;
}

}  // namespace strider::env
