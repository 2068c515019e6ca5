// Writing a CURVE key pair's two files (proto/curve_keys.h has their format,
// the reading and the checks), with the one atomic writer (atomic_file.h).
#pragma once

#include <string>

#include "base/status.h"
#include "proto/curve_keys.h"

namespace strider::run {

// Writes PREFIX.key (mode 0600) and PREFIX.pub (0644), each atomically.
// Refuses, before writing either, if one exists, unless `overwrite`.
Status SaveCurveKeyPair(const proto::CurveKeyPair& keys, const std::string& prefix, bool overwrite);

}  // namespace strider::run
