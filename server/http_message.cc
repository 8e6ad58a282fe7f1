#include "server/http_message.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

namespace icedem::server {

namespace {

template <typename Pairs>
const std::string* find_value(const Pairs& pairs, std::string_view name, bool fold_case) {
  for (const auto& [key, value] : pairs) {
    if (fold_case ? iequals(key, name) : key == name) return &value;
  }
  return nullptr;
}

}  // namespace

void send_problem(HttpResponse& res, const api::Problem& p) {
  res.status = p.status;
  res.set_content(p.body(), api::kProblemContentType);
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool HttpRequest::has_header(std::string_view name) const {
  return find_value(headers, name, true) != nullptr;
}

std::string HttpRequest::get_header_value(std::string_view name) const {
  const std::string* v = find_value(headers, name, true);
  return v ? *v : std::string();
}

bool HttpRequest::has_param(std::string_view name) const {
  return find_value(params, name, false) != nullptr;
}

std::string HttpRequest::get_param_value(std::string_view name) const {
  const std::string* v = find_value(params, name, false);
  return v ? *v : std::string();
}

void HttpResponse::set_header(std::string_view name, std::string_view value) {
  std::string clean;
  clean.reserve(value.size());
  for (char c : value) {
    if (c != '\r' && c != '\n' && c != '\0') clean += c;
  }
  for (auto& [key, v] : headers) {
    if (iequals(key, name)) {
      v = std::move(clean);
      return;
    }
  }
  headers.emplace_back(std::string(name), std::move(clean));
}

bool HttpResponse::has_header(std::string_view name) const {
  return find_value(headers, name, true) != nullptr;
}

std::string HttpResponse::get_header_value(std::string_view name) const {
  const std::string* v = find_value(headers, name, true);
  return v ? *v : std::string();
}

void HttpResponse::remove_header(std::string_view name) {
  headers.erase(std::remove_if(headers.begin(), headers.end(),
                               [&](const auto& h) { return iequals(h.first, name); }),
                headers.end());
}

void HttpResponse::set_content(std::string content, std::string_view content_type) {
  body = std::move(content);
  set_header("Content-Type", content_type);
}

void HttpResponse::set_content(const char* data, size_t size, std::string_view content_type) {
  set_content(std::string(data, size), content_type);
}

std::string body_etag(std::string_view body) {
  // FNV-1a, 64 bits, plus the length: the bodies tagged never change, so the tag only
  // has to tell this body from another version of the same URL's answer.
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, "\"%016llx-%zx\"", static_cast<unsigned long long>(h),
                body.size());
  return buf;
}

}  // namespace icedem::server
