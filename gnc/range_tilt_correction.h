#pragma once
/// @file
/// How the flight loop turns a slant range into a clearance for the
/// estimators: the cosine h = range cos(tilt) is taken with.

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <utility>

namespace ridgeline::gnc {

/// The angle whose cosine corrects the range.
enum class RangeTiltCorrection {
  kBody,  ///< "body": body z against world z (the beam assumed along body -z; a pitched mount is ignored).
  kBeam,  ///< "beam": the beam axis itself (body attitude and mount pitch).
  kNone,  ///< "none": no correction, h = range.
};

constexpr std::array<std::pair<RangeTiltCorrection, std::string_view>, 3> EnumNames(RangeTiltCorrection /*unused*/) {
  return {{{RangeTiltCorrection::kBody, "body"},
           {RangeTiltCorrection::kBeam, "beam"},
           {RangeTiltCorrection::kNone, "none"}}};
}

/// cos of the correction angle [-]: kBody R(2,2) = body z . world z;
/// kBeam -(R a).z with `beam_axis_body` a the unit beam axis in the body
/// frame; kNone 1. `body_to_world` R is the attitude the estimator flies on.
inline double RangeCosTilt(RangeTiltCorrection correction, const Eigen::Matrix3d& body_to_world,
                           const Eigen::Vector3d& beam_axis_body) {
  switch (correction) {
    case RangeTiltCorrection::kBeam:
      return -body_to_world.row(2).dot(beam_axis_body);
    case RangeTiltCorrection::kNone:
      return 1.0;
    case RangeTiltCorrection::kBody:
      break;
  }
  return body_to_world(2, 2);
}

}  // namespace ridgeline::gnc
