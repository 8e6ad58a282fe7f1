// The web page of clients/web/index.html, embedded at build time (server/CMakeLists.txt
// turns the file into web_page_data.cc), so the `icedem` executable serves it at "/"
// with no file to install next to it.
#pragma once

#include <string>
#include <string_view>

namespace icedem::server {

// The page's HTML, UTF-8. Static storage; thread safe.
std::string_view web_page_html();

// The text of the page's one inline <script> (between <script> and </script>), the
// text its Content-Security-Policy hash is taken over.
std::string_view web_page_script();

// A CSP hash source for an inline script's text: "'sha256-<base64 of its SHA-256>'".
std::string csp_sha256_source(std::string_view script);

// The Content-Security-Policy the page is served with: only its own script (by hash)
// and inline style, requests to this origin, same-origin, data: and blob: images
// (with a token, frames are fetched with it and shown as blob: URLs), no framing, no
// forms, no <base>.
const std::string& web_page_csp();

}  // namespace icedem::server
