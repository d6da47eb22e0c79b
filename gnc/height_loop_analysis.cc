#include "gnc/height_loop_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace ridgeline::gnc {
namespace {

constexpr double kPi = std::numbers::pi;

double LargestRealPart(const Polynomial& p) {
  double largest = -std::numeric_limits<double>::infinity();
  for (const auto& root : Roots(p)) largest = std::max(largest, root.real());
  return largest;
}

TransferFunction ProportionalLoop(const TransferFunction& plant, double gain) {
  return CloseLoop(plant, TransferFunction{{gain}, {1.0}}, TransferFunction{{0.0}, {1.0}});
}

/// Decay ratio and peak times of the P-only loop's step response.
struct DecayMeasurement {
  bool oscillatory_and_stable = false;
  double decay_ratio = 0.0;
  double period_s = 0.0;
  double first_peak_time_s = 0.0;
};

DecayMeasurement MeasureDecay(const TransferFunction& plant, double gain) {
  DecayMeasurement measurement;
  const TransferFunction closed = ProportionalLoop(plant, gain);
  const auto poles = closed.Poles();
  double least_damped_frequency = 0.0, least_damped_real = -std::numeric_limits<double>::infinity();
  for (const auto& pole : poles) {
    if (pole.real() >= 0.0) return measurement;
    if (std::abs(pole.imag()) > 1e-9 && pole.real() > least_damped_real) {
      least_damped_real = pole.real();
      least_damped_frequency = std::abs(pole.imag());
    }
  }
  if (least_damped_frequency == 0.0) {
    measurement.oscillatory_and_stable = true;  // stable, no oscillation: decay ratio 0
    return measurement;
  }
  // Enough time for the first two peaks and the slow poles' creep.
  const double duration = 6.0 * 2.0 * kPi / least_damped_frequency;
  const StepResponseMetrics metrics = ComputeStepMetrics(ComputeStepResponse(closed, duration));
  measurement.oscillatory_and_stable = true;
  measurement.decay_ratio = metrics.decay_ratio;
  measurement.period_s = metrics.oscillation_period_s;
  measurement.first_peak_time_s = metrics.first_peak_time_s;
  return measurement;
}

PidGains Gains(double kp, double ti_s, double td_s) { return PidGains{kp, ti_s, td_s}; }

}  // namespace

FieldErrors VerticalPlantParameters::Validate() const {
  FieldErrors errors;
  RequirePositive("thrust_gain_n", thrust_gain_n, &errors);
  RequirePositive("mass_kg", mass_kg, &errors);
  RequirePositive("motor_time_constant_s", motor_time_constant_s, &errors);
  return errors;
}

TransferFunction VerticalPlantParameters::VelocityPlant() const {
  // (K/m) / (s (Tm s + 1)) = (K/(m Tm)) / (s^2 + s/Tm).
  return TransferFunction{{thrust_gain_n / (mass_kg * motor_time_constant_s)}, {0.0, 1.0 / motor_time_constant_s, 1.0}};
}

TransferFunction VerticalPlantParameters::HeightPlant() const {
  TransferFunction plant = VelocityPlant();
  plant.denominator = Multiply(plant.denominator, {0.0, 1.0});
  return plant;
}

DerivativeForm ParseDerivativeForm(const std::string& text) {
  if (text == "error") return DerivativeForm::kOnError;
  if (text == "measurement") return DerivativeForm::kOnMeasurement;
  throw std::invalid_argument("derivative form must be \"error\" or \"measurement\", found \"" + text + "\"");
}

const char* DerivativeFormName(DerivativeForm form) {
  return form == DerivativeForm::kOnError ? "error" : "measurement";
}

TuningLoop ParseTuningLoop(const std::string& text) {
  if (text == "single") return TuningLoop::kSingle;
  if (text == "inner") return TuningLoop::kInner;
  if (text == "outer") return TuningLoop::kOuter;
  throw std::invalid_argument("loop must be \"single\", \"inner\" or \"outer\", found \"" + text + "\"");
}

void PidTransferFunctions(const PidGains& gains, DerivativeForm form, double derivative_filter_s,
                          TransferFunction* forward, TransferFunction* feedback) {
  // Proportional + integral: Kp (Ti s + 1) / (Ti s), or Kp without integral.
  TransferFunction pi;
  if (gains.ti_s > 0.0) {
    pi = TransferFunction{{gains.kp, gains.kp * gains.ti_s}, {0.0, gains.ti_s}};
  } else {
    pi = TransferFunction{{gains.kp}, {1.0}};
  }
  // Derivative: Kp Td s / (Tf s + 1).
  const TransferFunction derivative{{0.0, gains.kp * gains.td_s}, {1.0, derivative_filter_s}};
  if (form == DerivativeForm::kOnMeasurement || gains.td_s == 0.0) {
    *forward = pi;
    *feedback = gains.td_s == 0.0 ? TransferFunction{{0.0}, {1.0}} : derivative;
    return;
  }
  forward->numerator =
      Add(Multiply(pi.numerator, derivative.denominator), Multiply(derivative.numerator, pi.denominator));
  forward->denominator = Multiply(pi.denominator, derivative.denominator);
  *feedback = TransferFunction{{0.0}, {1.0}};
}

