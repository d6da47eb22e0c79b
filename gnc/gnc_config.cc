#include "gnc/gnc_config.h"

#include <stdexcept>

namespace ridgeline::gnc {

FieldErrors HeightControlConfig::Validate() const {
  FieldErrors errors;
  if (controller != "pid" && controller != "cascade") {
    errors.push_back({"controller", "expected \"pid\" or \"cascade\", found \"" + controller + "\""});
  }
  RequirePositive("thrust_gain_n", thrust_gain_n, &errors);
  AppendNested("pid", pid.Validate(), &errors);
  AppendNested("cascade", cascade.Validate(), &errors);
  return errors;
}

FieldErrors EstimatorConfig::Validate() const {
  FieldErrors errors;
  if (name != "paper_ekf") {
    errors.push_back({"name", "expected \"paper_ekf\", found \"" + name + "\""});
  }
  AppendNested("paper_ekf", paper_ekf.Validate(), &errors);
  return errors;
}

FieldErrors GncConfig::Validate() const {
  FieldErrors errors;
  AppendNested("height", height.Validate(), &errors);
  AppendNested("estimator", estimator.Validate(), &errors);
  AppendNested("attitude", attitude.Validate(), &errors);
  AppendNested("track", track.Validate(), &errors);
  return errors;
}

std::unique_ptr<HeightController> MakeHeightController(const HeightControlConfig& config,
                                                       const ThrustLimits& limits) {
  if (config.controller == "pid") return std::make_unique<SingleLoopHeightController>(config.pid, limits);
  if (config.controller == "cascade") return std::make_unique<CascadeHeightController>(config.cascade, limits);
  throw std::invalid_argument("unknown height controller \"" + config.controller + "\"");
}

}  // namespace ridgeline::gnc
