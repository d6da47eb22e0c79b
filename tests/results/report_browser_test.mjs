// Headless-Chromium test of `ridgeline report` (ctest: results.report_browser).
//
// Given a tiny real campaign (3 flights x 2 variants of the carton-box spec)
// whose records are given drawn "parameters" and a "world_hash" the way the
// campaign engine will record them, when `ridgeline report` writes report.html
// and Debian's chromium opens it offline, then there are no console errors,
// no request leaves file://, and every expected chart is drawn with its marks.
// The screenshot stays in WORK_DIR/report_screenshot.png as a test artefact.
//
// usage: node report_browser_test.mjs RIDGELINE_BINARY SOURCE_DIR WORK_DIR
import {execFileSync} from 'node:child_process';
import fs from 'node:fs';
import {createRequire} from 'node:module';
import path from 'node:path';

const [ridgeline, sourceDir, workDir] = process.argv.slice(2);
if (!ridgeline || !sourceDir || !workDir) {
  console.error('usage: node report_browser_test.mjs RIDGELINE_BINARY SOURCE_DIR WORK_DIR');
  process.exit(64);
}
const require = createRequire(path.join(sourceDir, 'results', 'report', 'package.json'));
const {chromium} = require('playwright-core');
const chromiumPath = '/usr/bin/chromium';
const failures = [];
const check = (condition, message) => { if (!condition) failures.push(message); };

fs.rmSync(workDir, {recursive: true, force: true});
fs.mkdirSync(workDir, {recursive: true});
const campaign = path.join(workDir, 'campaign');
const reportDir = path.join(workDir, 'report');
// The carton-box campaign with its box height dispersed, so records carry drawn
// parameters and world hashes (records are sealed: they are not edited here).
const spec = JSON.parse(fs.readFileSync(path.join(sourceDir, 'campaigns/specs/carton_box.json'), 'utf8'));
spec.dispersions = {'world.boxes.0.size_m.2': {kind: 'uniform', low: 0.4, high: 0.5}};
const specPath = path.join(workDir, 'carton_box_dispersed.json');
fs.writeFileSync(specPath, JSON.stringify(spec));
execFileSync(ridgeline, ['run', specPath, '--out', campaign,
                         '--flights', '3', '--variants', 'pid,cascade', '--force'], {stdio: 'inherit'});
fs.rmSync(reportDir, {recursive: true, force: true});
const gatesPath = path.join(workDir, 'gates.json');
fs.writeFileSync(gatesPath, JSON.stringify({gates: [
  {name: 'crash rate', metric: 'crash', statistic: 'rate', comparison: '<=', threshold: 0.5},
  {name: 'clearance p50', metric: 'min_clearance_m', statistic: 'p50', comparison: '>=', threshold: 1.0}]}));
// A sensitivity analysis as `ridgeline sensitivity` writes it (a saltelli
// design is needed to compute one; this one is written by hand with known
// ranks): for min_clearance_m a second dispersion outranks the box height.
const indexOf = (factor, first, total) => ({factor: factor, first_order: {value: first, low: first - 0.1, high: first + 0.1},
                                           total: {value: total, low: total - 0.1, high: total + 0.1}});
fs.writeFileSync(path.join(campaign, 'sensitivity.json'), JSON.stringify({
  campaign: 'carton_box', seed: 1, design: 'saltelli', factors: ['world.boxes.0.size_m.2', 'mission.speed_m_s'],
  bootstrap: 100, confidence: 0.95,
  variants: [{name: 'pid', flights: 3, blocks: 1, not_flown: 0, not_flown_flights: [], outputs: [
    {name: 'min_clearance_m', kind: 'metric', status: 'ok', not_computable: 0, variance: 0.01,
     indices: [indexOf('world.boxes.0.size_m.2', 0.2, 0.25), indexOf('mission.speed_m_s', 0.7, 0.75)]},
    {name: 'adjustment_time_max_s', kind: 'metric', status: 'unavailable', reason: '1 flight without a finite value'}]}]}));
execFileSync(ridgeline, ['report', campaign, '--gates', gatesPath, '--out', reportDir, '--worst', '1'], {stdio: 'inherit'});

