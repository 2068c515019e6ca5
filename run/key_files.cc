#include "run/key_files.h"

#include <filesystem>

#include "run/atomic_file.h"

namespace strider::run {

Status SaveCurveKeyPair(const proto::CurveKeyPair& keys, const std::string& prefix,
                        bool overwrite) {
  if (Status s = proto::ValidateZ85Key(keys.public_key, "public key"); !s.ok()) return s;
  if (Status s = proto::ValidateZ85Key(keys.secret_key, "secret key"); !s.ok()) return s;
  if (!overwrite) {  // check both before writing either
    std::error_code ec;
    for (const char* ext : {".key", ".pub"}) {
      if (std::filesystem::exists(prefix + ext, ec)) {
        return Status::InvalidArgument(prefix + ext +
                                       " exists; remove it or pick another --out (keys are never "
                                       "overwritten silently)");
      }
    }
  }
  if (Status s = WriteFileAtomically(prefix + ".key", proto::KeyPairFileText(keys), {.mode = 0600});
      !s.ok()) {
    return s;
  }
  return WriteFileAtomically(prefix + ".pub", proto::PublicKeyFileText(keys.public_key),
                             {.mode = 0644});
}

}  // namespace strider::run
