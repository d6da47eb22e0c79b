#include "results/report_html.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "results/json_input.h"
#include "results/report_script.h"

namespace ridgeline::results {
namespace {

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path.string() +
                     ": missing (the report's charting libraries; install them with `npm ci --prefix results/report`"
                     " or scripts/setup.sh, or pass --assets DIR)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Makes JSON text safe inside <script>...</script>: "</" only occurs in
/// JSON strings, where "<\/" is the same string.
std::string JsonScriptSafe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) {
    text.replace(at, 2, "<\\/");
  }
  return text;
}

/// Library code goes in verbatim (rewriting "</" would break its regular
/// expressions); refuse code that would end the script element early.
const std::string& LibrarySafe(const std::string& code, const char* name) {
  std::string lower = code;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.find("</script") != std::string::npos) {
    throw InputError(std::string(name) + " contains \"</script\" and cannot be inlined");
  }
  return code;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

/// A number cell: "" for NaN (undefined), "inf" / "-inf" for infinities (e.g.
/// the +inf adjustment time of a flight that never settled).
std::string CsvNumber(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

const char* const kPageHead = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Ridgeline campaign report</title>
<style>
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; }
h1 { margin-bottom: 0.2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 1.6em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ddd; padding: 0.2em 0.5em; text-align: right; }
th { background: #f3f3f3; } td.name, th.name { text-align: left; }
.row { display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
.chart { min-width: 200px; }
.PASS { background: #d8f5d8; } .FAIL { background: #f8d0d0; } .INCONCLUSIVE { background: #fdf1c8; }
.note { color: #666; font-size: 0.9em; }
ul.verdict { list-style: none; padding: 0; } ul.verdict li { padding: 0.3em 0.6em; margin: 0.2em 0; }
.NO_GATES { background: #eee; }
</style>
)HTML";

}  // namespace

ReportAssets LoadReportAssets(const std::string& node_modules_directory) {
  const std::filesystem::path root(node_modules_directory);
  return {ReadText(root / "vega" / "build" / "vega.min.js"),
          ReadText(root / "vega-lite" / "build" / "vega-lite.min.js"),
          ReadText(root / "vega-embed" / "build" / "vega-embed.min.js")};
}

std::string FlightsCsv(const FlightTable& table) {
  const std::vector<std::string> parameters = table.ParameterNames();
  const std::vector<std::string> metrics = table.MetricNames();
  const std::vector<std::string> failures = table.FailureNames();
  const std::vector<std::string> margins = table.MarginNames();
  const bool log_density = std::ranges::any_of(table.rows, [](const FlightRow& row) { return !row.margins.empty(); });
  std::ostringstream out;
  out << "variant,flight,seed,world_hash,outcome";
  for (const std::string& name : parameters) out << "," << CsvField("parameter:" + name);
  for (const std::string& name : metrics) out << "," << CsvField(name);
  for (const std::string& name : failures) out << "," << CsvField("failure:" + name);
  for (const std::string& name : margins) out << "," << CsvField("margin:" + name);
  if (log_density) out << ",log_density";
  out << "\n";
  for (const std::string& variant : table.variants) {
    for (const FlightRow* row : table.RowsOf(variant)) {
      out << CsvField(row->variant) << "," << row->flight << "," << row->seed << "," << CsvField(row->world_hash) << ","
          << CsvField(OutcomeName(row->outcome));
      for (const std::string& name : parameters) {
        const auto found = row->parameters.find(name);
        out << "," << (found == row->parameters.end() ? "" : CsvNumber(found->second));
      }
      for (const std::string& name : metrics) {
        const auto found = row->metrics.find(name);
        out << "," << (found == row->metrics.end() ? "" : CsvNumber(found->second));
      }
      for (const std::string& name : failures) {
        const auto found = row->failures.find(name);
        out << "," << (found != row->failures.end() && found->second ? "1" : "0");
      }
      for (const std::string& name : margins) {
        const auto found = row->margins.find(name);
        out << "," << (found == row->margins.end() ? "" : CsvNumber(found->second));
      }
      if (log_density) out << "," << CsvNumber(row->log_density);
      out << "\n";
    }
  }
  return out.str();
}

nlohmann::json TraceForReport(const FlightTrace& trace, std::size_t max_points) {
  nlohmann::json samples = nlohmann::json::array();
  if (trace.empty() || max_points == 0) return samples;
  const std::size_t stride = std::max<std::size_t>(1, (trace.size() + max_points - 1) / max_points);
  double s = 0.0;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (i > 0) {
      s += std::hypot(trace[i].position_m[0] - trace[i - 1].position_m[0],
                      trace[i].position_m[1] - trace[i - 1].position_m[1]);
    }
    if (i % stride != 0 && i + 1 != trace.size()) continue;
    const TraceSample& sample = trace[i];
    const double z = sample.position_m[2];
    samples.push_back({{"s", s},
                       {"t", sample.time_s},
                       {"terrain", sample.terrain_height_m},
                       {"z", z},
                       {"set", sample.terrain_height_m + sample.height_setpoint_m},
                       {"clearance", sample.clearance_m},
                       {"range", sample.range_valid ? nlohmann::json(sample.range_m) : nlohmann::json()},
                       {"sensed", sample.range_valid ? nlohmann::json(z - sample.range_m) : nlohmann::json()}});
  }
  return samples;
}

nlohmann::json ReportData(const FlightTable& table, const CampaignStatistics& statistics, const nlohmann::json& gates,
                          const nlohmann::json& comparisons, const nlohmann::json& traces) {
  nlohmann::json data;
  data["campaign"] = table.campaign;
  data["seed"] = table.seed;
  data["variants"] = table.variants;
  data["parameters"] = table.ParameterNames();
  data["statistics"] = ToJson(statistics);
  data["gates"] = gates;
  data["comparisons"] = comparisons;
  data["traces"] = traces.is_null() ? nlohmann::json::array() : traces;
  nlohmann::json flights = nlohmann::json::array();
  for (const FlightRow& row : table.rows) {
    nlohmann::json metrics = nlohmann::json::object();
    for (const auto& [name, value] : row.metrics) {
      metrics[name] = std::isinf(value) ? nlohmann::json(value > 0.0 ? "inf" : "-inf") : JsonNumber(value);
    }
    flights.push_back({{"variant", row.variant},
                       {"flight", row.flight},
                       {"outcome", OutcomeName(row.outcome)},
                       {"world_hash", row.world_hash},
                       {"parameters", row.parameters},
                       {"metrics", metrics}});
  }
  data["flights"] = flights;
  // Charted metrics: every metric with a value (finite or infinite) somewhere;
  // counters of the estimator and event counts are in the tables only.
  nlohmann::json chart_metrics = nlohmann::json::array();
  for (const std::string& name : table.MetricNames()) {
    if (name.rfind("estimator.", 0) == 0 || name == "events") continue;
    for (const FlightRow& row : table.rows) {
      const auto found = row.metrics.find(name);
      if (found != row.metrics.end() && !std::isnan(found->second)) {
        chart_metrics.push_back(name);
        break;
      }
    }
  }
  data["chart_metrics"] = chart_metrics;
  nlohmann::json scatter_metrics = nlohmann::json::array();
  for (const char* name : {"adjustment_time_max_s", "min_clearance_m", "rms_tracking_error_m", "overshoot_max_m"}) {
    for (const auto& metric : chart_metrics) {
      if (metric == name) scatter_metrics.push_back(name);
    }
  }
  data["scatter_metrics"] = scatter_metrics;
  return data;
}

nlohmann::json CheckSensitivityForReport(const nlohmann::json& sensitivity, const std::string& source) {
  const auto fail = [&](const std::string& path, const std::string& expected, const nlohmann::json& found) {
    throw InputError(source + ": " + (path.empty() ? "/" : path) + ": expected " + expected + ", found " +
                     EchoJson(found));
  };
  const auto member = [&](const nlohmann::json& node, const std::string& path,
                          const char* key) -> const nlohmann::json& {
    if (!node.is_object()) fail(path, "an object", node);
    const auto found = node.find(key);
    if (found == node.end()) fail(path + "/" + key, "a value (missing)", nullptr);
    return *found;
  };
  const auto string_at = [&](const nlohmann::json& node, const std::string& path, const char* key) {
    const nlohmann::json& value = member(node, path, key);
    if (!value.is_string()) fail(path + "/" + key, "a string", value);
    return value.get<std::string>();
  };
  const auto number_at = [&](const nlohmann::json& node, const std::string& path, const char* key, bool nullable) {
    const nlohmann::json& value = member(node, path, key);
    if (!value.is_number() && !(nullable && value.is_null())) fail(path + "/" + key, "a number", value);
  };
  const auto array_at = [&](const nlohmann::json& node, const std::string& path,
                            const char* key) -> const nlohmann::json& {
    const nlohmann::json& value = member(node, path, key);
    if (!value.is_array()) fail(path + "/" + key, "an array", value);
    return value;
  };
  const auto interval_at = [&](const nlohmann::json& node, const std::string& path, const char* key) {
    const nlohmann::json& value = member(node, path, key);
    for (const char* bound : {"value", "low", "high"}) number_at(value, path + "/" + key, bound, true);
  };
  const std::string design = string_at(sensitivity, "", "design");
  if (design != "saltelli" && design != "morris") fail("/design", "\"saltelli\" or \"morris\"", design);
  const nlohmann::json& factors = array_at(sensitivity, "", "factors");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (!factors[i].is_string()) fail("/factors/" + std::to_string(i), "a string", factors[i]);
  }
  number_at(sensitivity, "", "bootstrap", false);
  number_at(sensitivity, "", "confidence", false);
  const nlohmann::json& variants = array_at(sensitivity, "", "variants");
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const std::string path = "/variants/" + std::to_string(v);
    string_at(variants[v], path, "name");
    number_at(variants[v], path, "flights", false);
    number_at(variants[v], path, "not_flown", false);
    const nlohmann::json& outputs = array_at(variants[v], path, "outputs");
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const std::string output_path = path + "/outputs/" + std::to_string(o);
      string_at(outputs[o], output_path, "name");
      string_at(outputs[o], output_path, "kind");
      if (string_at(outputs[o], output_path, "status") != "ok") continue;
      const nlohmann::json& indices = array_at(outputs[o], output_path, "indices");
      if (indices.size() != factors.size()) {
        fail(output_path + "/indices", "one index per factor (" + std::to_string(factors.size()) + ")", indices.size());
      }
      for (std::size_t i = 0; i < indices.size(); ++i) {
        const std::string index_path = output_path + "/indices/" + std::to_string(i);
        string_at(indices[i], index_path, "factor");
        if (design == "saltelli") {
          interval_at(indices[i], index_path, "first_order");
          interval_at(indices[i], index_path, "total");
        } else {
          interval_at(indices[i], index_path, "mu_star");
          number_at(indices[i], index_path, "sigma", true);
        }
      }
    }
  }
  return sensitivity;
}

