#pragma once
/// @file
/// Selection and configuration of the whole GNC stack of one flight.

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "core/enum_names.h"
#include "gnc/attitude_controller.h"
#include "gnc/autopilot_height_controller.h"
#include "gnc/cascade_height_controller.h"
#include "gnc/control_allocator.h"
#include "gnc/height_controller.h"
#include "gnc/height_setpoint_generator.h"
#include "gnc/navigation_ekf.h"
#include "gnc/paper_vertical_velocity_ekf.h"
#include "gnc/range_tilt_correction.h"
#include "gnc/raw_range_estimator.h"
#include "gnc/single_loop_height_controller.h"
#include "gnc/state_estimator.h"
#include "gnc/track_controller.h"

namespace ridgeline::gnc {

/// The height controllers a spec can select.
enum class HeightControllerKind {
  kPid,        ///< "pid": single-loop height PID (SingleLoopHeightController).
  kCascade,    ///< "cascade": height loop around a vertical-velocity loop (CascadeHeightController).
  kAutopilot,  ///< "autopilot": PX4-style position/velocity/acceleration chain (AutopilotHeightController).
};

/// Spec names of HeightControllerKind, each also the name of its config section.
constexpr std::array<std::pair<HeightControllerKind, std::string_view>, 3> EnumNames(HeightControllerKind /*unused*/) {
  return {{{HeightControllerKind::kPid, "pid"},
           {HeightControllerKind::kCascade, "cascade"},
           {HeightControllerKind::kAutopilot, "autopilot"}}};
}

/// The state estimators a spec can select.
enum class EstimatorKind {
  kPaperEkf,  ///< "paper_ekf": the paper's vertical-velocity EKF (PaperVerticalVelocityEkf).
  kRawRange,  ///< "raw_range": tilt-corrected range, no filter (RawRangeEstimator).
  kNavEkf,    ///< "nav_ekf": the 16-state navigation EKF (NavigationEkf).
};

/// Spec names of EstimatorKind, each also the name of its config section.
constexpr std::array<std::pair<EstimatorKind, std::string_view>, 3> EnumNames(EstimatorKind /*unused*/) {
  return {{{EstimatorKind::kPaperEkf, "paper_ekf"},
           {EstimatorKind::kRawRange, "raw_range"},
           {EstimatorKind::kNavEkf, "nav_ekf"}}};
}

/// Height controller selection; `controller` names one of the sections.
struct HeightControlConfig {
  HeightControllerKind controller = HeightControllerKind::kCascade;  ///< The controller flown.
  double thrust_gain_n = 1542.0;    ///< K of G_v(s): thrust per unit u (paper Table 4) [N].
  SingleLoopHeightConfig pid;       ///< Used when controller is kPid.
  CascadeHeightConfig cascade;      ///< Used when controller is kCascade.
  AutopilotHeightConfig autopilot;  ///< Used when controller is kAutopilot.
  HeightSetpointConfig setpoint;    ///< Terrain-following setpoint mode and climb-rate limit.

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
  EstimatorKind name = EstimatorKind::kPaperEkf;  ///< The estimator flown.
  PaperEkfConfig paper_ekf;                       ///< Used when name is kPaperEkf.
  RawRangeConfig raw_range;                       ///< Used when name is kRawRange.
  NavigationEkfConfig nav_ekf;                    ///< Used when name is kNavEkf.
  /// Angle the range is corrected by before any estimator sees it.
  RangeTiltCorrection range_tilt_correction = RangeTiltCorrection::kBody;

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("name", name);
    visitor.OptionalOmittedAtDefault("range_tilt_correction", range_tilt_correction, RangeTiltCorrection::kBody);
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

/// Builds the height controller `config.controller` selects (the registry in
/// gnc_config.cc: kind -> config section -> factory); the caller owns it.
/// @throws std::invalid_argument for a kind the registry lacks (a programming error).
std::unique_ptr<HeightController> MakeHeightController(const HeightControlConfig& config, const ThrustLimits& limits,
                                                       double gravity_m_s2 = 9.81);

/// Builds the estimator `config.name` selects (the registry in gnc_config.cc);
/// the caller owns it.
/// @throws std::invalid_argument for a kind the registry lacks (a programming error).
std::unique_ptr<StateEstimator> MakeStateEstimator(const EstimatorConfig& config, double gravity_m_s2);

}  // namespace ridgeline::gnc
