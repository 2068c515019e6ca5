#include "app/commands.h"
namespace strider::app {
void RegisterParity(CLI::App&) {}
}  // namespace strider::app
