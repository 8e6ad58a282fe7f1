// Clock: the service's time source, behind an interface so that tests can control it.
// Thread safety: implementations must be callable from any thread.
#pragma once

#include <chrono>
#include <optional>
#include <string>

namespace icedem::server {

class Clock {
 public:
  virtual ~Clock() = default;
  // Wall-clock time, UTC.
  virtual std::chrono::system_clock::time_point now() = 0;
  // A monotonic time in seconds, for durations.
  virtual double monotonic_s() = 0;
};

class RealClock : public Clock {
 public:
  std::chrono::system_clock::time_point now() override { return std::chrono::system_clock::now(); }
  double monotonic_s() override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

// "2026-12-13T06:02:33.123Z": sorts as text in time order (the store compares leases so).
std::string iso8601(std::chrono::system_clock::time_point t);
// The seconds since the Unix epoch of a time stamp iso8601() made; nullopt for
// anything else.
std::optional<double> iso8601_seconds(const std::string& stamp);

}  // namespace icedem::server
