#include "server/web_page.h"

#include <openssl/evp.h>

#include "server/auth.h"

namespace icedem::server {

std::string_view web_page_script() {
  const std::string_view page = web_page_html();
  static constexpr std::string_view kOpen = "<script>", kClose = "</script>";
  const size_t open = page.find(kOpen);
  if (open == std::string_view::npos) return {};
  const size_t begin = open + kOpen.size();
  const size_t end = page.find(kClose, begin);
  return end == std::string_view::npos ? std::string_view{} : page.substr(begin, end - begin);
}

std::string csp_sha256_source(std::string_view script) {
  const Authenticator::Digest digest = sha256(script);
  // 32 bytes are 44 base64 characters (with one '='), plus the terminating NUL that
  // EVP_EncodeBlock writes.
  unsigned char encoded[4 * ((sizeof digest + 2) / 3) + 1] = {};
  const int n = EVP_EncodeBlock(encoded, digest.data(), static_cast<int>(digest.size()));
  return "'sha256-" + std::string(reinterpret_cast<const char*>(encoded), n > 0 ? n : 0) + "'";
}

const std::string& web_page_csp() {
  static const std::string csp =
      "default-src 'none'; script-src " + csp_sha256_source(web_page_script()) +
      "; style-src 'unsafe-inline'; connect-src 'self'; img-src 'self' data: blob:; "
      "frame-ancestors 'none'; base-uri 'none'; form-action 'none'";
  return csp;
}

}  // namespace icedem::server
