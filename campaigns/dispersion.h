#pragma once
/// @file
/// Dispersions: random values drawn per flight at dotted paths of the
/// resolved scenario.
///
/// Spec form (docs/campaign-spec.md), keyed by the dotted scenario path:
///   "dispersions": {
///     "mission.speed_m_s":       {"kind": "uniform", "low": 0.4, "high": 0.6},
///     "vehicle.mass_kg":         {"kind": "truncated_normal", "mean": 1.12,
///                                 "standard_deviation": 0.05, "low": 1.0, "high": 1.3},
///     "world.boxes.0.size_m.2":  {"kind": "choice", "values": [0.3, 0.48], "weights": [1, 3]},
///     "mission.heading_deg":     {"kind": "csv", "file": "headings.csv", "column": "deg"}
///   }
/// Every dispersion of flight k draws from its own stream
/// RandomStream(campaign seed, k, "dispersion.<path>"), so adding, removing
/// or reordering a dispersion changes no other value, and every variant flies
/// the same drawn values (common random numbers).

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "campaigns/spec_json.h"
#include "core/enum_names.h"

namespace ridgeline::campaigns {

/// Marginal law of a dispersion, named in the spec by its "kind".
enum class DispersionKind {
  kUniform,          ///< "uniform": U(low, high).
  kNormal,           ///< "normal": N(mean, standard_deviation^2).
  kTruncatedNormal,  ///< "truncated_normal": the normal restricted to [low, high].
  kLogUniform,       ///< "log_uniform": exp(U(ln low, ln high)).
  kIntegerUniform,   ///< "integer_uniform": equally likely integers low..high.
  kChoice,           ///< "choice": one of `values`, by `weights`.
  kCsv,              ///< "csv": a row of a CSV column.
};

/// Spec names of DispersionKind (core/enum_names.h).
constexpr std::array<std::pair<DispersionKind, std::string_view>, 7> EnumNames(DispersionKind /*unused*/) {
  return {{{DispersionKind::kUniform, "uniform"},
           {DispersionKind::kNormal, "normal"},
           {DispersionKind::kTruncatedNormal, "truncated_normal"},
           {DispersionKind::kLogUniform, "log_uniform"},
           {DispersionKind::kIntegerUniform, "integer_uniform"},
           {DispersionKind::kChoice, "choice"},
           {DispersionKind::kCsv, "csv"}}};
}

/// One dispersion, validated.
struct DispersionSpec {
  std::string path;                                ///< Dotted scenario path, e.g. "mission.speed_m_s".
  DispersionKind kind = DispersionKind::kUniform;  ///< Marginal law.
  double low = 0.0;   ///< Lower bound (uniform, truncated_normal, log_uniform, integer_uniform) [field unit].
  double high = 0.0;  ///< Upper bound, inclusive for integer_uniform [field unit].
  double mean = 0.0;  ///< Mean (normal, truncated_normal) [field unit].
  double standard_deviation = 0.0;     ///< Standard deviation (normal, truncated_normal) [field unit].
  std::vector<nlohmann::json> values;  ///< Candidates (choice) or the column's rows (csv).
  std::vector<double> weights;         ///< Relative weights of `values` (choice); empty = equal.
  std::string file;                    ///< CSV file as written in the spec (csv).
  std::string column;                  ///< CSV column name (csv).
  std::string pick = "flight";         ///< csv: "flight" (row = flight mod rows) or "random".
};

/// Dispersions drawn jointly through a Gaussian copula: the standard normals
/// z ~ N(0, I) of the group's stream "correlation.<path1>+<path2>+..." become
/// x = L z (L L^T = `correlation`), and member i takes its own marginal's
/// quantile at Phi(x_i) (normal members: mean + sd x_i exactly). Members
/// keep their marginal laws; their normal scores have correlation matrix
/// `correlation`. Members do not use their own streams.
struct CorrelationGroup {
  std::vector<std::string> paths;                ///< Member dispersion paths, as written.
  std::vector<std::vector<double>> correlation;  ///< Symmetric positive-definite, unit diagonal.
  std::vector<std::vector<double>> cholesky;     ///< Lower-triangular L of `correlation`.
};

/// Reads the "correlations" array (each {"paths": [...], "matrix": [[...]]})
/// against the parsed `dispersions`; problems under "/correlations/<i>".
std::vector<CorrelationGroup> ParseCorrelations(const nlohmann::json& node,
                                                const std::vector<DispersionSpec>& dispersions,
                                                SpecDiagnostics* diagnostics);

/// Resolved JSON of one group: {"paths": [...], "matrix": [[...]]}.
nlohmann::json CorrelationToJson(const CorrelationGroup& group);

/// Value of `dispersion` at probability `u` in (0, 1) with normal score `z`
/// (Phi(z) = u): the marginal's quantile function.
nlohmann::json DispersionQuantile(const DispersionSpec& dispersion, double u, double z, std::uint64_t flight_index);

/// Draws every dispersion of flight `flight_index`: members of a group
/// jointly (CorrelationGroup), the others each from its own stream.
nlohmann::json DrawAllDispersions(const std::vector<DispersionSpec>& dispersions,
                                  const std::vector<CorrelationGroup>& correlations, std::uint64_t campaign_seed,
                                  std::uint64_t flight_index);

/// Factors of a sampling design (campaigns/sampling_design.h): the paths of
/// every dispersion but a csv one with pick "flight", in path order.
std::vector<std::string> DesignFactors(const std::vector<DispersionSpec>& dispersions);

/// Every dispersion of flight `flight_index` at the uniform coordinates `u`
/// (one per DesignFactors entry, in (0, 1)): a free dispersion takes its
/// quantile at u; the members of a group take z_i = Phi^-1(u_i), x = L z and
/// their quantiles at Phi(x_i); a csv dispersion with pick "flight" takes row
/// flight mod rows.
nlohmann::json DispersionsAtCoordinates(const std::vector<DispersionSpec>& dispersions,
                                        const std::vector<CorrelationGroup>& correlations, const std::vector<double>& u,
                                        std::uint64_t flight_index);

/// Inverse of the standard normal CDF, for p in (0, 1) (Acklam's rational
/// approximation refined by one Halley step; |error| ~ 1e-15).
double InverseNormalCdf(double p);

/// Name of the random stream of the dispersion at `path`: "dispersion.<path>".
std::string DispersionStreamName(const std::string& path);

/// Reads the "dispersions" object against the resolved scenario
/// `scenario_json`; CSV files are read relative to `base_directory`.
/// Problems go to `diagnostics` under "/dispersions/<path>".
std::vector<DispersionSpec> ParseDispersions(const nlohmann::json& node, const nlohmann::json& scenario_json,
                                             const std::string& base_directory, SpecDiagnostics* diagnostics);

/// Resolved JSON of one dispersion (CSV rows inlined as "values", so a
/// manifest replays without the CSV file).
nlohmann::json DispersionToJson(const DispersionSpec& dispersion);

/// Draws the value of `dispersion` for flight `flight_index`.
/// @throws std::runtime_error when a truncated normal finds no value in 10^6 tries.
nlohmann::json DrawDispersion(const DispersionSpec& dispersion, std::uint64_t campaign_seed,
                              std::uint64_t flight_index);

/// "gnc.height.controller" -> JSON pointer "/gnc/height/controller".
/// @throws nlohmann::json::parse_error for a path that is no valid pointer.
nlohmann::json::json_pointer DottedToPointer(const std::string& dotted);

}  // namespace ridgeline::campaigns

