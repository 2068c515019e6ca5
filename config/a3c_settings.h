// Every key of an A3C run's configuration (config/a3c_config.h), as one
// table (config/settings.h): in the order a saved config.toml has them, with
// the field numbers of wire::A3cConfigMsg.
#pragma once

#include "config/a3c_config.h"
#include "config/settings.h"

namespace strider::config {

const Settings<A3cConfig>& A3cSettings();

}  // namespace strider::config
