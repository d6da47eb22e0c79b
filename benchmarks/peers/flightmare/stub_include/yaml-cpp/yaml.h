// Stand-in for yaml-cpp's <yaml-cpp/yaml.h>. It is needed only where
// libyaml-cpp-dev is not installed; compare.sh always builds with it, so every
// machine compiles the same code. Flightmare uses yaml-cpp only to load
// parameters from a config file (Quadrotor(const std::string&),
// QuadrotorDynamics::updateParams, ParameterBase); none of that is on the path of
// Quadrotor::run(cmd, dt), so this header replaces nothing the benchmark times.
// Every operation that would read YAML throws, so a silently wrong value is
// impossible: the benchmark uses the default-constructed dynamics.
#pragma once
#include <stdexcept>
#include <string>

namespace YAML {
class Node {
 public:
  Node() = default;
  explicit Node(const std::string&) {}
  Node operator[](const char*) const { Fail(); }
  Node operator[](const std::string&) const { Fail(); }
  explicit operator bool() const { Fail(); }
  template <typename T>
  T as() const {
    Fail();
  }

 private:
  [[noreturn]] static void Fail() {
    throw std::runtime_error("yaml-cpp stand-in: YAML parsing is not available in this build");
  }
};
inline Node LoadFile(const std::string&) {
  throw std::runtime_error("yaml-cpp stand-in: YAML::LoadFile is not available in this build");
}
}  // namespace YAML
