#include "api/field_errors.h"

namespace icedem::api {

std::string pointer_token(const std::string& key) {
  constexpr std::size_t kMaxKeyBytes = 64;
  bool plain = key.size() <= kMaxKeyBytes;
  for (const char ch : key) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) plain = false;
  }
  if (!plain) return excerpt(key, kMaxKeyBytes);
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace icedem::api