// Expected charts, from flights.csv (not from the page's own data).
const csv = fs.readFileSync(path.join(reportDir, 'flights.csv'), 'utf8').trim().split('\n').map((l) => l.split(','));
const header = csv[0];
const rows = csv.slice(1);
const cell = (row, name) => row[header.indexOf(name)];
const numberOf = (text) => text === 'inf' ? Infinity : text === '-inf' ? -Infinity : text === '' ? NaN : Number(text);

// Expected gate verdicts, recomputed from flights.csv by the definitions of
// docs/statistics.md (PASS: the one-sided bound meets the requirement; FAIL:
// bound and estimate miss it; else INCONCLUSIVE). Crash rate: Clopper-Pearson
// upper bound, P(X <= k; n, p) = 1 - c by bisection. Median >= T: the lower
// bound is order statistic j from below, the largest with P(Bin(n, 1/2) >= j)
// >= c (-inf when none), estimate the type-7 median. Catches a verdict taken
// from the estimate, from the wrong side or a bound at the wrong level.
const binomialCdf = (n, k, p) => {
  let sum = 0, choose = 1;
  for (let i = 0; i <= Math.min(k, n); ++i) {
    if (i > 0) choose = choose * (n - i + 1) / i;
    sum += choose * Math.pow(p, i) * Math.pow(1 - p, n - i);
  }
  return sum;
};
const clopperPearsonUpper = (k, n, c) => {
  if (k >= n) return 1;
  let low = 0, high = 1;
  for (let i = 0; i < 200; ++i) {
    const p = (low + high) / 2;
    if (binomialCdf(n, k, p) > 1 - c) low = p; else high = p;
  }
  return (low + high) / 2;
};
const decide = (boundMeets, estimateMeets) => boundMeets ? 'PASS' : (estimateMeets ? 'INCONCLUSIVE' : 'FAIL');
const expectedVerdicts = {};
for (const variant of ['pid', 'cascade']) {
  const mine = rows.filter((r) => cell(r, 'variant') === variant);
  const crashes = mine.filter((r) => cell(r, 'failure:crash') === '1').length;
  expectedVerdicts[variant + '/crash rate'] =
      decide(clopperPearsonUpper(crashes, mine.length, 0.95) <= 0.5, crashes / mine.length <= 0.5);
  const clearances = mine.map((r) => numberOf(cell(r, 'min_clearance_m'))).filter((v) => !Number.isNaN(v)).sort((a, b) => a - b);
  const n = clearances.length;
  let j = 0;  // 1-based order statistic; 0: no lower bound at this confidence
  for (let candidate = n; candidate >= 1; --candidate) {
    if (1 - binomialCdf(n, candidate - 1, 0.5) >= 0.95) { j = candidate; break; }
  }
  const lowerBound = j > 0 ? clearances[j - 1] : -Infinity;
  const h = (n - 1) * 0.5, below = Math.floor(h);
  const median = below + 1 < n ? clearances[below] + (h - below) * (clearances[below + 1] - clearances[below]) : clearances[n - 1];
  expectedVerdicts[variant + '/clearance p50'] = decide(lowerBound >= 1.0, median >= 1.0);
}
check(rows.length === 6, 'flights.csv has ' + rows.length + ' rows, expected 6');
check(header.includes('parameter:world.boxes.0.size_m.2'), 'flights.csv lacks the parameter column');
check(rows.every((r) => r[header.indexOf('world_hash')].startsWith('fnv1a64:')), 'flights.csv lacks world hashes');
const safe = (name) => name.replace(/[^A-Za-z0-9_-]/g, '_');
const firstMetric = header.indexOf('outcome') + 2;  // after the one parameter column
// Margins and the log-density are per-requirement columns of flights.csv, not charted metrics.
check(header.includes('margin:crash') && header.includes('log_density'), 'flights.csv lacks the margin and log-density columns');
const metrics = header.slice(firstMetric).filter((h) => !h.startsWith('failure:') && !h.startsWith('estimator.') &&
    !h.startsWith('margin:') && h !== 'log_density' && h !== 'events' && rows.some((r) => r[header.indexOf(h)] !== ''));
