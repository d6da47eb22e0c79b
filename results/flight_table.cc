#include "results/flight_table.h"

#include <algorithm>
#include <limits>
#include <set>

#include "results/flight_outcome.h"

namespace ridgeline::results {

long MissingEvidence(const std::vector<const FlightRow*>& rows) {
  return static_cast<long>(
      std::count_if(rows.begin(), rows.end(), [](const FlightRow* row) { return !IsEvidence(row->outcome); }));
}

std::vector<const FlightRow*> FlightTable::RowsOf(const std::string& variant) const {
  std::vector<const FlightRow*> selected;
  for (const FlightRow& row : rows) {
    if (row.variant == variant) selected.push_back(&row);
  }
  std::sort(selected.begin(), selected.end(),
            [](const FlightRow* a, const FlightRow* b) { return a->flight < b->flight; });
  return selected;
}

long FlightTable::NotFlown(const std::string& variant) const {
  long recorded = 0;
  long evidence = 0;
  for (const FlightRow& row : rows) {
    if (row.variant != variant) continue;
    ++recorded;
    evidence += IsEvidence(row.outcome) ? 1 : 0;
  }
  const auto declared = declared_flights.find(variant);
  const long missing = declared == declared_flights.end() ? 0 : std::max(0L, declared->second - recorded);
  return recorded - evidence + missing;
}

std::vector<double> FlightTable::Values(const std::string& variant, const std::string& metric) const {
  std::vector<double> values;
  for (const FlightRow* row : RowsOf(variant)) {
    const auto found = row->metrics.find(metric);
    values.push_back(found == row->metrics.end() ? std::numeric_limits<double>::quiet_NaN() : found->second);
  }
  return values;
}

namespace {
template <class Member>
std::vector<std::string> KeyUnion(const std::vector<FlightRow>& rows, Member member) {
  std::set<std::string> names;
  for (const FlightRow& row : rows) {
    for (const auto& entry : row.*member) names.insert(entry.first);
  }
  return {names.begin(), names.end()};
}
}  // namespace

std::vector<std::string> FlightTable::MetricNames() const { return KeyUnion(rows, &FlightRow::metrics); }
std::vector<std::string> FlightTable::ParameterNames() const { return KeyUnion(rows, &FlightRow::parameters); }
std::vector<std::string> FlightTable::FailureNames() const { return KeyUnion(rows, &FlightRow::failures); }

std::vector<std::string> FlightTable::MarginNames() const { return KeyUnion(rows, &FlightRow::margins); }

}  // namespace ridgeline::results
