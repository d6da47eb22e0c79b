#pragma once
/// @file
/// Magnetometer aid source of `nav_ekf` (heading fusion, as EKF2's mag
/// heading mode): the body field rotated to the world by the estimate,
/// u = R m_b; innovation = (90 deg - declination) - atan2(u_y, u_x)
/// (magnetic north is world +y), H = [-u_z u_x / u_h^2, -u_z u_y / u_h^2, 1]
/// on dtheta with u_x, u_y taken along the expected direction,
/// R = heading_noise^2, innovation gate. Reset (yaw alignment): on the first
/// sample when the attitude came from the accelerometer, the attitude is
/// turned about world z onto the field.

#include <Eigen/Core>

#include "core/field_error.h"
#include "gnc/navigation_filter_core.h"
#include "vehicle/magnetometer.h"

namespace ridgeline::gnc {

struct MagnetometerAidConfig {
  double heading_noise_rad = 0.05;        ///< Magnetometer heading noise, 1 sigma (chosen) [rad].
  double heading_gate_sigma = 5.0;        ///< [sigma].
  double magnetic_declination_deg = 0.0;  ///< Field direction east of north (default field: 0) [deg].

  template <class Visitor>
  void VisitFields(Visitor& visitor) {
    visitor.Optional("heading_noise_rad", heading_noise_rad);
    visitor.Optional("heading_gate_sigma", heading_gate_sigma);
    visitor.Optional("magnetic_declination_deg", magnetic_declination_deg);
  }
  /// Errors keyed by the field names above.
  FieldErrors Validate() const;
};

/// Heading innovation and the horizontal part of its H (d heading / d dtheta_x, _y; 1 on dtheta_z).
struct HeadingObservation {
  double innovation = 0.0;  ///< Expected minus measured heading [rad].
  double variance = 0.0;    ///< R [rad^2].
  double hx = 0.0;          ///< [-].
  double hy = 0.0;          ///< [-].
};

class MagnetometerAidSource {
 public:
  explicit MagnetometerAidSource(const MagnetometerAidConfig& config) : config_(config) {}

  /// One sample: ignored before any attitude, rejected when the field has
  /// no horizontal part in the world, then Reset (heading not yet aligned)
  /// or Update and Fuse; publishes into `status`.
  void Control(const vehicle::MagnetometerSample& sample, NavigationFilterCore* core, AidSourceStatus* status) const;
  /// Observation of the world field `field_world` (u = R m_b) whose
  /// horizontal part has squared norm `horizontal2` > 0.
  HeadingObservation Update(const Eigen::Vector3d& field_world, double horizontal2) const;
  /// Gated scalar fusion of `observation`; true when fused.
  bool Fuse(const HeadingObservation& observation, NavigationFilterCore* core, AidSourceStatus* status) const;
  /// Yaw alignment by the innovation; the new yaw error is
  /// -(hx dtheta_x + hy dtheta_y) + noise, its covariance from the tilt's.
  /// Marks the heading aligned.
  static void Reset(const HeadingObservation& observation, NavigationFilterCore* core);

 private:
  MagnetometerAidConfig config_;
};

}  // namespace ridgeline::gnc