TransferFunction SingleLoopClosedLoop(const VerticalPlantParameters& plant, const PidGains& gains, DerivativeForm form,
                                      double derivative_filter_s) {
  TransferFunction forward, feedback;
  PidTransferFunctions(gains, form, derivative_filter_s, &forward, &feedback);
  return CloseLoop(plant.HeightPlant(), forward, feedback);
}

TransferFunction CascadeInnerClosedLoop(const VerticalPlantParameters& plant, const PidGains& inner,
                                        DerivativeForm form, double derivative_filter_s) {
  TransferFunction forward, feedback;
  PidTransferFunctions(inner, form, derivative_filter_s, &forward, &feedback);
  return CloseLoop(plant.VelocityPlant(), forward, feedback);
}

TransferFunction CascadeClosedLoop(const VerticalPlantParameters& plant, const PidGains& inner, const PidGains& outer,
                                   DerivativeForm form, double derivative_filter_s) {
  TransferFunction outer_plant = CascadeInnerClosedLoop(plant, inner, form, derivative_filter_s);
  outer_plant.denominator = Multiply(outer_plant.denominator, {0.0, 1.0});
  TransferFunction forward, feedback;
  PidTransferFunctions(outer, form, derivative_filter_s, &forward, &feedback);
  return CloseLoop(outer_plant, forward, feedback);
}

TransferFunction TuningPlant(const VerticalPlantParameters& plant, TuningLoop loop, const PidGains& inner,
                             DerivativeForm form) {
  switch (loop) {
    case TuningLoop::kSingle:
      return plant.HeightPlant();
    case TuningLoop::kInner:
      return plant.VelocityPlant();
    case TuningLoop::kOuter: {
      TransferFunction outer_plant = CascadeInnerClosedLoop(plant, inner, form);
      outer_plant.denominator = Multiply(outer_plant.denominator, {0.0, 1.0});
      return outer_plant;
    }
  }
  throw std::invalid_argument("unknown tuning loop");
}

AttenuationTuning TuneByAttenuation(const TransferFunction& plant, double target_decay_ratio) {
  AttenuationTuning tuning;
  tuning.target_decay_ratio = target_decay_ratio;
  // Scan the gain upwards (the proportional band downwards) until the decay
  // ratio reaches the target; stop at the first loss of stability.
  // Gains 1e-7 x 1.25^k for k = 0..144 (the last 9.0e6: up to 1e7).
  constexpr double kLowest = 1e-7, kFactor = 1.25;
  constexpr int kSteps = 145;
  double below = 0.0, above = 0.0;
  bool any_stable = false;
  double gain = kLowest;
  for (int step = 0; step < kSteps; ++step, gain *= kFactor) {
    const DecayMeasurement m = MeasureDecay(plant, gain);
    if (!m.oscillatory_and_stable) {
      if (any_stable) {
        tuning.reason = "the P-only loop loses stability at K = " + FormatValue(gain) +
                        " before its decay ratio reaches " + FormatValue(target_decay_ratio);
        return tuning;
      }
      continue;
    }
    any_stable = true;
    if (m.decay_ratio >= target_decay_ratio) {
      above = gain;
      break;
    }
    below = gain;
  }
  if (!any_stable) {
    tuning.reason =
        "the P-only loop is unstable for every K in [1e-7, 1e7] (e.g. G_h = b / (s^2 (s + a)): "
        "characteristic s^3 + a s^2 + K b has no s term, unstable for all K > 0 by Routh), "
        "so no decay ratio exists";
    return tuning;
  }
  if (above == 0.0) {
    tuning.reason =
        "the decay ratio of the P-only loop stays below " + FormatValue(target_decay_ratio) + " for every K up to 1e7";
    return tuning;
  }
  if (below == 0.0) below = above / kFactor;
  // Bisection on log K: decay ratio rises with K across the bracket.
  for (int i = 0; i < 60 && above / below > 1.0 + 1e-7; ++i) {
    const double middle = std::sqrt(below * above);
    const DecayMeasurement m = MeasureDecay(plant, middle);
    if (m.oscillatory_and_stable && m.decay_ratio < target_decay_ratio) {
      below = middle;
    } else {
      above = middle;
    }
  }
  const double ks = std::sqrt(below * above);
  const DecayMeasurement m = MeasureDecay(plant, ks);
  tuning.proportional_gain = ks;
  tuning.decay_ratio = m.decay_ratio;
  if (std::abs(m.decay_ratio - target_decay_ratio) > 0.05 * target_decay_ratio) {
    const DecayMeasurement low = MeasureDecay(plant, below);
    const DecayMeasurement high = MeasureDecay(plant, above);
    tuning.reason = "the decay ratio of the P-only loop jumps from " + FormatValue(low.decay_ratio) +
                    " at K = " + FormatValue(below) + " to " + FormatValue(high.decay_ratio) +
                    " at K = " + FormatValue(above) + " (a new excursion above the final value appears): no K gives " +
                    FormatValue(target_decay_ratio) + " within 5%";
    return tuning;
  }
  ApplyAttenuationRules(ks, m.decay_ratio, m.period_s, m.first_peak_time_s, &tuning);
  return tuning;
}

