#include "parity/parity_episode.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <Box2D/Box2D.h>

#include "env/bodies.h"
#include "env/scripted_policy.h"
#include "env/walker.h"
#include "parity/parity_box2d.h"
#include "parity/parity_rng.h"
#include "parity/parity_terrain.h"
#include "parity/parity_trajectory.h"

namespace strider::parity {
namespace {

constexpr const char* kBodyNames[5] = {"hull", "thigh_L", "shin_L", "thigh_R", "shin_R"};

// One step line's values (zeros where the line could not be read).
struct RecordedStep {
  env::Action action{};
  env::Observation obs{};
  float hull_x = 0;
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
};

// Our five walker bodies in the golden order.
std::array<const b2Body*, 5> WalkerBodyList(const env::BipedalWalker& walker) {
  const env::WalkerBodies& b = walker.bodies();
  return {b.hull, b.legs[0], b.legs[1], b.legs[2], b.legs[3]};
}

const char* BodyName(const env::BipedalWalker& walker, const b2Body* body) {
  const auto list = WalkerBodyList(walker);
  for (size_t k = 0; k < list.size(); ++k) {
    if (list[k] == body) return kBodyNames[k];
  }
  return "(not a walker body)";
}

env::BodyState ReadBodyState(const Field& f) {
  if (!f.ExpectSize(6)) return {};
  return env::BodyState{f[0].F32(), f[1].F32(), f[2].F32(), f[3].F32(), f[4].F32(), f[5].F32()};
}

std::array<env::JointState, 4> ReadJointStates(const Field& f) {
  std::array<env::JointState, 4> out{};
  if (!f.ExpectSize(4)) return out;
  for (size_t j = 0; j < 4; ++j) {
    if (f[j].ExpectSize(2)) out[j] = env::JointState{f[j][0].F32(), f[j][1].F32()};
  }
  return out;
}

env::Observation ReadObservation(const Field& f) {
  env::Observation o{};
  if (!f.ExpectSize(env::kObsSize)) return o;
  for (size_t k = 0; k < o.size(); ++k) o[k] = f[k].F32();
  return o;
}

env::Action ReadAction(const Field& f) {
  env::Action a{};
  if (!f.ExpectSize(env::kActionSize)) return a;
  for (size_t k = 0; k < a.size(); ++k) a[k] = f[k].F64();
  return a;
}

// The header of the case: seed, variant, policy, limits. False if unusable.
struct EpisodeHeader {
  uint64_t seed = 0;
  bool hardcore = false;
  std::string variant;
  std::string policy_name;
  std::optional<env::ScriptedPolicyKind> policy;
  int max_episode_steps = 0;
};

bool ReadHeader(const Field& reset, EpisodeHeader& h) {
  const size_t errors = reset.error_count();
  h.seed = reset["seed"].UInt();
  h.hardcore = reset["hardcore"].Bool();
  h.variant = reset.Has("variant") ? reset["variant"].Str() : (h.hardcore ? "hardcore" : "normal");
  h.policy_name = reset["policy"].Str();
  const int64_t max_steps = reset["max_episode_steps"].Int();
  if (reset.error_count() != errors) return false;
  if (max_steps < 1 || max_steps > 100000) {
    reset["max_episode_steps"].Error("must be in 1..100000, got " + std::to_string(max_steps));
    return false;
  }
  h.max_episode_steps = static_cast<int>(max_steps);
  h.policy = env::ParseScriptedPolicy(h.policy_name);
  if (!h.policy) {
    reset["policy"].Error("unknown policy '" + h.policy_name + "' (zero, random or heuristic)");
  }
  if (reset.Has("format_version") && reset["format_version"].Int() != 1) {
    reset["format_version"].Error("unsupported format version (this reader knows 1)");
  }
  return true;
}

// Terrain coordinates a world can be built from: finite (Field checks that)
// and within a generous box, so that a hostile file cannot overflow Box2D.
bool PlausibleTerrain(const env::Terrain& t, const Field& where) {
  auto ok = [](double v) { return std::abs(v) < 1e4; };
  bool good = std::all_of(t.x.begin(), t.x.end(), ok) && std::all_of(t.y.begin(), t.y.end(), ok);
  for (const env::Obstacle& o : t.obstacles) {
    for (const env::Point& p : o.vertices) good = good && ok(p.x) && ok(p.y);
  }
  if (!good) {
    where.Error("terrain coordinates beyond 1e4 m; refusing to build a world from them");
    return false;
  }
  // b2PolygonShape::Set needs a proper polygon (it asserts otherwise): the
  // float vertices at least 1 cm apart and a non-zero area.
  for (size_t k = 0; k < t.obstacles.size(); ++k) {
    const auto& v = t.obstacles[k].vertices;
    double area = 0, min_dist = 1e300;
    for (size_t a = 0; a < 4; ++a) {
      const size_t b = (a + 1) % 4;
      area += static_cast<double>(static_cast<float>(v[a].x)) * static_cast<float>(v[b].y) -
              static_cast<double>(static_cast<float>(v[b].x)) * static_cast<float>(v[a].y);
      for (size_t c = a + 1; c < 4; ++c) {
        min_dist = std::min(min_dist, std::hypot(v[a].x - v[c].x, v[a].y - v[c].y));
      }
    }
    if (std::abs(area) < 1e-4 || min_dist < 0.01) {
      where.Error("obstacle " + std::to_string(k) +
                  " is not a proper polygon (degenerate vertices); refusing to build it");
      return false;
    }
  }
  return true;
}

class EpisodeChecker {
 public:
  EpisodeChecker(const EpisodeLines& lines, CaseReport& report)
      : lines_(lines), report_(report), reset_(*lines.reset, report.input_errors) {}

