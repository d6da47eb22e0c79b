#include "results/report_html.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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
</style>
)HTML";

const char* const kPageScript = R"JS(
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('report-data').textContent);
  const fmt = (v) => (v === null || v === undefined || !isFinite(v)) ? '\u2013' : Number(v).toPrecision(4);
  const el = (tag, attrs, text) => {
    const node = document.createElement(tag);
    Object.entries(attrs || {}).forEach(([k, v]) => node.setAttribute(k, v));
    if (text !== undefined) node.textContent = text;
    return node;
  };
  const table = (parent, headers, rows, classOf) => {
    const t = el('table');
    const head = el('tr');
    headers.forEach((h, i) => head.appendChild(el('th', i === 0 ? {class: 'name'} : {}, h)));
    t.appendChild(head);
    rows.forEach((row) => {
      const tr = el('tr', classOf ? {class: classOf(row)} : {});
      row.forEach((cell, i) => tr.appendChild(el('td', i <= 1 ? {class: 'name'} : {}, String(cell))));
      t.appendChild(tr);
    });
    parent.appendChild(t);
  };
  const charts = [];
  const embed = (parent, id, spec) => {
    const div = el('div', {class: 'chart', id: id, 'data-chart': id});
    parent.appendChild(div);
    spec.$schema = 'https://vega.github.io/schema/vega-lite/v6.json';
    charts.push(vegaEmbed(div, spec, {renderer: 'svg', actions: false}).then(() => div.setAttribute('data-rendered', 'true')));
  };
  const safe = (name) => name.replace(/[^A-Za-z0-9_-]/g, '_');

  document.getElementById('title').textContent = 'Campaign ' + data.campaign;
  document.getElementById('subtitle').textContent = 'seed ' + data.seed + ' \u00b7 ' + data.variants.length +
      ' variants \u00b7 ' + data.flights.length + ' flights \u00b7 confidence ' + data.statistics.confidence;

  // Gates.
  const gates = document.getElementById('gates');
  if (data.gates && data.gates.length) {
    table(gates, ['verdict', 'variant', 'gate', 'requirement', 'estimate', 'bound', 'flights', 'flights needed'],
          data.gates.map((g) => [g.verdict, g.variant, g.name,
                                 g.statistic + '(' + g.metric + ') ' + g.comparison + ' ' + g.threshold + ' @' + g.confidence,
                                 fmt(g.estimate), fmt(g.bound), g.flights, g.verdict === 'INCONCLUSIVE' ? (g.flights_needed || 'unknown') : '']),
          (row) => row[0]);
  } else {
    gates.appendChild(el('p', {class: 'note'}, 'No gates given (spec "gates" or --gates FILE).'));
  }

  // Statistics tables.
  const stats = document.getElementById('statistics');
  Object.entries(data.statistics.variants).forEach(([variant, v]) => {
    stats.appendChild(el('h3', {}, variant + ' (' + v.flights + ' flights)'));
    if (v.left_world) {
      stats.appendChild(el('p', {class: 'note', 'data-left-world': String(v.left_world)}, v.left_world +
          ' flights left their world (outcome left_world): no evidence, in no statistic, failure rate or gate below.'));
    }
    const q = (m, i) => m.quantiles[i] ? fmt(m.quantiles[i].value) + ' [' + fmt(m.quantiles[i].lower) + ', ' + fmt(m.quantiles[i].upper) + ']' : '\u2013';
    table(stats, ['metric', '', 'n', 'mean', 'sd', 'p1 [CI]', 'p5 [CI]', 'p50 [CI]', 'p95 [CI]', 'p99 [CI]'],
          Object.entries(v.metrics).map(([name, m]) => [name, '', m.count, fmt(m.mean), fmt(m.sd), q(m, 0), q(m, 1), q(m, 2), q(m, 3), q(m, 4)]));
    table(stats, ['failure mode', '', 'failures', 'flights', 'rate', 'upper bound', 'lower bound'],
          Object.entries(v.failure_rates).map(([name, r]) => [name, '', r.failures, r.trials, fmt(r.rate), fmt(r.upper_bound), fmt(r.lower_bound)]));
    const w = v.wilks;
    stats.appendChild(el('p', {class: 'note'}, 'Wilks: the worst of ' + w.flights_needed_worst + ' flights (2nd worst of ' +
        w.flights_needed_second_worst + ', 3rd worst of ' + w.flights_needed_third_worst + ') bounds the ' + w.gamma +
        '-quantile at confidence ' + w.beta + '; this campaign has ' + w.flights_available + ' flights: ' +
        (w.enough ? 'enough.' : 'not enough.')));
  });

  // Paired comparisons.
  const comparisons = document.getElementById('comparisons');
  if (data.comparisons && data.comparisons.length) {
    data.comparisons.forEach((c) => {
      comparisons.appendChild(el('h3', {}, c.candidate + ' \u2212 ' + c.baseline));
      table(comparisons, ['metric', '', 'pairs', 'mean diff', 'CI', 'median diff', 'CI', 'Wilcoxon p'],
            Object.entries(c.metrics).filter(([, m]) => m.pairs > 0).map(([name, m]) => [name, '', m.pairs, fmt(m.mean_difference),
              '[' + fmt(m.mean_difference_interval[0]) + ', ' + fmt(m.mean_difference_interval[1]) + ']', fmt(m.median_difference),
              '[' + fmt(m.median_difference_interval[0]) + ', ' + fmt(m.median_difference_interval[1]) + ']', fmt(m.wilcoxon.p_value)]));
      table(comparisons, ['failure mode', '', 'both pass', 'baseline only', 'candidate only', 'both fail', 'McNemar p'],
            Object.entries(c.failures).map(([name, f]) => [name, '', f.both_pass, f.baseline_only, f.candidate_only, f.both_fail, fmt(f.mcnemar_p)]));
    });
  } else {
    comparisons.appendChild(el('p', {class: 'note'}, 'One variant only: nothing to compare.'));
  }

  // Infinite metric values (a flight that never settled: +inf) arrive as
  // "inf" / "-inf" and are drawn at the edge of the finite range, 10 % of
  // the span beyond it, with value_text "+inf" and the count in the title.
  const numeric = (v) => v === 'inf' ? Infinity : v === '-inf' ? -Infinity : v;
  const hasValue = (v) => v !== null && v !== undefined;
  const edges = (metric) => {
    const finite = data.flights.map((f) => numeric(f.metrics[metric])).filter((v) => hasValue(v) && isFinite(v));
    const low = finite.length ? Math.min(...finite) : 0, high = finite.length ? Math.max(...finite) : 0;
    const margin = 0.1 * ((high - low) || Math.abs(high) || 1);
    return {low: low - margin, high: high + margin};
  };
  const plotted = (metric, v) => {
    const value = numeric(v);
    if (isFinite(value)) return {value: value, value_text: String(value), infinite: false};
    const edge = edges(metric);
    return {value: value > 0 ? edge.high : edge.low, value_text: value > 0 ? '+inf' : '-inf', infinite: true};
  };
  const infiniteNote = (values) => {
    const count = values.filter((v) => v.infinite).length;
    return count ? ' (' + count + ' at ±inf, drawn at the edge)' : '';
  };

  // Distributions: CDF and box plot per metric.
  const distributions = document.getElementById('distributions');
  data.chart_metrics.forEach((metric) => {
    const values = data.flights.filter((f) => hasValue(f.metrics[metric]))
                               .map((f) => Object.assign({variant: f.variant, flight: f.flight}, plotted(metric, f.metrics[metric])));
    if (!values.length) return;
    const row = el('div', {class: 'row'});
    distributions.appendChild(el('h3', {}, metric));
    distributions.appendChild(row);
    embed(row, 'cdf-' + safe(metric), {
      title: 'CDF of ' + metric + infiniteNote(values), width: 340, height: 200, data: {values: values},
      transform: [{window: [{op: 'cume_dist', as: 'cdf'}], sort: [{field: 'value'}], groupby: ['variant']}],
      mark: {type: 'line', interpolate: 'step-after', point: true},
      encoding: {x: {field: 'value', type: 'quantitative', title: metric, scale: {zero: false}},
                 y: {field: 'cdf', type: 'quantitative', title: 'fraction of flights'},
                 color: {field: 'variant', type: 'nominal'}, tooltip: [{field: 'variant'}, {field: 'flight'}, {field: 'value_text', title: metric}]}});
    embed(row, 'box-' + safe(metric), {
      title: metric + ' by variant' + infiniteNote(values), width: 220, height: 200, data: {values: values},
      mark: {type: 'boxplot', extent: 'min-max'},
      encoding: {x: {field: 'variant', type: 'nominal'}, y: {field: 'value', type: 'quantitative', title: metric, scale: {zero: false}},
                 color: {field: 'variant', type: 'nominal', legend: null}}});
  });

  // Metric against parameter.
  const scatter = document.getElementById('scatter');
  if (!data.parameters.length) {
    scatter.appendChild(el('p', {class: 'note'}, 'No dispersed parameters recorded in the flight records.'));
  }
  data.parameters.forEach((parameter) => {
    const row = el('div', {class: 'row'});
    scatter.appendChild(el('h3', {}, parameter));
    scatter.appendChild(row);
    data.scatter_metrics.forEach((metric) => {
      const values = data.flights.filter((f) => f.parameters[parameter] !== undefined && hasValue(f.metrics[metric]))
                                 .map((f) => Object.assign({variant: f.variant, flight: f.flight, parameter: f.parameters[parameter]},
                                                           plotted(metric, f.metrics[metric])));
      if (!values.length) return;
      embed(row, 'scatter-' + safe(parameter) + '-' + safe(metric), {
        title: metric + ' against ' + parameter + infiniteNote(values), width: 280, height: 200, data: {values: values},
        mark: {type: 'point', filled: true},
        encoding: {x: {field: 'parameter', type: 'quantitative', title: parameter, scale: {zero: false}},
                   y: {field: 'value', type: 'quantitative', title: metric, scale: {zero: false}},
                   shape: {field: 'infinite', type: 'nominal', legend: null, scale: {domain: [false, true], range: ['circle', 'triangle-up']}},
                   color: {field: 'variant', type: 'nominal'},
                   tooltip: [{field: 'variant'}, {field: 'flight'}, {field: 'parameter'}, {field: 'value_text', title: metric}]}});
    });
  });

  // Worst flights' traces.
  const traces = document.getElementById('traces');
  if (!data.traces.length) traces.appendChild(el('p', {class: 'note'}, 'No traces (--worst 0).'));
  data.traces.forEach((trace) => {
    traces.appendChild(el('h3', {}, trace.variant + ' flight ' + trace.flight + ': ' + trace.reason));
    const heights = [];
    const ranges = [];
    trace.samples.forEach((p) => {
      heights.push({s: p.s, series: 'truth terrain', value: p.terrain});
      heights.push({s: p.s, series: 'vehicle height', value: p.z});
      heights.push({s: p.s, series: 'set clearance above terrain', value: p.set});
      if (p.sensed !== null) heights.push({s: p.s, series: 'vehicle height \u2212 measured range', value: p.sensed});
      ranges.push({s: p.s, series: 'true clearance', value: p.clearance});
      if (p.range !== null) ranges.push({s: p.s, series: 'measured range', value: p.range});
    });
    embed(traces, 'trace-' + safe(trace.variant) + '-' + trace.flight, {
      vconcat: [
        {title: 'Heights along the track', width: 700, height: 220, data: {values: heights}, mark: {type: 'line'},
         encoding: {x: {field: 's', type: 'quantitative', title: 'along-track distance [m]'},
                    y: {field: 'value', type: 'quantitative', title: 'height [m]'}, color: {field: 'series', type: 'nominal'}}},
        {title: 'Range and clearance', width: 700, height: 140, data: {values: ranges}, mark: {type: 'line'},
         encoding: {x: {field: 's', type: 'quantitative', title: 'along-track distance [m]'},
                    y: {field: 'value', type: 'quantitative', title: 'distance [m]', scale: {zero: false}}, color: {field: 'series', type: 'nominal'}}}]});
  });

  Promise.all(charts).then(() => {
    document.body.setAttribute('data-charts', String(charts.length));
    document.body.setAttribute('data-rendered', 'true');
  }).catch((error) => {
    console.error('report chart failed: ' + error);
    document.body.setAttribute('data-rendered', 'error');
  });
})();
)JS";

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
  std::ostringstream out;
  out << "variant,flight,seed,world_hash,outcome";
  for (const std::string& name : parameters) out << "," << CsvField("parameter:" + name);
  for (const std::string& name : metrics) out << "," << CsvField(name);
  for (const std::string& name : failures) out << "," << CsvField("failure:" + name);
  out << "\n";
  for (const std::string& variant : table.variants) {
    for (const FlightRow* row : table.RowsOf(variant)) {
      out << CsvField(row->variant) << "," << row->flight << "," << row->seed << "," << CsvField(row->world_hash) << ","
          << CsvField(row->outcome);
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
                       {"outcome", row.outcome},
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

std::string BuildReportHtml(const nlohmann::json& data, const ReportAssets& assets) {
  std::ostringstream page;
  page << kPageHead;
  page << "<script>" << LibrarySafe(assets.vega, "vega.min.js") << "</script>\n";
  page << "<script>" << LibrarySafe(assets.vega_lite, "vega-lite.min.js") << "</script>\n";
  page << "<script>" << LibrarySafe(assets.vega_embed, "vega-embed.min.js") << "</script>\n";
  page << "</head>\n<body>\n<h1 id=\"title\"></h1>\n<p id=\"subtitle\" class=\"note\"></p>\n"
       << "<h2>Gates</h2>\n<div id=\"gates\"></div>\n"
       << "<h2>Statistics</h2>\n<p class=\"note\">Quantiles with distribution-free (order-statistic) confidence "
          "intervals; "
          "failure rates with one-sided Clopper-Pearson bounds (docs/statistics.md).</p>\n<div "
          "id=\"statistics\"></div>\n"
       << "<h2>Paired comparisons</h2>\n<div id=\"comparisons\"></div>\n"
       << "<h2>Distributions</h2>\n<div id=\"distributions\"></div>\n"
       << "<h2>Metrics against dispersed parameters</h2>\n<div id=\"scatter\"></div>\n"
       << "<h2>Worst flights</h2>\n<div id=\"traces\"></div>\n";
  page << "<script type=\"application/json\" id=\"report-data\">" << JsonScriptSafe(data.dump()) << "</script>\n";
  page << "<script>" << kPageScript << "</script>\n</body>\n</html>\n";
  return page.str();
}

}  // namespace ridgeline::results
