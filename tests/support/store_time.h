// Time stamps for the job-store suites: `s` seconds after a fixed instant, in the
// store's fixed-width UTC format (so that they also sort as text).
#pragma once

#include <cstdio>
#include <string>

namespace icedem::test {

inline std::string at(int s) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "2026-12-13T%02d:%02d:%02d.000Z", s / 3600 % 24, s / 60 % 60,
                s % 60);
  return buf;
}

}  // namespace icedem::test
