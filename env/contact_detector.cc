#include "env/contact_detector.h"

namespace strider::env {

bool ContactDetector::Involves(const b2Contact* contact, const b2Body* body) {
  return contact->GetFixtureA()->GetBody() == body || contact->GetFixtureB()->GetBody() == body;
}

void ContactDetector::BeginContact(b2Contact* contact) {
  if (Involves(contact, hull_)) game_over_ = true;
  for (int k = 0; k < 2; ++k) {
    if (Involves(contact, shins_[k])) shin_contact_[k] = true;
  }
}

void ContactDetector::EndContact(b2Contact* contact) {
  for (int k = 0; k < 2; ++k) {
    if (Involves(contact, shins_[k])) shin_contact_[k] = false;
  }
}

}  // namespace strider::env