ZieglerNicholsTuning TuneByZieglerNichols(const TransferFunction& plant) {
  ZieglerNicholsTuning tuning;
  const auto characteristic = [&plant](double gain) { return Add(plant.denominator, Scale(plant.numerator, gain)); };
  // Gains 1e-7 x 1.25^k for k = 0..144 (the last 9.0e6: up to 1e7).
  constexpr double kLowest = 1e-7, kFactor = 1.25;
  constexpr int kSteps = 145;
  double stable_gain = 0.0, unstable_gain = 0.0;
  double gain = kLowest;
  for (int step = 0; step < kSteps; ++step, gain *= kFactor) {
    if (LargestRealPart(characteristic(gain)) < 0.0) {
      stable_gain = gain;
    } else if (stable_gain > 0.0) {
      unstable_gain = gain;
      break;
    }
  }
  if (stable_gain == 0.0) {
    tuning.reason =
        "the P-only loop is unstable for every K in [1e-7, 1e7]: no ultimate gain "
        "(K_u = 0; e.g. G_h's s^3 + a s^2 + K b)";
    return tuning;
  }
  if (unstable_gain == 0.0) {
    tuning.reason =
        "the P-only loop is stable for every K in [1e-7, 1e7]: no finite ultimate gain "
        "(e.g. G_v's s^2 + a s + K b; phase never reaches -180 degrees)";
    return tuning;
  }
  for (int i = 0; i < 80 && unstable_gain / stable_gain > 1.0 + 1e-10; ++i) {
    const double middle = std::sqrt(stable_gain * unstable_gain);
    (LargestRealPart(characteristic(middle)) < 0.0 ? stable_gain : unstable_gain) = middle;
  }
  const double ku = std::sqrt(stable_gain * unstable_gain);
  double omega = 0.0, closest = std::numeric_limits<double>::infinity();
  for (const auto& root : Roots(characteristic(ku))) {
    if (std::abs(root.real()) < closest && std::abs(root.imag()) > 0.0) {
      closest = std::abs(root.real());
      omega = std::abs(root.imag());
    }
  }
  if (omega == 0.0) {
    tuning.reason = "the loop loses stability through a real pole: no oscillation period";
    return tuning;
  }
  ApplyZieglerNicholsRules(ku, 2.0 * kPi / omega, &tuning);
  return tuning;
}

void ApplyAttenuationRules(double proportional_gain, double decay_ratio, double period_s, double first_peak_time_s,
                           AttenuationTuning* tuning) {
  const double ks = proportional_gain;
  tuning->found = true;
  tuning->proportional_gain = ks;
  tuning->decay_ratio = decay_ratio;
  tuning->period_s = period_s;
  tuning->first_peak_time_s = first_peak_time_s;
  // Table 2 (delta = 1/K): P delta_s; PI 1.2 delta_s; PID 0.8 delta_s.
  tuning->p = Gains(ks, 0.0, 0.0);
  tuning->pi = Gains(ks / 1.2, 0.5 * period_s, 0.0);
  tuning->pid = Gains(ks / 0.8, 0.3 * period_s, 0.1 * period_s);
  tuning->pi_from_rise = Gains(ks / 1.2, 2.0 * first_peak_time_s, 0.0);
  tuning->pid_from_rise = Gains(ks / 0.8, 1.2 * first_peak_time_s, 0.4 * first_peak_time_s);
}

void ApplyZieglerNicholsRules(double ultimate_gain, double ultimate_period_s, ZieglerNicholsTuning* tuning) {
  const double ku = ultimate_gain, tu = ultimate_period_s;
  tuning->found = true;
  tuning->ultimate_gain = ku;
  tuning->ultimate_period_s = tu;
  tuning->p = Gains(0.5 * ku, 0.0, 0.0);
  tuning->pi = Gains(0.45 * ku, tu / 1.2, 0.0);
  tuning->pid = Gains(0.6 * ku, 0.5 * tu, 0.125 * tu);
}

}  // namespace ridgeline::gnc
