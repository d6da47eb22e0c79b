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

  // Verdict: one line per variant, worst verdict first (FAIL, INCONCLUSIVE,
  // PASS); a variant without gates says so. A flight that did not fly
  // (infrastructure_error, left_world) is counted in the line.
  const verdict = document.getElementById('verdict');
  const gateList = data.gates || [];
  const overallOf = (mine) => !mine.length ? 'NO GATES'
      : mine.some((g) => g.verdict === 'FAIL') ? 'FAIL'
      : mine.some((g) => g.verdict === 'INCONCLUSIVE') ? 'INCONCLUSIVE' : 'PASS';
  const stopText = data.stop ? data.stop : 'a fixed number of flights';
  const verdictList = el('ul', {class: 'verdict'});
  data.variants.forEach((variant) => {
    const mine = gateList.filter((g) => g.variant === variant);
    const count = (v) => mine.filter((g) => g.verdict === v).length;
    const flights = data.flights.filter((f) => f.variant === variant);
    const notFlown = flights.filter((f) => f.outcome === 'infrastructure_error' || f.outcome === 'left_world').length;
    const overall = overallOf(mine);
    const li = el('li', {class: overall.replace(' ', '_'), 'data-variant': variant, 'data-verdict': overall});
    li.appendChild(el('strong', {}, variant + ': ' + overall));
    li.appendChild(document.createTextNode(' \u2014 gates ' + count('PASS') + ' passed, ' + count('FAIL') + ' failed, ' +
        count('INCONCLUSIVE') + ' inconclusive; ' + flights.length + ' flights' +
        (notFlown ? ' (' + notFlown + ' did not fly: no evidence)' : '') + '; stopped after ' + stopText + '.'));
    verdictList.appendChild(li);
  });
  verdict.appendChild(verdictList);

  // Gated metrics compared across the variants: per gate, each variant's
  // estimate and its confidence bound against the threshold.
  const gateCharts = document.getElementById('gate-charts');
  const gateNames = [...new Set(gateList.map((g) => g.name))];
  if (!gateNames.length) gateCharts.appendChild(el('p', {class: 'note'}, 'No gates: nothing to compare.'));
  const row = el('div', {class: 'row'});
  gateCharts.appendChild(row);
  gateNames.forEach((name) => {
    const values = gateList.filter((g) => g.name === name && isFinite(g.estimate))
                           .map((g) => ({variant: g.variant, estimate: g.estimate, verdict: g.verdict,
                                         bound: isFinite(g.bound) ? g.bound : g.estimate, threshold: g.threshold}));
    if (!values.length) return;
    const first = gateList.find((g) => g.name === name);
    const title = name + ': ' + first.statistic + '(' + first.metric + ') ' + first.comparison + ' ' + first.threshold;
    embed(row, 'gate-' + safe(name), {
      title: title, width: 240, height: 200, data: {values: values},
      layer: [
        {mark: {type: 'rule', strokeWidth: 2}, encoding: {x: {field: 'variant', type: 'nominal'},
                                                         y: {field: 'estimate', type: 'quantitative', title: first.statistic + '(' + first.metric + ')', scale: {zero: false}},
                                                         y2: {field: 'bound'}}},
        {mark: {type: 'point', filled: true, size: 80},
         encoding: {x: {field: 'variant', type: 'nominal'}, y: {field: 'estimate', type: 'quantitative'},
                    color: {field: 'verdict', type: 'nominal', scale: {domain: ['PASS', 'INCONCLUSIVE', 'FAIL'], range: ['#2a8a2a', '#c8a000', '#c02020']}},
                    tooltip: [{field: 'variant'}, {field: 'estimate'}, {field: 'bound'}, {field: 'verdict'}]}},
        {mark: {type: 'rule', strokeDash: [4, 4], color: '#444'}, encoding: {y: {datum: first.threshold}}}]});
  });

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

  // Sensitivity (DIR/sensitivity.json, `ridgeline sensitivity`): per
  // variant and output, the dispersions ranked by their total Sobol index
  // (saltelli) or by mu* (morris), flights that did not fly first.
  const sensitivity = document.getElementById('sensitivity');
  const sens = data.sensitivity;
  const rankValue = (index) => sens.design === 'morris' ? index.mu_star.value : index.total.value;
  const ranked = (output) => (output.indices || []).slice().sort((a, b) => rankValue(b) - rankValue(a));
  const interval = (v) => v ? fmt(v.value) + ' [' + fmt(v.low) + ', ' + fmt(v.high) + ']' : '\u2013';
  const influential = {};  // metric -> dispersions of the first variant, most influential first
  if (!sens) {
    sensitivity.appendChild(el('p', {class: 'note'}, 'No sensitivity analysis (run `ridgeline sensitivity DIR` on a ' +
        'saltelli or morris design).'));
  } else {
    sensitivity.appendChild(el('p', {class: 'note'}, 'Design ' + sens.design + ', ' + sens.factors.length +
        ' dispersions, ' + Math.round(100 * sens.confidence) + ' % bootstrap intervals (' + sens.bootstrap + ' resamples).'));
    sens.variants.forEach((variant, v) => {
      sensitivity.appendChild(el('h3', {}, variant.name + ' (' + variant.flights + ' flights)'));
      if (variant.not_flown) {
        sensitivity.appendChild(el('p', {class: 'note', 'data-not-flown': String(variant.not_flown)}, variant.not_flown +
            ' flights did not fly: every output they touch has no indices.'));
      }
      const rows = [];
      variant.outputs.forEach((output) => {
        if (output.status !== 'ok') {
          rows.push([output.name, output.kind, output.status + (output.reason ? ': ' + output.reason : ''), '', '']);
          return;
        }
        const order = ranked(output);
        if (v === 0 && output.kind === 'metric') influential[output.name] = order.map((i) => i.factor);
        order.forEach((index, rank) => rows.push([rank === 0 ? output.name : '', index.factor, String(rank + 1),
            sens.design === 'morris' ? interval(index.mu_star) : interval(index.first_order),
            sens.design === 'morris' ? fmt(index.sigma) : interval(index.total)]));
      });
      table(sensitivity, ['output', 'dispersion', 'rank', sens.design === 'morris' ? 'mu* [CI]' : 'S1 [CI]',
                          sens.design === 'morris' ? 'sigma' : 'ST [CI]'], rows);
    });
  }

  // Metric against parameter: each parameter's scatters, or, with a
  // sensitivity analysis, each metric against its two most influential
  // dispersions.
  const scatter = document.getElementById('scatter');
  if (!data.parameters.length) {
    scatter.appendChild(el('p', {class: 'note'}, 'No dispersed parameters recorded in the flight records.'));
  }
  const scatterPairs = [];
  data.parameters.forEach((parameter) => data.scatter_metrics.forEach((metric) => {
    const order = influential[metric];
    if (!order || order.slice(0, 2).includes(parameter)) scatterPairs.push([parameter, metric]);
  }));
  data.parameters.filter((parameter) => scatterPairs.some(([p]) => p === parameter)).forEach((parameter) => {
    const row = el('div', {class: 'row'});
    scatter.appendChild(el('h3', {}, parameter));
    scatter.appendChild(row);
    scatterPairs.filter(([p]) => p === parameter).forEach(([, metric]) => {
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