const expected = [];
metrics.forEach((m) => expected.push({id: 'cdf-' + safe(m), mark: '.mark-line path'}, {id: 'box-' + safe(m), mark: '.mark-rect path, .mark-rule line'}));
['adjustment_time_max_s', 'min_clearance_m', 'rms_tracking_error_m', 'overshoot_max_m']
    .filter((m) => metrics.includes(m))
    .forEach((m) => expected.push({id: 'scatter-world_boxes_0_size_m_2-' + safe(m), mark: '.mark-symbol.role-mark path', count: rows.filter((r) => r[header.indexOf(m)] !== '').length}));
for (const variant of ['cascade', 'pid']) expected.push({id: 'trace-' + variant + '-', mark: '.mark-line path', prefix: true});
// The gated-metric comparison: one chart per gate, one estimate point per variant.
for (const gate of ['crash rate', 'clearance p50']) expected.push({id: 'gate-' + safe(gate), mark: '.mark-symbol.role-mark path', count: 2});
check(metrics.includes('min_clearance_m'), 'min_clearance_m not charted');

const userDataDir = fs.mkdtempSync(path.join(workDir, 'chromium-profile-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: chromiumPath, headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
         '--disable-sync', '--no-first-run'],
  viewport: {width: 1300, height: 900}});
