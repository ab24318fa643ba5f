#pragma once
// Errors of the core: every failure is an exception with context; nothing ends the process.
#include <sstream>
#include <stdexcept>
#include <string>

namespace hemo {

// Any error the core reports to a script or the REPL.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// A run stopped on request (Ctrl-C); the simulation state is intact.
class Interrupted : public Error {
 public:
  explicit Interrupted(const std::string& what) : Error(what) {}
};

// A run stopped by a numerical blow-up; the simulation is back at the last good step.
class BlowUp : public Error {
 public:
  explicit BlowUp(const std::string& what) : Error(what) {}
};

// Builds a message from streamable parts: fail("particle ", i, " has NaN").
template <typename... Parts>
std::string message(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

template <typename... Parts>
[[noreturn]] void fail(const Parts&... parts) {
  throw Error(message(parts...));
}

}  // namespace hemo
