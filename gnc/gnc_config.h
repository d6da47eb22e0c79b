#pragma once
/// @file
/// Selection and configuration of the whole GNC stack of one flight.

#include <memory>
#include <string>

#include "gnc/attitude_controller.h"
#include "gnc/autopilot_height_controller.h"
#include "gnc/cascade_height_controller.h"
#include "gnc/control_allocator.h"
#include "gnc/height_controller.h"
#include "gnc/height_setpoint_generator.h"
#include "gnc/navigation_ekf.h"
#include "gnc/paper_vertical_velocity_ekf.h"
#include "gnc/raw_range_estimator.h"
#include "gnc/single_loop_height_controller.h"
#include "gnc/state_estimator.h"
#include "gnc/track_controller.h"

namespace ridgeline::gnc {

/// Height controller selection; `controller` names one of the sections.
struct HeightControlConfig {
  std::string controller = "cascade";  ///< "pid", "cascade" or "autopilot".
  double thrust_gain_n = 1542.0;       ///< K of G_v(s): thrust per unit u (paper Table 4) [N].
  SingleLoopHeightConfig pid;          ///< Used when controller == "pid".
  CascadeHeightConfig cascade;         ///< Used when controller == "cascade".
  AutopilotHeightConfig autopilot;     ///< Used when controller == "autopilot".
  HeightSetpointConfig setpoint;       ///< Terrain-following setpoint mode and climb-rate limit.

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("controller", controller);
    visitor.Optional("thrust_gain_n", thrust_gain_n);
    visitor.Optional("pid", pid);
    visitor.Optional("cascade", cascade);
    visitor.Optional("autopilot", autopilot);
    visitor.Optional("setpoint", setpoint);
  }
  FieldErrors Validate() const;
};

/// Estimator selection; `name` names one of the sections.
struct EstimatorConfig {
  std::string name = "paper_ekf";  ///< "paper_ekf", "raw_range" or "nav_ekf".
  PaperEkfConfig paper_ekf;        ///< Used when name == "paper_ekf".
  RawRangeConfig raw_range;        ///< Used when name == "raw_range".
  NavigationEkfConfig nav_ekf;     ///< Used when name == "nav_ekf".

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("name", name);
    visitor.Optional("paper_ekf", paper_ekf);
    visitor.Optional("raw_range", raw_range);
    visitor.Optional("nav_ekf", nav_ekf);
  }
  FieldErrors Validate() const;
};

struct GncConfig {
  HeightControlConfig height;
  EstimatorConfig estimator;
  AttitudeControllerConfig attitude;
  TrackControllerConfig track;
  MixerConfig mixer;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("height", height);
    visitor.Optional("estimator", estimator);
    visitor.Optional("attitude", attitude);
    visitor.Optional("track", track);
    visitor.Optional("mixer", mixer);
  }
  FieldErrors Validate() const;
};

/// Builds the height controller `config.controller` names; the caller owns it.
/// @throws std::invalid_argument for an unknown controller name.
std::unique_ptr<HeightController> MakeHeightController(const HeightControlConfig& config, const ThrustLimits& limits,
                                                       double gravity_m_s2 = 9.81);

/// Builds the estimator `config.name` names; the caller owns it.
/// @throws std::invalid_argument for an unknown estimator name.
std::unique_ptr<StateEstimator> MakeStateEstimator(const EstimatorConfig& config, double gravity_m_s2);

}  // namespace ridgeline::gnc
