// The web page of clients/web/index.html, embedded at build time (server/CMakeLists.txt
// turns the file into web_page_data.cc), so the `icedem` executable serves it at "/"
// with no file to install next to it.
#pragma once

#include <string_view>

namespace icedem::server {

// The page's HTML, UTF-8. Static storage; thread safe.
std::string_view web_page_html();

}  // namespace icedem::server
