// The reference's ContactDetector (SEMANTICS.md section 8): any hull contact
// with terrain ends the episode; each shin carries one boolean ground flag set
// by BeginContact and cleared by EndContact of *any* of its contacts (not a
// count), so its value depends on the order of events within a step.
#pragma once

#include <array>

#include <Box2D/Box2D.h>

namespace strider::env {

class ContactDetector : public b2ContactListener {
 public:
  // The bodies are borrowed; they must outlive the listener's registration.
  ContactDetector(const b2Body* hull, const b2Body* shin_l, const b2Body* shin_r)
      : hull_(hull), shins_{shin_l, shin_r} {}

  void BeginContact(b2Contact* contact) override;
  void EndContact(b2Contact* contact) override;

  bool game_over() const { return game_over_; }
  const std::array<bool, 2>& shin_contact() const { return shin_contact_; }

 private:
  static bool Involves(const b2Contact* contact, const b2Body* body);
  const b2Body* hull_;
  std::array<const b2Body*, 2> shins_;
  bool game_over_ = false;
  std::array<bool, 2> shin_contact_{false, false};
};

}  // namespace strider::env