namespace ridgeline::campaigns {

/// Why `value` is not in the support of `dispersion`'s law ("" when it is):
/// "expected a number in [low, high]" (uniform, truncated_normal,
/// log_uniform), "expected a finite number" (normal), "expected an integer in
/// [low, high]" (integer_uniform), "expected one of <values>" (choice, csv).
std::string DispersionSupportProblem(const DispersionSpec& dispersion, const nlohmann::json& value);

/// Natural log of the density of `parameters` (one value per dispersion
/// path) under the nominal law of `dispersions` and `correlations`, with
/// respect to Lebesgue measure for the continuous kinds and counting measure
/// for the discrete ones:
///   sum over free dispersions of the marginal's log density or log pmf
///   (uniform -ln(high - low); normal and truncated normal the normal
///   log-pdf, minus ln(Phi(b) - Phi(a)) when truncated; log_uniform
///   -ln x - ln ln(high / low); integer_uniform -ln(high - low + 1); choice
///   ln(weight / total weight), summed over equal candidates; csv pick
///   "random" ln(rows equal to the value / rows); csv pick "flight" 0: the
///   row is fixed by the flight index; a degenerate law (truncated normal
///   with standard deviation 0) 0),
///   plus, per correlation group, its members' marginal log densities and
///   the Gaussian copula's log c(u) = -1/2 z^T (R^-1 - I) z - 1/2 ln det R
///   with z_i = Phi^-1(F_i(x_i)) (exactly (x - mean) / sd for a normal
///   member).
/// Returns -inf when a value lies outside its law's support, NaN when a
/// dispersion's value is missing or not a number where one is needed, or
/// when a correlation group has a discrete member (no density is defined
/// for that mixed law here).
double DispersionLogDensity(const std::vector<DispersionSpec>& dispersions,
                            const std::vector<CorrelationGroup>& correlations, const nlohmann::json& parameters);

}  // namespace ridgeline::campaigns
