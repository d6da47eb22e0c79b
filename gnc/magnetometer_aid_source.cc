#include "gnc/magnetometer_aid_source.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace ridgeline::gnc {
namespace {

double WrapPi(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

}  // namespace

FieldErrors MagnetometerAidConfig::Validate() const {
  FieldErrors errors;
  RequirePositive("heading_noise_rad", heading_noise_rad, &errors);
  RequirePositive("heading_gate_sigma", heading_gate_sigma, &errors);
  RequireInRange("magnetic_declination_deg", magnetic_declination_deg, -180.0, 180.0, &errors);
  return errors;
}

void MagnetometerAidSource::Control(const vehicle::MagnetometerSample& sample, NavigationFilterCore* core,
                                    AidSourceStatus* status) const {
  // The field rotated to the world by the estimate must have a horizontal
  // part to give a heading.
  if (!core->attitude_initialised()) return;
  const Eigen::Vector3d u = core->rotation() * sample.field_body_gauss;
  const double horizontal2 = u.x() * u.x() + u.y() * u.y();
  if (!(horizontal2 > 1e-12)) {
    status->rejected = true;
    ++status->rejected_count;
    return;
  }
  const HeadingObservation observation = Update(u, horizontal2);
  if (!core->heading_aligned()) {
    Reset(observation, core);
    status->rejected = false;
    ++status->fused_count;
    return;
  }
  Fuse(observation, core, status);
}

HeadingObservation MagnetometerAidSource::Update(const Eigen::Vector3d& field_world, double horizontal2) const {
  const Eigen::Vector3d& u = field_world;
  // Heading of the field's horizontal part against magnetic north (world +y
  // turned east by the declination).
  const double expected = 0.5 * std::numbers::pi - config_.magnetic_declination_deg * std::numbers::pi / 180.0;
  HeadingObservation observation;
  observation.innovation = WrapPi(expected - std::atan2(u.y(), u.x()));
  observation.variance = config_.heading_noise_rad * config_.heading_noise_rad;
  // d(heading)/d(dtheta) = [-u_z u_x, -u_z u_y, u_h^2] / u_h^2, with u_x, u_y
  // those of the predicted field (horizontal part along magnetic north): the
  // measured ones carry the heading noise, and an H correlated with the
  // innovation would bias the tilt.
  const double horizontal = std::sqrt(horizontal2);
  observation.hx = -u.z() * std::cos(expected) / horizontal;
  observation.hy = -u.z() * std::sin(expected) / horizontal;
  return observation;
}

bool MagnetometerAidSource::Fuse(const HeadingObservation& observation, NavigationFilterCore* core,
                                 AidSourceStatus* status) const {
  using Core = NavigationFilterCore;
  const Core::Matrix& p = core->covariance();
  const double hx = observation.hx, hy = observation.hy;
  const Core::Vector ph = hx * p.col(Core::kAttitude) + hy * p.col(Core::kAttitude + 1) + p.col(Core::kYaw);
  const double hph = hx * ph[Core::kAttitude] + hy * ph[Core::kAttitude + 1] + ph[Core::kYaw];
  return core->FuseScalar(ph, hph, observation.innovation, observation.variance, config_.heading_gate_sigma, status);
}

void MagnetometerAidSource::Reset(const HeadingObservation& observation, NavigationFilterCore* core) {
  using Core = NavigationFilterCore;
  // Turn the attitude about world z onto the field.
  core->SetAttitude(Eigen::AngleAxisd(observation.innovation, Eigen::Vector3d::UnitZ()) * core->attitude());
  Core::Matrix& p = core->mutable_covariance();
  const double hx = observation.hx, hy = observation.hy;
  const Eigen::Matrix<double, 1, Core::kStates> row = -hx * p.row(Core::kAttitude) - hy * p.row(Core::kAttitude + 1);
  const double variance = hx * hx * p(Core::kAttitude, Core::kAttitude) +
                          2.0 * hx * hy * p(Core::kAttitude, Core::kAttitude + 1) +
                          hy * hy * p(Core::kAttitude + 1, Core::kAttitude + 1) + observation.variance;
  p.row(Core::kYaw) = row;
  p.col(Core::kYaw) = row.transpose();
  p(Core::kYaw, Core::kYaw) = variance;
  core->set_heading_aligned();
}

}  // namespace ridgeline::gnc
