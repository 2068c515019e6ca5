#include "env/walker.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>

#include <Box2D/Box2D.h>

#include "env/bodies.h"
#include "env/constants.h"
#include "env/contact_detector.h"
#include "env/lidar.h"

namespace strider::env {
namespace {

BodyState ReadBody(const b2Body* b) {
  const b2Vec2 p = b->GetPosition();
  const b2Vec2 v = b->GetLinearVelocity();
  return BodyState{p.x, p.y, b->GetAngle(), v.x, v.y, b->GetAngularVelocity()};
}

double Sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

BipedalWalker::BipedalWalker(WalkerOptions options) : options_(options), rng_(0) {}
BipedalWalker::~BipedalWalker() = default;
BipedalWalker::BipedalWalker(BipedalWalker&&) noexcept = default;
BipedalWalker& BipedalWalker::operator=(BipedalWalker&&) noexcept = default;

int MaxEpisodeSteps(const WalkerOptions& options) {
  if (options.max_episode_steps > 0) return options.max_episode_steps;
  return options.hardcore ? kMaxStepsHardcore : kMaxStepsNormal;
}

int BipedalWalker::max_episode_steps() const { return MaxEpisodeSteps(options_); }

Observation BipedalWalker::Reset(uint64_t seed) {
  rng_ = Generator(seed);
  return Reset();
}

Observation BipedalWalker::Reset() {
  terrain_ = GenerateTerrain(rng_, options_.hardcore, options_.terrain);
  return BuildEpisode();
}

Observation BipedalWalker::ResetWithTerrain(const Terrain& terrain) {
  terrain_ = terrain;
  return BuildEpisode();
}

void BipedalWalker::ClearEpisode() {
  if (options_.world == WorldLifetime::kReused && world_ != nullptr && bodies_ != nullptr) {
    // The reference's _destroy(): no EndContact fires, env.terrain is the
    // creation order reversed, then the hull and legs[0..3] (joints go with them).
    world_->SetContactListener(nullptr);
    for (auto it = terrain_bodies_.rbegin(); it != terrain_bodies_.rend(); ++it) {
      world_->DestroyBody(*it);
    }
    world_->DestroyBody(bodies_->hull);
    for (b2Body* leg : bodies_->legs) world_->DestroyBody(leg);
  } else {
    // The world's destructor fires no EndContact either.
    world_ = std::make_unique<b2World>(b2Vec2(0.0f, -10.0f));
  }
  terrain_bodies_.clear();
  contacts_.reset();
  bodies_.reset();
}

Observation BipedalWalker::BuildEpisode() {
  ClearEpisode();
  terrain_bodies_ = CreateTerrainBodies(*world_, terrain_);
  bodies_ = std::make_unique<WalkerBodies>(CreateWalker(*world_, terrain_.init_force_x));
  contacts_ = std::make_unique<ContactDetector>(bodies_->hull, bodies_->legs[1], bodies_->legs[3]);
  world_->SetContactListener(contacts_.get());
  prev_shaping_.reset();
  elapsed_steps_ = 0;
  prestep_ = body_states();
  return StepPhysics(Action{0, 0, 0, 0}).obs;
}

Status ValidateAction(const Action& action) {
  for (int j = 0; j < kActionSize; ++j) {
    if (!std::isfinite(action[j])) {
      return Status::InvalidArgument(
          "action[" + std::to_string(j) + "] is " + (std::isnan(action[j]) ? "NaN" : "infinite") +
          "; every action entry must be a finite number (nominally in [-1, 1])");
    }
  }
  return Status::Ok();
}

StatusOr<StepResult> BipedalWalker::Step(const Action& action) {
  assert(world_ != nullptr && "Step() before Reset()");
  if (Status s = ValidateAction(action); !s.ok()) return s;
  StepResult r = StepPhysics(action);
  ++elapsed_steps_;
  r.truncated = elapsed_steps_ >= max_episode_steps();
  return r;
}

StepResult BipedalWalker::StepPhysics(const Action& action) {
  // speed[0], torque[0], speed[1], ... as the reference sets them; each
  // setter wakes both of the joint's bodies (section 9).
  for (int j = 0; j < kActionSize; ++j) {
    const double speed = (j % 2 == 0) ? kSpeedHip : kSpeedKnee;
    bodies_->joints[j]->SetMotorSpeed(static_cast<float>(speed * Sign(action[j])));
    bodies_->joints[j]->SetMaxMotorTorque(
        static_cast<float>(kMotorsTorque * std::clamp(std::abs(action[j]), 0.0, 1.0)));
  }
  if (profile_ == nullptr) {
    world_->Step(kTimeStep, kVelocityIterations, kPositionIterations);
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    world_->Step(kTimeStep, kVelocityIterations, kPositionIterations);
    profile_->physics_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++profile_->physics_steps;
  }

  const BodyState hull = ReadBody(bodies_->hull);
  const Lidar lidar = CastLidar(*world_, bodies_->hull->GetPosition());
  StepResult r;
  r.obs = MakeObservation(hull, joint_states(), contacts_->shin_contact(), lidar);
  const RewardResult rr =
      ComputeReward(hull.x, hull.angle, action, contacts_->game_over(), prev_shaping_);
  r.reward = rr.reward;
  r.terminated = rr.terminated;
  return r;
}

bool BipedalWalker::game_over() const { return contacts_->game_over(); }
std::array<bool, 2> BipedalWalker::shin_contact() const { return contacts_->shin_contact(); }
bool BipedalWalker::hull_awake() const { return bodies_->hull->IsAwake(); }

std::array<BodyState, 5> BipedalWalker::body_states() const {
  return {ReadBody(bodies_->hull), ReadBody(bodies_->legs[0]), ReadBody(bodies_->legs[1]),
          ReadBody(bodies_->legs[2]), ReadBody(bodies_->legs[3])};
}

std::array<JointState, 4> BipedalWalker::joint_states() const {
  std::array<JointState, 4> out{};
  for (int j = 0; j < 4; ++j) {
    out[j] = JointState{bodies_->joints[j]->GetJointAngle(), bodies_->joints[j]->GetJointSpeed()};
  }
  return out;
}

Lidar BipedalWalker::CastLidarFrom(float x, float y) const {
  return CastLidar(*world_, b2Vec2(x, y));
}

}  // namespace strider::env
