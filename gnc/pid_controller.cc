#include "gnc/pid_controller.h"

#include <algorithm>

namespace ridgeline::gnc {

FieldErrors PidGains::Validate() const {
  FieldErrors errors;
  RequireNonNegative("kp", kp, &errors);
  RequireNonNegative("ti_s", ti_s, &errors);
  RequireNonNegative("td_s", td_s, &errors);
  return errors;
}

PidController::PidController(const PidGains& gains, double output_min, double output_max)
    : gains_(gains), output_min_(output_min), output_max_(output_max) {}

double PidController::integral_output() const { return gains_.ti_s > 0.0 ? gains_.kp * integral_ / gains_.ti_s : 0.0; }

void PidController::ResetIntegral(double integral_output) {
  integral_ = (gains_.ti_s > 0.0 && gains_.kp > 0.0) ? integral_output * gains_.ti_s / gains_.kp : 0.0;
}

double PidController::Update(double error, double measurement_rate, double dt_s) {
  const double proportional = gains_.kp * error;
  const double derivative = -gains_.kp * gains_.td_s * measurement_rate;
  double candidate_integral = integral_;
  if (gains_.ti_s > 0.0) candidate_integral += error * dt_s;
  const double integral_term = gains_.ti_s > 0.0 ? gains_.kp * candidate_integral / gains_.ti_s : 0.0;
  const double unclamped = proportional + integral_term + derivative;
  const bool above = unclamped > output_max_;
  const bool below = unclamped < output_min_;
  // Integrate only when that does not push further into saturation.
  if (!((above && error > 0.0) || (below && error < 0.0))) integral_ = candidate_integral;
  const double output = proportional + integral_output() + derivative;
  saturated_ = output > output_max_ || output < output_min_;
  return std::clamp(output, output_min_, output_max_);
}

}  // namespace ridgeline::gnc