const consoleErrors = [];
const external = [];
try {
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file:') || url.startsWith('data:')) return route.continue();
    external.push(url);
    return route.abort();
  });
  // Keep each chart's Vega view (keyed by its div id) so that the plotted
  // marks can be read back through the chart's own scales.
  await context.addInitScript(() => {
    window.plottedViews = {};
    let embed;
    Object.defineProperty(window, 'vegaEmbed', {configurable: true, get: () => embed, set: (original) => {
      embed = Object.assign((div, spec, options) => original(div, spec, options).then((result) => {
        window.plottedViews[div.id] = result.view;
        return result;
      }), original);
    }});
  });
  const page = await context.newPage();
  page.on('console', (message) => { if (message.type() === 'error') consoleErrors.push(message.text()); });
  page.on('pageerror', (error) => consoleErrors.push(String(error)));
  await page.goto('file://' + path.resolve(reportDir, 'report.html'));
  await page.waitForSelector('body[data-rendered]', {state: 'attached', timeout: 30000}).catch((error) => failures.push('report never finished rendering: ' + error.message.split('\n')[0]));
  check(await page.getAttribute('body', 'data-rendered') === 'true', 'charts did not all render');
  for (const chart of expected) {
    const selector = chart.prefix ? `[data-chart^="${chart.id}"]` : `[data-chart="${chart.id}"]`;
    const found = await page.$$(selector);
    if (found.length === 0) { failures.push('chart ' + chart.id + ' missing'); continue; }
    const div = found[0];
    check(await div.getAttribute('data-rendered') === 'true', 'chart ' + chart.id + ' not rendered');
    const box = await div.$eval('svg', (svg) => { const r = svg.getBoundingClientRect(); return [r.width, r.height]; }).catch(() => [0, 0]);
    check(box[0] > 100 && box[1] > 100, 'chart ' + chart.id + ' has no sized svg: ' + box);
    const marks = (await div.$$(chart.mark)).length;
    if (chart.count !== undefined) check(marks === chart.count, `chart ${chart.id}: ${marks} points, expected ${chart.count}`);
    else check(marks > 0, 'chart ' + chart.id + ' draws no ' + chart.mark);
  }
  const gateRows = await page.$$eval('#gates tr', (trs) => trs.slice(1).map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent, tr.cells[2].textContent]));
  check(gateRows.length === 4, 'gate table has ' + gateRows.length + ' rows, expected 4 (2 gates x 2 variants)');
  for (const [verdict, variant, gate] of gateRows) {
    const expectedVerdict = expectedVerdicts[variant + '/' + gate];
    check(verdict === expectedVerdict, `gate ${gate} / ${variant}: ${verdict}, expected ${expectedVerdict} from flights.csv`);
  }
  // The verdict opens the report: one line per variant, its overall verdict
  // the worst of its gates' verdicts recomputed from flights.csv above, with
  // its flight count; the contents list links every section.
  const firstSection = await page.$eval('h2', (h) => h.id);
  check(firstSection === 'verdict-heading', 'the first section is ' + firstSection + ', expected the verdict');
  const verdictLines = await page.$$eval('#verdict li', (lis) => lis.map((li) => [li.getAttribute('data-variant'), li.getAttribute('data-verdict'), li.textContent]));
  check(verdictLines.length === 2, 'verdict has ' + verdictLines.length + ' lines, expected 2 (one per variant)');
  for (const [variant, overall, text] of verdictLines) {
    const mine = ['crash rate', 'clearance p50'].map((g) => expectedVerdicts[variant + '/' + g]);
    const worst = mine.includes('FAIL') ? 'FAIL' : mine.includes('INCONCLUSIVE') ? 'INCONCLUSIVE' : 'PASS';
    check(overall === worst, `verdict of ${variant}: ${overall}, expected ${worst} from its gates`);
    const flights = rows.filter((r) => cell(r, 'variant') === variant).length;
    check(text.includes(flights + ' flights'), `verdict line of ${variant} does not count its ${flights} flights: ${text}`);
  }
  // The sensitivity ranking, read from sensitivity.json: the higher total
  // index first, and the output without indices says why.
  const sensitivityRows = await page.$$eval('#sensitivity tr', (trs) => trs.slice(1).map((tr) => [...tr.cells].map((c) => c.textContent)));
  check(sensitivityRows.length === 3, 'sensitivity table has ' + sensitivityRows.length + ' rows, expected 3');
  check(sensitivityRows[0] && sensitivityRows[0][1] === 'mission.speed_m_s' && sensitivityRows[0][2] === '1',
        'rank 1 of min_clearance_m is not mission.speed_m_s: ' + JSON.stringify(sensitivityRows[0]));
  check(sensitivityRows[1] && sensitivityRows[1][1] === 'world.boxes.0.size_m.2' && sensitivityRows[1][2] === '2',
        'rank 2 of min_clearance_m is not the box height: ' + JSON.stringify(sensitivityRows[1]));
  check(sensitivityRows[2] && sensitivityRows[2][2].startsWith('unavailable'), 'the unavailable output does not say so');
  const links = await page.$$eval('#contents a', (as) => as.map((a) => a.getAttribute('href').slice(1)));
  for (const id of links) check(await page.$('#' + id) !== null, 'contents link #' + id + ' leads nowhere');
  check(links.length === (await page.$$('h2')).length, 'contents lists ' + links.length + ' of the sections');
  // Plotted points against flights.csv: each symbol of a chart decoded through
  // the chart's x and y scales must be the flights.csv value of its flight.
  // Scatter: (parameter, metric); CDF of the adjustment time: (value, the
  // fraction of the variant's flights at or below it, recomputed here); an
  // infinite value (a flight that never settled) is drawn at the edge of the
  // finite range, 10 % of the span beyond it (docs/report.md). Catches a chart
  // plotting another flight's value or parameter, a CDF ranked by something
  // other than the value or across variants, and an edge on the wrong side.
  const plottedPoints = (id) => page.evaluate((chartId) => {
    const view = window.plottedViews[chartId];
    if (!view) return null;
    const x = view.scale('x'), y = view.scale('y'), points = [];
    const walk = (node) => {
      if (node.marktype === 'symbol' && node.role === 'mark') {
        node.items.forEach((item) => points.push({x: x.invert(item.x), y: y.invert(item.y), datum: item.datum}));
      }
      (node.items || []).forEach(walk);
    };
    walk(view.scenegraph().root);
    return points.map((p) => ({x: p.x, y: p.y, variant: p.datum.variant, flight: p.datum.flight, text: p.datum.value_text}));
  }, id);
  const near = (a, b, what) => check(Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b)), `${what}: plotted ${a}, flights.csv gives ${b}`);
  const edgeOf = (metric) => {
    const finite = rows.map((r) => numberOf(cell(r, metric))).filter((v) => Number.isFinite(v));
    const low = Math.min(...finite), high = Math.max(...finite);
    const margin = 0.1 * ((high - low) || Math.abs(high) || 1);
    return {low: low - margin, high: high + margin};
  };
  const drawnAt = (metric, value) => Number.isFinite(value) ? value : (value > 0 ? edgeOf(metric).high : edgeOf(metric).low);
  const parameterColumn = 'parameter:world.boxes.0.size_m.2';
  for (const metric of ['min_clearance_m', 'adjustment_time_max_s'].filter((m) => metrics.includes(m))) {
    const points = await plottedPoints('scatter-world_boxes_0_size_m_2-' + safe(metric));
    if (!points) { failures.push('no view for the scatter of ' + metric); continue; }
    for (const row of rows.filter((r) => !Number.isNaN(numberOf(cell(r, metric))))) {
      const what = `scatter ${metric}, ${cell(row, 'variant')} flight ${cell(row, 'flight')}`;
      const point = points.find((p) => p.variant === cell(row, 'variant') && String(p.flight) === cell(row, 'flight'));
      if (!point) { failures.push(what + ': not plotted'); continue; }
      const value = numberOf(cell(row, metric));
      near(point.x, Number(cell(row, parameterColumn)), what + ' parameter');
      near(point.y, drawnAt(metric, value), what + ' value');
      if (!Number.isFinite(value)) check(point.text === (value > 0 ? '+inf' : '-inf'), what + ': infinite value labelled ' + point.text);
    }
  }
  const cdfMetric = metrics.includes('adjustment_time_max_s') ? 'adjustment_time_max_s' : 'min_clearance_m';
  const cdfPoints = await plottedPoints('cdf-' + safe(cdfMetric));
  if (!cdfPoints) failures.push('no view for the CDF of ' + cdfMetric);
  for (const variant of cdfPoints ? ['pid', 'cascade'] : []) {
    const mine = rows.filter((r) => cell(r, 'variant') === variant && !Number.isNaN(numberOf(cell(r, cdfMetric))));
    for (const row of mine) {
      const what = `CDF ${cdfMetric}, ${variant} flight ${cell(row, 'flight')}`;
      const point = cdfPoints.find((p) => p.variant === variant && String(p.flight) === cell(row, 'flight'));
      if (!point) { failures.push(what + ': not plotted'); continue; }
      const value = numberOf(cell(row, cdfMetric));
      const atOrBelow = mine.filter((r) => numberOf(cell(r, cdfMetric)) <= value).length;
      const below = mine.filter((r) => numberOf(cell(r, cdfMetric)) < value).length;
      near(point.x, drawnAt(cdfMetric, value), what + ' value');
      // Tied values (e.g. every never-settled flight at the edge) are stacked
      // from just above the fraction below the tie up to the fraction at it.
      check(point.y > below / mine.length + 1e-9 && point.y <= atOrBelow / mine.length + 1e-9,
            `${what} fraction: plotted ${point.y}, flights.csv gives (${below}, ${atOrBelow}] of ${mine.length}`);
      const tied = cdfPoints.filter((p) => p.variant === variant && Math.abs(p.x - point.x) <= 1e-9 * Math.max(1, Math.abs(point.x)));
      near(Math.max(...tied.map((p) => p.y)), atOrBelow / mine.length, what + ' fraction at the tie');
    }
  }
  check(rows.some((r) => numberOf(cell(r, 'adjustment_time_max_s')) === Infinity),
        'no never-settled flight in flights.csv: the +inf edge is not exercised');
  const statisticsTables = (await page.$$('#statistics table')).length;
  check(statisticsTables === 4, 'statistics tables: ' + statisticsTables + ', expected 4 (metrics + rates per variant)');
  await page.screenshot({path: path.join(workDir, 'report_screenshot.png'), fullPage: true});
} finally {
  await context.close();
  fs.rmSync(userDataDir, {recursive: true, force: true});
}
check(consoleErrors.length === 0, 'console errors: ' + consoleErrors.join(' | '));
check(external.length === 0, 'requests outside file://: ' + external.join(' '));
if (failures.length) {
  console.error('report browser test FAILED:\n  ' + failures.join('\n  '));
  process.exit(1);
}
console.log(`report browser test passed: ${expected.length} charts drawn, no console errors; screenshot ${path.join(workDir, 'report_screenshot.png')}`);