std::string BuildReportHtml(const nlohmann::json& data, const ReportAssets& assets) {
  std::ostringstream page;
  page << kPageHead;
  page << "<script>" << LibrarySafe(assets.vega, "vega.min.js") << "</script>\n";
  page << "<script>" << LibrarySafe(assets.vega_lite, "vega-lite.min.js") << "</script>\n";
  page << "<script>" << LibrarySafe(assets.vega_embed, "vega-embed.min.js") << "</script>\n";
  page << "</head>\n<body>\n<h1 id=\"title\"></h1>\n<p id=\"subtitle\" class=\"note\"></p>\n"
       << "<nav id=\"contents\"><strong>Contents</strong>: <a href=\"#verdict-heading\">Verdict</a>  &middot; "
          "<a href=\"#gate-charts-heading\">Gated metrics</a>  &middot; <a "
          "href=\"#sensitivity-heading\">Sensitivity</a>  &middot; <a href=\"#gates-heading\">Gates</a>  &middot; "
          "<a href=\"#statistics-heading\">Statistics</a>  &middot; <a href=\"#comparisons-heading\">Paired "
          "comparisons</a>  &middot; <a href=\"#distributions-heading\">Distributions</a>  &middot; "
          "<a href=\"#scatter-heading\">Metrics against dispersed parameters</a>  &middot; "
          "<a href=\"#traces-heading\">Worst flights</a></nav>\n"
       << "<h2 id=\"verdict-heading\">Verdict</h2>\n<div id=\"verdict\"></div>\n"
       << "<h2 id=\"gate-charts-heading\">Gated metrics by variant</h2>\n<p class=\"note\">Each gate's estimate "
          "(point, coloured by verdict) and its confidence bound (bar) per variant; the dashed line is the "
          "threshold.</p>\n<div id=\"gate-charts\"></div>\n"
       << "<h2 id=\"sensitivity-heading\">Sensitivity</h2>\n<div id=\"sensitivity\"></div>\n"
       << "<h2 id=\"gates-heading\">Gates</h2>\n<div id=\"gates\"></div>\n"
       << "<h2 id=\"statistics-heading\">Statistics</h2>\n<p class=\"note\">Quantiles with distribution-free "
          "(order-statistic) confidence "
          "intervals; "
          "failure rates with one-sided Clopper-Pearson bounds (docs/statistics.md).</p>\n<div "
          "id=\"statistics\"></div>\n"
       << "<h2 id=\"comparisons-heading\">Paired comparisons</h2>\n<div id=\"comparisons\"></div>\n"
       << "<h2 id=\"distributions-heading\">Distributions</h2>\n<div id=\"distributions\"></div>\n"
       << "<h2 id=\"scatter-heading\">Metrics against dispersed parameters</h2>\n<div id=\"scatter\"></div>\n"
       << "<h2 id=\"traces-heading\">Worst flights</h2>\n<div id=\"traces\"></div>\n";
  page << "<script type=\"application/json\" id=\"report-data\">" << JsonScriptSafe(data.dump()) << "</script>\n";
  page << "<script>" << kReportScript << "</script>\n</body>\n</html>\n";
  return page.str();
}

}  // namespace ridgeline::results
