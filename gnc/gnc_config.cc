#include "gnc/gnc_config.h"

#include <stdexcept>

namespace ridgeline::gnc {

FieldErrors HeightControlConfig::Validate() const {
  FieldErrors errors;
  if (controller != "pid" && controller != "cascade" && controller != "autopilot") {
    errors.push_back({"controller", "expected \"pid\", \"cascade\" or \"autopilot\", found \"" + controller + "\""});
  }
  RequirePositive("thrust_gain_n", thrust_gain_n, &errors);
  AppendNested("pid", pid.Validate(), &errors);
  AppendNested("cascade", cascade.Validate(), &errors);
  AppendNested("autopilot", autopilot.Validate(), &errors);
  AppendNested("setpoint", setpoint.Validate(), &errors);
  return errors;
}

FieldErrors EstimatorConfig::Validate() const {
  FieldErrors errors;
  if (name != "paper_ekf" && name != "raw_range" && name != "nav_ekf") {
    errors.push_back({"name", "expected \"paper_ekf\", \"raw_range\" or \"nav_ekf\", found \"" + name + "\""});
  }
  AppendNested("paper_ekf", paper_ekf.Validate(), &errors);
  AppendNested("raw_range", raw_range.Validate(), &errors);
  AppendNested("nav_ekf", nav_ekf.Validate(), &errors);
  return errors;
}

FieldErrors GncConfig::Validate() const {
  FieldErrors errors;
  AppendNested("height", height.Validate(), &errors);
  AppendNested("estimator", estimator.Validate(), &errors);
  AppendNested("attitude", attitude.Validate(), &errors);
  AppendNested("track", track.Validate(), &errors);
  AppendNested("mixer", mixer.Validate(), &errors);
  return errors;
}

std::unique_ptr<HeightController> MakeHeightController(const HeightControlConfig& config, const ThrustLimits& limits,
                                                       double gravity_m_s2) {
  if (config.controller == "pid") return std::make_unique<SingleLoopHeightController>(config.pid, limits);
  if (config.controller == "cascade") return std::make_unique<CascadeHeightController>(config.cascade, limits);
  if (config.controller == "autopilot") {
    return std::make_unique<AutopilotHeightController>(config.autopilot, limits, gravity_m_s2);
  }
  throw std::invalid_argument("unknown height controller \"" + config.controller + "\"");
}

std::unique_ptr<StateEstimator> MakeStateEstimator(const EstimatorConfig& config, double gravity_m_s2) {
  if (config.name == "paper_ekf") return std::make_unique<PaperVerticalVelocityEkf>(config.paper_ekf, gravity_m_s2);
  if (config.name == "raw_range") return std::make_unique<RawRangeEstimator>(config.raw_range);
  if (config.name == "nav_ekf") return std::make_unique<NavigationEkf>(config.nav_ekf, gravity_m_s2);
  throw std::invalid_argument("unknown estimator \"" + config.name + "\"");
}

}  // namespace ridgeline::gnc
