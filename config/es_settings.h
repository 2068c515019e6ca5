// Every key of an ES run's configuration (config/es_config.h), as one table
// (config/settings.h): in the order a saved config.toml has them, with the
// field numbers of wire::EsConfigMsg.
#pragma once

#include "config/es_config.h"
#include "config/settings.h"

namespace strider::config {

const Settings<EsConfig>& EsSettings();

}  // namespace strider::config
