#include "gnc/gnc_config.h"

#include <array>
#include <stdexcept>
#include <string>

namespace ridgeline::gnc {
namespace {

/// One selectable height controller: its config section's validation and its factory.
struct HeightControllerEntry {
  HeightControllerKind kind;
  FieldErrors (*validate)(const HeightControlConfig& config);
  std::unique_ptr<HeightController> (*make)(const HeightControlConfig& config, const ThrustLimits& limits,
                                            double gravity_m_s2);
};

/// The height controller registry, in EnumNames(HeightControllerKind) order.
const std::array<HeightControllerEntry, 3> kHeightControllers = {{
    {HeightControllerKind::kPid, [](const HeightControlConfig& c) { return c.pid.Validate(); },
     [](const HeightControlConfig& c, const ThrustLimits& limits, double) -> std::unique_ptr<HeightController> {
       return std::make_unique<SingleLoopHeightController>(c.pid, limits);
     }},
    {HeightControllerKind::kCascade, [](const HeightControlConfig& c) { return c.cascade.Validate(); },
     [](const HeightControlConfig& c, const ThrustLimits& limits, double) -> std::unique_ptr<HeightController> {
       return std::make_unique<CascadeHeightController>(c.cascade, limits);
     }},
    {HeightControllerKind::kAutopilot, [](const HeightControlConfig& c) { return c.autopilot.Validate(); },
     [](const HeightControlConfig& c, const ThrustLimits& limits,
        double gravity_m_s2) -> std::unique_ptr<HeightController> {
       return std::make_unique<AutopilotHeightController>(c.autopilot, limits, gravity_m_s2);
     }},
}};

/// One selectable estimator: its config section's validation and its factory.
struct EstimatorEntry {
  EstimatorKind kind;
  FieldErrors (*validate)(const EstimatorConfig& config);
  std::unique_ptr<StateEstimator> (*make)(const EstimatorConfig& config, double gravity_m_s2);
};

/// The estimator registry, in EnumNames(EstimatorKind) order.
const std::array<EstimatorEntry, 3> kEstimators = {{
    {EstimatorKind::kPaperEkf, [](const EstimatorConfig& c) { return c.paper_ekf.Validate(); },
     [](const EstimatorConfig& c, double gravity_m_s2) -> std::unique_ptr<StateEstimator> {
       return std::make_unique<PaperVerticalVelocityEkf>(c.paper_ekf, gravity_m_s2);
     }},
    {EstimatorKind::kRawRange, [](const EstimatorConfig& c) { return c.raw_range.Validate(); },
     [](const EstimatorConfig& c, double) -> std::unique_ptr<StateEstimator> {
       return std::make_unique<RawRangeEstimator>(c.raw_range);
     }},
    {EstimatorKind::kNavEkf, [](const EstimatorConfig& c) { return c.nav_ekf.Validate(); },
     [](const EstimatorConfig& c, double gravity_m_s2) -> std::unique_ptr<StateEstimator> {
       return std::make_unique<NavigationEkf>(c.nav_ekf, gravity_m_s2);
     }},
}};

}  // namespace

FieldErrors HeightControlConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("thrust_gain_n", thrust_gain_n, &errors);
  for (const HeightControllerEntry& entry : kHeightControllers) {
    AppendNested(std::string(EnumName(entry.kind)), entry.validate(*this), &errors);
  }
  AppendNested("setpoint", setpoint.Validate(), &errors);
  return errors;
}

FieldErrors EstimatorConfig::Validate() const {
  FieldErrors errors;
  for (const EstimatorEntry& entry : kEstimators) {
    AppendNested(std::string(EnumName(entry.kind)), entry.validate(*this), &errors);
  }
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
  for (const HeightControllerEntry& entry : kHeightControllers) {
    if (entry.kind == config.controller) return entry.make(config, limits, gravity_m_s2);
  }
  throw std::invalid_argument("height controller kind without a registry entry");
}

std::unique_ptr<StateEstimator> MakeStateEstimator(const EstimatorConfig& config, double gravity_m_s2) {
  for (const EstimatorEntry& entry : kEstimators) {
    if (entry.kind == config.name) return entry.make(config, gravity_m_s2);
  }
  throw std::invalid_argument("estimator kind without a registry entry");
}

}  // namespace ridgeline::gnc