  void Run();

 private:
  void CheckTerrainAndRng(const env::BipedalWalker& walker);
  void CheckBodies(const env::BipedalWalker& walker);
  void CheckJoints(const env::BipedalWalker& walker);
  void CheckPrestep(const env::BipedalWalker& walker);
  // Observation, reward, termination and actions from the recorded state
  // (fills recorded_), and the trajectory of `replay`, step by step.
  void CheckFormulas(env::ScriptedPolicy& policy, TrajectoryReplay& replay);
  void CheckEnd();

  const EpisodeLines& lines_;
  CaseReport& report_;
  Field reset_;
  EpisodeHeader header_;
  EpisodeMeasures measures_;
  std::vector<RecordedStep> recorded_;
};

void EpisodeChecker::Run() {
  report_.kind = "episode";
  if (!ReadHeader(reset_, header_)) {
    report_.label = "episode";
    return;
  }
  report_.label =
      header_.variant + "/" + header_.policy_name + " seed=" + std::to_string(header_.seed);
  measures_.variant = header_.variant;
  measures_.policy = header_.policy_name;
  measures_.seed = static_cast<int64_t>(header_.seed);
  // The group order is the order of the case line.
  for (const char* g : {"terrain", "rng", "bodies", "joints", "prestep", "trajectory", "formulas",
                        "policy", "end line"}) {
    report_.Group(g);
  }

  env::BipedalWalker walker(env::WalkerOptions{.hardcore = header_.hardcore,
                                               .max_episode_steps = header_.max_episode_steps});
  const env::Observation reset_obs = walker.Reset(header_.seed);
  CheckTerrainAndRng(walker);
  CheckBodies(walker);
  CheckJoints(walker);
  CheckPrestep(walker);

  TrajectoryReplay replay(walker, reset_obs, report_.Group("trajectory"));
  replay.CompareReset(reset_);
  env::ScriptedPolicy policy(header_.policy.value_or(env::ScriptedPolicyKind::kZero));
  policy.Reset(header_.seed);
  CheckFormulas(policy, replay);
  CheckEnd();
  measures_.trajectory = replay.measures();
  report_.episode = measures_;
}

void EpisodeChecker::CheckTerrainAndRng(const env::BipedalWalker& walker) {
  CheckGroup& g = report_.Group("terrain");
  const Field terrain = reset_["terrain"];
  const TerrainFixtures fixtures =
      ReadTerrainFixtures(walker.world(), walker.terrain().obstacles.size(), g);
  ExpectTerrain(g, walker.terrain(), fixtures, terrain);
  const Field force = reset_["init_force"];
  const double fx = walker.terrain().init_force_x;
  if (force["double"].ExpectSize(2)) {
    g.ExpectF64(fx, force["double"][0]);
    g.ExpectF64(0.0, force["double"][1]);
  }
  if (force.Has("f32") && force["f32"].ExpectSize(2)) {
    g.ExpectF32(static_cast<float>(fx), force["f32"][0]);
    g.ExpectF32(0.0f, force["f32"][1]);
  }

  // The walker's Generator is private: regenerate the same terrain with a trace.
  CheckGroup& r = report_.Group("rng");
  env::Generator rng(header_.seed);
  std::vector<env::RngCall> trace;
  const env::Terrain again = env::GenerateTerrain(rng, header_.hardcore, &trace);
  r.Expect(again.x == walker.terrain().x && again.y == walker.terrain().y &&
               again.init_force_x == walker.terrain().init_force_x,
           reset_.Where() + ": the walker's terrain differs from GenerateTerrain(seed)");
  if (terrain.Has("rng_trace")) ExpectRngTrace(r, trace, terrain["rng_trace"]);
  if (reset_.Has("rng_calls_in_reset")) {
    ExpectRngCallCounts(r, trace, reset_["rng_calls_in_reset"]);
  }
  ExpectPcgState(r, rng.state(), reset_["rng_state_after_reset"]);
}

void EpisodeChecker::CheckBodies(const env::BipedalWalker& walker) {
  CheckGroup& g = report_.Group("bodies");
  const auto& prestep = walker.prestep_states();
  const Field created = reset_["bodies_created"];
  if (created.ExpectSize(5)) {
    for (size_t k = 0; k < 5; ++k) {
      const Field b = created[k];
      g.ExpectStr(kBodyNames[k], b["name"]);
      // b2BodyDef values: doubles that Box2D rounds to float.
      ExpectVec2(g, b2Vec2(prestep[k].x, prestep[k].y), b["position"]);
      g.ExpectF32(prestep[k].angle, b["angle"]);
    }
  }
  const Field fixtures = reset_["body_fixtures_and_mass"];
  if (!fixtures.ExpectSize(5)) return;
  const auto bodies = WalkerBodyList(walker);
  for (size_t k = 0; k < 5; ++k) {
    const Field f = fixtures[k];
    const b2Body& body = *bodies[k];
    if (f.Has("name")) g.ExpectStr(kBodyNames[k], f["name"]);
    const b2Fixture* fixture = body.GetFixtureList();
    g.Expect(fixture != nullptr && fixture->GetNext() == nullptr,
             f.Where() + ": our " + kBodyNames[k] + " does not have exactly one fixture");
    if (fixture != nullptr) ExpectFixture(g, *fixture, f);
    // Box2D 2.3's mass data, bit for bit.
    g.ExpectF32(body.GetMass(), f["mass"]);
    g.ExpectF32(body.GetInertia(), f["inertia_about_origin"]);
    ExpectVec2(g, body.GetLocalCenter(), f["localCenter"]);
  }
}

void EpisodeChecker::CheckJoints(const env::BipedalWalker& walker) {
  CheckGroup& g = report_.Group("joints");
  const Field joints = reset_["joints"];
  if (!joints.ExpectSize(4)) return;
  for (size_t j = 0; j < 4; ++j) {
    const Field f = joints[j];
    // Non-const only because Box2D 2.4.1's GetBodyA/B are; nothing is changed.
    b2RevoluteJoint& joint = *walker.bodies().joints[j];
    if (f.Has("index")) g.ExpectInt(static_cast<int64_t>(j), f["index"]);
    g.ExpectStr(BodyName(walker, joint.GetBodyA()), f["bodyA"]);
    g.ExpectStr(BodyName(walker, joint.GetBodyB()), f["bodyB"]);
    ExpectVec2(g, joint.GetLocalAnchorA(), f["localAnchorA"]);
    ExpectVec2(g, joint.GetLocalAnchorB(), f["localAnchorB"]);
    g.ExpectF32(joint.GetReferenceAngle(), f["referenceAngle"]);
    g.ExpectF32(joint.GetLowerLimit(), f["lowerAngle"]);
    g.ExpectF32(joint.GetUpperLimit(), f["upperAngle"]);
    g.ExpectBool(joint.IsLimitEnabled(), f["enableLimit"]);
    g.ExpectBool(joint.IsMotorEnabled(), f["enableMotor"]);
    // After reset()'s internal zero-action step: speed 0, torque 0.
    if (f.Has("motorSpeed_after_reset")) {
      g.ExpectF32(joint.GetMotorSpeed(), f["motorSpeed_after_reset"]);
    }
    if (f.Has("maxMotorTorque_after_reset")) {
      g.ExpectF32(joint.GetMaxMotorTorque(), f["maxMotorTorque_after_reset"]);
    }
  }
}

void EpisodeChecker::CheckPrestep(const env::BipedalWalker& walker) {
  CheckGroup& g = report_.Group("prestep");
  const Field prestep = reset_["prestep_state"];
  if (prestep.ExpectSize(5)) {
    for (size_t k = 0; k < 5; ++k) ExpectBodyState(g, walker.prestep_states()[k], prestep[k]);
  }
  if (reset_.Has("prestep_action") && reset_["prestep_action"].ExpectSize(4)) {
    for (size_t k = 0; k < 4; ++k) g.ExpectF64(0.0, reset_["prestep_action"][k]);
  }
}

void EpisodeChecker::CheckFormulas(env::ScriptedPolicy& policy, TrajectoryReplay& replay) {
  CheckGroup& g = report_.Group("formulas");
  CheckGroup& p = report_.Group("policy");

  // Recorded state after reset.
  std::array<env::BodyState, 5> state_after_reset{};
  const Field state = reset_["state_after_reset"];
  if (state.ExpectSize(5)) {
    for (size_t k = 0; k < 5; ++k) state_after_reset[k] = ReadBodyState(state[k]);
  }
  const size_t errors_before_reset_obs = reset_.error_count();
  const env::Observation reset_obs = ReadObservation(reset_["obs"]);
  const bool reset_obs_ok = reset_.error_count() == errors_before_reset_obs;
  const std::array<env::JointState, 4> reset_joints =
      ReadJointStates(reset_["joint_state_after_reset"]);
  std::array<bool, 2> reset_contacts{};
  const Field contact = reset_["ground_contact_after_reset"];
  if (contact.ExpectSize(2)) reset_contacts = {contact[0].Bool(), contact[1].Bool()};
  const bool reset_game_over = reset_["game_over_after_reset"].Bool();
  if (reset_.Has("action_seed")) {
    p.ExpectInt(static_cast<int64_t>(env::kRandomPolicySeedOffset + header_.seed),
                reset_["action_seed"]);
  }

  // The world the lidar is cast in: built from the GOLDEN terrain, so that
  // these checks do not depend on our terrain generation. None if the golden
  // terrain is unusable (the input errors say why).
  const size_t errors_before_terrain = reset_.error_count();
  const env::Terrain golden_terrain = TerrainFromGolden(reset_["terrain"], header_.hardcore,
                                                        reset_["init_force"]["double"][0].F64());
  std::unique_ptr<env::BipedalWalker> world;
  if (reset_.error_count() == errors_before_terrain &&
      PlausibleTerrain(golden_terrain, reset_["terrain"])) {
    world = std::make_unique<env::BipedalWalker>(env::WalkerOptions{.hardcore = header_.hardcore});
    world->ResetWithTerrain(golden_terrain);
  }

  const env::BodyState& hull0 = state_after_reset[0];
  if (world != nullptr && reset_obs_ok) {
    const env::Observation obs = env::MakeObservation(hull0, reset_joints, reset_contacts,
                                                      world->CastLidarFrom(hull0.x, hull0.y));
    ExpectObservation(g, obs, reset_["obs"]);
  }
  // reset()'s internal step sets prev_shaping; the first reward is against it.
  std::optional<double> prev_shaping;
  env::ComputeReward(hull0.x, hull0.angle, env::Action{0, 0, 0, 0}, reset_game_over, prev_shaping);
  g.ExpectF64(*prev_shaping, reset_["prev_shaping_after_reset"]);
  {
    const size_t errors = reset_.error_count();
    const double golden = reset_["prev_shaping_after_reset"].F64();
    if (reset_.error_count() == errors) prev_shaping = golden;  // check steps independently
  }

  env::Observation prev_obs = reset_obs;
  for (size_t k = 0; k < lines_.steps.size(); ++k) {
    const Field step(*lines_.steps[k], report_.input_errors);
    const size_t errors = step.error_count();
    const int t = static_cast<int>(k + 1);
    g.ExpectInt(t, step["t"]);
    RecordedStep rec;
    rec.action = ReadAction(step["action"]);
    const bool action_ok = step.error_count() == errors;
    const env::BodyState hull = ReadBodyState(step["hull"]);
    const std::array<env::JointState, 4> joints = ReadJointStates(step["joints"]);
    const size_t errors_before_obs = step.error_count();
    rec.obs = ReadObservation(step["obs"]);
    const bool obs_ok = step.error_count() == errors_before_obs;
    rec.hull_x = hull.x;
    rec.reward = step["reward"].F64();
    rec.terminated = step["terminated"].Bool();
    rec.truncated = step["truncated"].Bool();
    const bool game_over = step["game_over"].Bool();
    const bool state_ok = step.error_count() == errors;
    if (action_ok) replay.Step(rec.action, step);

    if (world != nullptr && state_ok) {
      const std::array<bool, 2> contacts = {rec.obs[8] != 0.0f, rec.obs[13] != 0.0f};
      const env::Observation obs =
          env::MakeObservation(hull, joints, contacts, world->CastLidarFrom(hull.x, hull.y));
      ExpectObservation(g, obs, step["obs"]);
    }
    if (state_ok) {
      const env::RewardResult r =
          env::ComputeReward(hull.x, hull.angle, rec.action, game_over, prev_shaping);
      g.ExpectF64(r.reward, step["reward"]);
      g.ExpectBool(r.terminated, step["terminated"]);
      g.ExpectBool(t >= header_.max_episode_steps, step["truncated"]);
      if (world != nullptr) ++measures_.formula_steps;
    } else {
      prev_shaping = env::Shaping(hull.x, hull.angle);
    }

    // a_t = policy(obs_{t-1}); the policy ignores the reset observation.
    if (header_.policy) {
      const env::Action want = policy.Act(prev_obs);
      if (action_ok) {
        for (size_t i = 0; i < want.size(); ++i) p.ExpectF64(want[i], step["action"][i]);
      }
    }
    if (obs_ok) prev_obs = rec.obs;
    recorded_.push_back(rec);
  }
}

void EpisodeChecker::CheckEnd() {
  CheckGroup& g = report_.Group("end line");
  double ret = 0;  // the rewards summed in step order from 0.0, as the recorder did
  for (size_t k = 0; k < recorded_.size(); ++k) {
    const RecordedStep& s = recorded_[k];
    ret += s.reward;
    if (k + 1 < recorded_.size() && (s.terminated || s.truncated)) {
      g.Expect(false, lines_.steps[k]->file + ":" + std::to_string(lines_.steps[k]->number) +
                          ": the episode goes on after terminated or truncated");
    }
  }
  if (lines_.end == nullptr) {
    reset_.Error("the episode has no end line (the file ends, or a reset line comes, first)");
    return;
  }
  const Field end(*lines_.end, report_.input_errors);
  const bool terminated = !recorded_.empty() && recorded_.back().terminated;
  const bool truncated = !recorded_.empty() && recorded_.back().truncated;
  g.ExpectInt(static_cast<int64_t>(recorded_.size()), end["steps"]);
  g.ExpectF64(ret, end["return"]);
  g.ExpectBool(terminated, end["terminated"]);
  g.ExpectBool(truncated, end["truncated"]);
  if (!recorded_.empty()) g.ExpectF32(recorded_.back().hull_x, end["final_hull_x"]);
}

}  // namespace

void CheckEpisode(const EpisodeLines& lines, CaseReport& report) {
  EpisodeChecker(lines, report).Run();
}

}  // namespace strider::parity
