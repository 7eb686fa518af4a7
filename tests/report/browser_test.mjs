#!/usr/bin/env node
// Browser test of report.html: runs `sphereguard bridge`, opens DIR/report.html from disk in
// headless Chromium (driven over the DevTools protocol on a pipe: no extra packages, no network),
// and checks what a person would see:
//   - <body> data-viewer-ready="true", data-env-spheres = rows of env_spheres.csv, data-waypoints =
//     waypoint rows of trajectory.csv, data-frames = all its rows, data-planned-motions = the solved
//     planned motions of summary.json (and --planned when given), data-meshes and data-cloud-points =
//     the meshes and cloud points the page's data embeds (and --meshes / --cloud-points when given),
//     data-scan-regions = summary.json's scan regions (and --scan-regions when given),
//     no data-viewer-error;
//   - the page's data counts the scene's meshes (scene.json) and cloud points (certificate.json);
//   - no console errors, no uncaught exceptions, no request other than file:/data:/blob:;
//   - the verdict on the page is summary.json's; the slider, play button, toggles and plot clicks
//     move the robot without errors; the slider steps through the planned rows too; the legend
//     names every planned motion; the planned motions' layer changes the view when switched off;
//   - a screenshot is not blank (luminance spread over the page and over the 3D view).
// The screenshot is kept as DIR/report.png (a test artifact).
// With --plan-to Q (deg, comma-separated) it runs `sphereguard plan --from home --to Q --deg`
// instead and checks that page: no waypoints, one planned motion (start -> goal, plan.json's), one
// frame per row of plan.csv.
// With --replan FILE it runs `sphereguard bridge` into DIR-run, then `sphereguard replan --run
// DIR-run --scene FILE --out DIR`, and checks the replan's page as a bridge page and besides:
// data-added-spheres = rows of added_spheres.csv = summary.json's replan.added_spheres, the old
// and updated motions drawn (data-old-motion-points, data-new-motion-points = the page data's
// polylines), the legend's "added by the change (N spheres)" and the two motions, the "What
// changed" table, and the three layers changing the view. Every other page must have
// data-added-spheres="0", no such toggles and no such legend entry (the negative control).
//
// usage: node browser_test.mjs --cli PATH --out DIR [--scene FILE] [--chromium PATH]
//        [--waypoint N] [--expect SAFE|UNSAFE] [--copy-screenshot PATH] [--no-webgl 1]
//        [--meshes N] [--cloud-points N] [--scan-regions N] [--planned N] [--plan-to Q]
//        [--replan FILE]
// --no-webgl 1 starts Chromium without WebGL and expects the page's 2D fallback.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const started = Date.now();
const args = {};
for (let i = 2; i < process.argv.length; i += 2) {
  const key = process.argv[i];
  if (!key.startsWith('--') || i + 1 >= process.argv.length) fail(`bad argument ${key}`);
  args[key.slice(2)] = process.argv[i + 1];
}
const chromium = args.chromium || '/usr/bin/chromium';
const timeoutMs = Number(args.timeout || 90000);
const failures = [];

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}
function check(condition, message) {
  if (!condition) failures.push(message);
  return condition;
}
function log(message) {
  console.log(`[${((Date.now() - started) / 1000).toFixed(1)} s] ${message}`);
}

if (!args.cli || !args.out) fail('--cli and --out are required');
if (!fs.existsSync(chromium)) {
  fail(`Chromium not found at ${chromium} (Debian: apt-get install chromium; scripts/install-deps.sh does this)`);
}

// 1. A real bridge run (or plan run). Exit code 1 (UNSAFE) still writes every output, report included.
const out = path.resolve(args.out);
fs.rmSync(out, { recursive: true, force: true });
fs.mkdirSync(out, { recursive: true });
const planMode = args['plan-to'] !== undefined;
const replanMode = args.replan !== undefined;
const command = planMode ? 'plan' : replanMode ? 'replan' : 'bridge';
const runDir = `${out}-run`; // the run a replan updates
const cliArgs = planMode ? ['plan', '--from', 'home', '--to', args['plan-to'], '--deg', '--out', out]
  : ['bridge', '--quiet', '--out', replanMode ? runDir : out];
if (args.scene) cliArgs.push('--scene', args.scene);
const spawnCli = (argv, name) => {
  const result = spawnSync(args.cli, argv, { encoding: 'utf8' });
  if (result.error) fail(`could not run ${args.cli}: ${result.error.message}`);
  if (result.status !== 0 && result.status !== 1) fail(`sphereguard ${name} exited ${result.status}:\n${result.stdout}${result.stderr}`);
  log(`sphereguard ${name} exited ${result.status}`);
  return result;
};
if (replanMode) fs.rmSync(runDir, { recursive: true, force: true });
let run = spawnCli(cliArgs, planMode ? 'plan' : 'bridge');
if (replanMode) run = spawnCli(['replan', '--run', runDir, '--scene', args.replan, '--out', out], 'replan');
const written = planMode ? ['report.html', 'env_spheres.csv', 'plan.csv', 'plan.json']
  : ['report.html', 'joints.svg', 'distances.svg', 'env_spheres.csv', 'trajectory.csv', 'summary.json',
    ...(replanMode ? ['added_spheres.csv'] : [])];
for (const name of written) {
  if (!fs.existsSync(path.join(out, name))) fail(`${name} was not written`);
}
const rows = (name) => fs.readFileSync(path.join(out, name), 'utf8').trim().split('\n').length - 1;
const expectedEnv = rows('env_spheres.csv');
// trajectory.csv holds the whole executed motion; the report's slider and plots step through its
// cleaning waypoints (kind "waypoint"; every row in files without a kind column).
const waypointRows = (name) => {
  const [header, ...lines] = fs.readFileSync(path.join(out, name), 'utf8').trim().split('\n');
  const kind = header.split(',').indexOf('kind');
  return kind < 0 ? lines.length : lines.filter((l) => l.split(',')[kind] === 'waypoint').length;
};
const motionFile = planMode ? 'plan.csv' : 'trajectory.csv';
const expectedWaypoints = planMode ? 0 : waypointRows(motionFile);
const expectedFrames = rows(motionFile);
const html = fs.readFileSync(path.join(out, 'report.html'), 'utf8');
const dataOpen = '<script type="application/json" id="sg-data">';
const dataBegin = html.indexOf(dataOpen) + dataOpen.length;
const pageData = JSON.parse(html.slice(dataBegin, html.indexOf('</script>', dataBegin)));
// A plan's page: its verdict and its one motion stand in for summary.json's.
const planJson = planMode ? JSON.parse(fs.readFileSync(path.join(out, 'plan.json'), 'utf8')) : null;
const summary = planMode
  ? { verdict: pageData.verdict, planned_motions: [{ from: 'start', to: 'goal', status: planJson.status, waypoints: planJson.waypoints }] }
  : JSON.parse(fs.readFileSync(path.join(out, 'summary.json'), 'utf8'));
check(summary.verdict.startsWith(run.status === 0 ? 'SAFE' : planMode ? 'NOT PLANNED' : 'UNSAFE'), `exit code ${run.status} but verdict "${summary.verdict}"`);
if (args.expect) check(summary.verdict.startsWith(`${args.expect}:`), `expected a ${args.expect} verdict, got "${summary.verdict}"`);
// distances.svg: the paper's d1..d7 for its model, else one curve per moving link with spheres
// (summary.json's min_clearance_by_link) and the flange and nozzle tip; both plots mark the path's
// corners A, B, ... on the x axis, the distances a dashed line at Ds.
const distanceCurves = planMode ? 0 : summary.sphere_model === 'paper' ? summary.robot_spheres + 2
  : summary.min_clearance_by_link.filter((l) => l.moves).length + 2;
for (const [name, series] of planMode ? [] : [['joints.svg', 6], ['distances.svg', distanceCurves]]) {
  const svg = fs.readFileSync(path.join(out, name), 'utf8');
  check(svg.startsWith('<?xml') && svg.includes('<svg') && svg.trimEnd().endsWith('</svg>'), `${name} is not a complete SVG`);
  const curves = (svg.match(/<path fill="none"/g) || []).length;
  check(curves === series, `${name}: ${curves} curves, expected ${series}`);
  const markers = [...svg.matchAll(/<text class="sg-marker"[^>]*>([^<]*)</g)].map((m) => m[1]);
  check(markers.length >= 2 && markers[0] === 'A', `${name}: corner markers ${JSON.stringify(markers)}`);
  if (name === 'distances.svg') check(/class="sg-level"[^>]*><title>Ds /.test(svg), `${name} has no line at Ds`);
}
if (!planMode) {
  check(pageData.distance_groups.length === distanceCurves, `the page has ${pageData.distance_groups.length} distance groups, expected ${distanceCurves}`);
}
check(!/(src|href)\s*=\s*["']?(https?:)?\/\//i.test(html), 'report.html references a remote resource');

// The meshes and cloud points the page embeds, against the scene's own counts.
const scene = JSON.parse(fs.readFileSync(path.join(out, 'scene.json'), 'utf8'));
const certificate = JSON.parse(fs.readFileSync(path.join(out, 'certificate.json'), 'utf8'));
const sceneMeshes = scene.structure.meshes || [];
check(pageData.meshes.length === sceneMeshes.length, `the page has ${pageData.meshes.length} meshes, scene.json ${sceneMeshes.length}`);
pageData.meshes.forEach((m, i) => {
  const s = sceneMeshes[i] || {};
  check(m.name === s.name && m.triangles === s.triangle_count, `page mesh ${i} (${m.name}, ${m.triangles} triangles) is not scene.json's (${s.name}, ${s.triangle_count})`);
  check(!!m.positions_f32 !== !!m.omitted, `page mesh ${m.name}: embedded or omitted, not ${m.omitted ? 'both' : 'neither'}`);
});
const sceneClouds = certificate.clouds || [];
check(pageData.clouds.length === sceneClouds.length, `the page has ${pageData.clouds.length} clouds, certificate.json ${sceneClouds.length}`);
pageData.clouds.forEach((c, i) => {
  const s = sceneClouds[i] || {};
  check(c.points === s.points, `page cloud ${c.name}: ${c.points} points, certificate.json's ${s.cloud} ${s.points}`);
  check(c.drawn <= c.points && c.points_f32.length === 16 * c.drawn, `page cloud ${c.name}: ${c.drawn} drawn, array of ${c.points_f32.length} base64 characters`);
});
const expectedMeshes = pageData.meshes.filter((m) => m.positions_f32).length;
// The planned motions: summary.json's, in order; those solved are drawn.
const plannedMotions = summary.planned_motions || [];
const expectedPlanned = plannedMotions.filter((m) => m.status === 'solved').length;
check(pageData.planned.length === plannedMotions.length, `the page has ${pageData.planned.length} planned motions, summary.json ${plannedMotions.length}`);
pageData.planned.forEach((m, i) => {
  const s = plannedMotions[i] || {};
  check(m.from === s.from && m.to === s.to && m.status === s.status, `page planned motion ${i} (${m.from} -> ${m.to}, ${m.status}) is not summary.json's`);
  check(!m.solved || m.tip_path.length >= s.waypoints, `page planned motion ${i}: ${m.tip_path.length} tip-path points for ${s.waypoints} configurations`);
});
check(pageData.motion.length === expectedFrames, `the page has ${pageData.motion.length} frames, ${motionFile} ${expectedFrames} rows`);
if (args.planned !== undefined) check(expectedPlanned === Number(args.planned), `${expectedPlanned} planned motions solved, expected ${args.planned}`);
// The slider's frame (1-based) of waypoint w (1-based).
const frameOf = (w) => pageData.motion.findIndex((r) => r.waypoint === w) + 1;
const expectedCloudPoints = pageData.clouds.reduce((n, c) => n + c.drawn, 0);
if (args.meshes !== undefined) check(expectedMeshes === Number(args.meshes), `the page embeds ${expectedMeshes} meshes, expected ${args.meshes}`);
// The scan regions: summary.json's, all drawn (--scan-regions N when given).
const expectedRegions = (summary.scan_regions || []).length;
check((pageData.scan_regions || []).length === expectedRegions, `the page has ${(pageData.scan_regions || []).length} scan regions, summary.json ${expectedRegions}`);
if (args['scan-regions'] !== undefined) check(expectedRegions === Number(args['scan-regions']), `${expectedRegions} scan regions, expected ${args['scan-regions']}`);
if (args['cloud-points'] !== undefined) {
  check(expectedCloudPoints === Number(args['cloud-points']), `the page embeds ${expectedCloudPoints} cloud points, expected ${args['cloud-points']}`);
}
// A replan's page: its added spheres (summary.json's, added_spheres.csv's rows) and both motions.
const expectedAdded = replanMode ? rows('added_spheres.csv') : 0;
const polylinePoints = (paths) => (paths || []).filter((l) => l.length > 1).reduce((n, l) => n + l.length, 0);
const expectedOldPoints = replanMode ? polylinePoints(pageData.replan?.old_tip_paths) : 0;
const expectedNewPoints = replanMode ? polylinePoints(pageData.replan?.new_tip_paths) : 0;
check(replanMode === (pageData.replan !== undefined), `the page ${pageData.replan ? 'has' : 'has no'} replan data`);
if (replanMode) {
  check(summary.replan && summary.replan.added_spheres === expectedAdded, `summary.json's replan.added_spheres ${summary.replan?.added_spheres}, added_spheres.csv ${expectedAdded} rows`);
  check(expectedOldPoints > 1 && expectedNewPoints > 1, `the page's motions: ${expectedOldPoints} old, ${expectedNewPoints} updated points`);
}
log(`report.html ${(html.length / 1e6).toFixed(2)} MB; expecting ${expectedEnv} env spheres, ${expectedWaypoints} waypoints, ` +
  `${expectedMeshes} meshes, ${expectedCloudPoints} cloud points, ${expectedFrames} frames, ${expectedPlanned} planned motions`);

// 2. Headless Chromium with the DevTools protocol on fds 3 (to it) and 4 (from it).
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'sphereguard-chromium-'));
const width = 1400;
const height = 1120;
const browser = spawn(
  chromium,
  [
    '--headless',
    '--no-sandbox',
    '--disable-gpu',
    '--enable-unsafe-swiftshader',
    '--use-angle=swiftshader',
    '--disable-background-networking',
    '--disable-component-update',
    '--no-first-run',
    '--disable-sync',
    '--disable-quic',
    '--disable-extensions',
    '--no-default-browser-check',
    '--hide-scrollbars',
    '--mute-audio',
    `--user-data-dir=${profile}`,
    `--window-size=${width},${height}`,
    ...(args['no-webgl'] ? ['--disable-3d-apis'] : []),
    '--remote-debugging-pipe',
    'about:blank',
  ],
  { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] },
);
let browserLog = '';
browser.stderr.on('data', (chunk) => {
  browserLog = (browserLog + chunk).slice(-20000);
});
const toBrowser = browser.stdio[3];
const fromBrowser = browser.stdio[4];

let nextId = 1;
const pending = new Map();
const events = [];
let buffer = Buffer.alloc(0);
fromBrowser.on('data', (chunk) => {
  buffer = Buffer.concat([buffer, chunk]);
  for (let end; (end = buffer.indexOf(0)) >= 0; ) {
    const message = JSON.parse(buffer.subarray(0, end).toString('utf8'));
    buffer = buffer.subarray(end + 1);
    if (message.id && pending.has(message.id)) {
      const { resolve, reject, method } = pending.get(message.id);
      pending.delete(message.id);
      if (message.error) reject(new Error(`${method}: ${message.error.message}`));
      else resolve(message.result);
    } else if (message.method) {
      events.push(message);
    }
  }
});
function send(method, params = {}, sessionId = undefined) {
  const id = nextId++;
  const message = { id, method, params };
  if (sessionId) message.sessionId = sessionId;
  return new Promise((resolve, reject) => {
    pending.set(id, { resolve, reject, method });
    toBrowser.write(`${JSON.stringify(message)}\0`);
  });
}
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

let finished = false;
const exited = new Promise((resolve) => browser.on('exit', resolve));
// Closes Chromium (politely, then by force), then removes its profile; never throws.
async function cleanup() {
  if (finished) return;
  finished = true;
  if (browser.exitCode === null && browser.signalCode === null) {
    send('Browser.close').catch(() => {});
    const closed = await Promise.race([exited.then(() => true), sleep(5000).then(() => false)]);
    if (!closed) {
      try {
        browser.kill('SIGKILL');
      } catch {}
      await Promise.race([exited, sleep(2000)]);
    }
  }
  try {
    fs.rmSync(profile, { recursive: true, force: true, maxRetries: 10, retryDelay: 200 });
  } catch (error) {
    console.warn(`WARNING: could not remove ${profile}: ${error.message}`);
  }
}
const watchdog = setTimeout(async () => {
  console.error(`FAIL: timed out after ${timeoutMs} ms\n--- chromium log (tail) ---\n${browserLog.slice(-4000)}`);
  await cleanup();
  process.exit(1);
}, timeoutMs);
browser.on('exit', (code, signal) => {
  if (!finished) {
    console.error(`FAIL: chromium exited early (${code ?? signal})\n${browserLog.slice(-4000)}`);
    process.exit(1);
  }
});

async function main() {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const page = (method, params) => send(method, params, sessionId);
  await page('Runtime.enable');
  await page('Log.enable');
  await page('Network.enable');
  await page('Page.enable');
  await page('Emulation.setDeviceMetricsOverride', { width, height, deviceScaleFactor: 1, mobile: false });
  const evaluate = async (expression) => {
    const result = await page('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true });
    if (result.exceptionDetails) {
      throw new Error(`page script failed: ${result.exceptionDetails.exception?.description || result.exceptionDetails.text}`);
    }
    return result.result.value;
  };
  const frames = () => evaluate('new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))');

  const url = pathToFileURL(path.join(out, 'report.html')).href;
  await page('Page.navigate', { url });
  log(`opened ${url}`);

  // 3. Wait for the viewer to finish building its scene (or to report an error).
  const state = `(() => { const b = document.body; return b ? { ready: b.dataset.viewerReady, error: b.dataset.viewerError,
    env: b.dataset.envSpheres, meshes: b.dataset.meshes, cloudPoints: b.dataset.cloudPoints, regions: b.dataset.scanRegions, waypoints: b.dataset.waypoints, renderer: b.dataset.renderer, gl: b.dataset.glRenderer,
    frames: b.dataset.frames, planned: b.dataset.plannedMotions, added: b.dataset.addedSpheres,
    oldPoints: b.dataset.oldMotionPoints, newPoints: b.dataset.newMotionPoints, frame: b.dataset.currentFrame, kind: b.dataset.currentKind,
    label: (document.getElementById('sg-waypoint-label') || {}).textContent, legend: [...document.querySelectorAll('#sg-legend .sg-legend-item')].map((e) => e.textContent),
    current: b.dataset.currentWaypoint, verdict: (document.getElementById('sg-verdict') || {}).textContent,
    safe: !!document.querySelector('.sg-verdict-safe') } : {}; })()`;
  let s = {};
  for (;;) {
    try {
      s = await evaluate(state);
    } catch {
      s = {};
    }
    if (s.ready === 'true' || s.error !== undefined) break;
    await sleep(100);
  }
  log(`viewer ready=${s.ready} renderer=${s.renderer} (${s.gl}) env=${s.env} meshes=${s.meshes} cloud points=${s.cloudPoints} waypoints=${s.waypoints}`);
  check(s.error === undefined, `data-viewer-error="${s.error}"`);
  check(s.ready === 'true', 'data-viewer-ready is not "true"');
  check(Number(s.env) === expectedEnv, `data-env-spheres=${s.env}, env_spheres.csv has ${expectedEnv} rows`);
  check(s.meshes === String(expectedMeshes), `data-meshes=${s.meshes}, the page embeds ${expectedMeshes} meshes`);
  check(s.cloudPoints === String(expectedCloudPoints), `data-cloud-points=${s.cloudPoints}, the page embeds ${expectedCloudPoints} cloud points`);
  check(s.regions === String(expectedRegions), `data-scan-regions=${s.regions}, summary.json has ${expectedRegions} scan regions`);
  check(Number(s.waypoints) === expectedWaypoints, `data-waypoints=${s.waypoints}, trajectory.csv has ${expectedWaypoints} waypoint rows`);
  check(Number(s.frames) === expectedFrames, `data-frames=${s.frames}, ${motionFile} has ${expectedFrames} rows`);
  check(Number(s.planned) === expectedPlanned, `data-planned-motions=${s.planned}, summary.json has ${expectedPlanned} solved planned motions`);
  check(s.added === String(expectedAdded), `data-added-spheres=${s.added}, expected ${expectedAdded}`);
  check(s.oldPoints === String(expectedOldPoints) && s.newPoints === String(expectedNewPoints),
    `data-old-motion-points=${s.oldPoints}, data-new-motion-points=${s.newPoints}, expected ${expectedOldPoints}, ${expectedNewPoints}`);
  // The legend: the cleaning path (when there is one), the scan regions (when there are any), then
  // every planned motion by its ends.
  const pathEntries = expectedWaypoints > 0 ? 1 : 0;
  const regionEntries = expectedRegions > 0 ? 1 : 0;
  const replanEntries = replanMode ? 3 : 0;
  check(s.legend.length === plannedMotions.length + pathEntries + regionEntries + replanEntries, `the legend has ${s.legend.length} entries: ${JSON.stringify(s.legend)}`);
  const addedEntry = s.legend.filter((e) => e.startsWith('added by the change'));
  check(replanMode ? addedEntry.length === 1 && addedEntry[0] === `added by the change (${expectedAdded} spheres)` : addedEntry.length === 0,
    `legend entries for the added spheres: ${JSON.stringify(addedEntry)}`);
  if (replanMode) {
    const tail = s.legend.slice(-2);
    check(tail[0].startsWith("old run's motion") && tail[1].startsWith("updated run's motion"), `the legend's motions: ${JSON.stringify(tail)}`);
    const changes = await evaluate(`(() => { const t = document.getElementById('sg-changes'); if (!t) return null;
      const cell = (key) => { const row = [...t.rows].find((r) => r.cells[0].textContent === key); return row ? row.cells[1].textContent : null; };
      return { title: (document.getElementById('sg-changes-title') || {}).textContent, added: cell('spheres added'), broken: cell('waypoints broken') }; })()`);
    check(changes && changes.title === 'What changed', `the "What changed" table: ${JSON.stringify(changes)}`);
    const broken = summary.replan.broken_waypoints.length ? summary.replan.broken_waypoints.join(', ') : 'none';
    check(changes && changes.added.startsWith(`${expectedAdded}`) && changes.broken === broken,
      `the "What changed" table says ${JSON.stringify(changes)}, summary.json ${expectedAdded} added, waypoints broken ${broken}`);
  }
  const replanToggles = await evaluate(`['added', 'old-motion', 'new-motion'].filter((n) => document.getElementById('sg-toggle-' + n)).length`);
  check(replanToggles === (replanMode ? 3 : 0), `the page has ${replanToggles} of the replan's toggles`);
  if (regionEntries) {
    const entry = s.legend[pathEntries] || '';
    check(entry.startsWith(`scan regions off the CAD (${expectedRegions},`), `legend entry "${entry}" does not name the ${expectedRegions} scan regions`);
  }
  plannedMotions.forEach((m, i) => {
    const entry = s.legend[i + pathEntries + regionEntries] || '';
    check(entry.includes(`${m.from} -> ${m.to}`), `legend entry "${entry}" does not name ${m.from} -> ${m.to}`);
  });
  check(s.verdict === summary.verdict, `page verdict "${s.verdict}" != summary.json "${summary.verdict}"`);
  check(s.safe === summary.verdict.startsWith('SAFE'), 'verdict colour does not match the verdict');
  if (args['no-webgl']) {
    check(s.renderer === '2d', `without WebGL the page should use its 2D fallback, got "${s.renderer}"`);
  } else if (s.renderer !== 'webgl2') {
    console.warn(`WARNING: WebGL 2 was not available, the page used its 2D fallback (${s.renderer})`);
  }

  // The axes triad (x, y, z) and the scale bar over the view: a round length, 30-300 px long.
  const overlay = await evaluate(`(() => { const bar = document.querySelector('#sg-viewport .sg-scalebar');
    return { axes: [...document.querySelectorAll('#sg-viewport .sg-axes line')].map((l) => l.dataset.axis).sort().join(','),
      metres: bar ? Number(bar.dataset.lengthM) : 0, px: bar ? Number(bar.dataset.px) : 0,
      label: bar ? bar.textContent : '' }; })()`);
  check(overlay.axes === 'x,y,z', `the view's axes triad has axes "${overlay.axes}"`);
  const digits = Number(String(overlay.metres).replace(/[0.]/g, '').slice(0, 1));
  check(overlay.metres > 0 && [1, 2, 5].includes(digits) && overlay.px >= 30 && overlay.px <= 300 && / m+$/.test(overlay.label),
    `the scale bar: ${overlay.metres} m, ${overlay.px} px, "${overlay.label}"`);

  // 4. Use the controls: slider, play/pause, a click on a plot, every toggle.
  // The slider steps through every row of trajectory.csv: home, planned, waypoints, planned, home.
  const n = expectedWaypoints;
  const mid = Math.max(1, Math.round(n / 2));
  // The frame to play from: waypoint mid's, or the first of a page without waypoints.
  const startFrame = n > 0 ? frameOf(mid) : 1;
  const slideTo = (frame) => evaluate(`(() => { const s = document.getElementById('sg-slider'); s.value = '${frame}';
    s.dispatchEvent(new Event('input', { bubbles: true })); })()`);
  await slideTo(startFrame);
  s = await evaluate(state);
  if (n > 0) {
    check(s.current === String(mid), `slider to the frame of waypoint ${mid}: data-current-waypoint=${s.current}`);
    check(s.kind === 'waypoint' && s.label.startsWith(`waypoint ${mid} / ${n}`), `waypoint ${mid}: kind ${s.kind}, label "${s.label}"`);
  } else {
    check(s.frame === '1' && s.kind === pageData.motion[0].kind, `slider to frame 1: frame ${s.frame}, kind ${s.kind}`);
  }
  const plannedFrame = pageData.motion.findIndex((r) => r.kind === 'planned') + 1;
  if (expectedPlanned > 0) check(plannedFrame > 0, 'no planned row among the frames although motions were planned');
  if (plannedFrame > 0) {
    await slideTo(plannedFrame);
    s = await evaluate(state);
    const m = pageData.planned[pageData.motion[plannedFrame - 1].planned];
    check(s.frame === String(plannedFrame) && s.kind === 'planned' && s.current === '0',
      `slider to planned frame ${plannedFrame}: frame ${s.frame}, kind ${s.kind}, waypoint ${s.current}`);
    check(s.label.startsWith(`planned ${m.from} -> ${m.to}`), `planned frame label "${s.label}"`);
    const tableText = await evaluate(`document.getElementById('sg-wp-table').textContent`);
    check(tableText.includes(`planned motion ${m.from} -> ${m.to}`), `the frame table does not name the planned motion: ${tableText.slice(0, 200)}`);
    await slideTo(startFrame);
  }
  const rowsShown = await evaluate(`document.querySelectorAll('#sg-wp-table tr').length`);
  check(rowsShown >= 3, `the waypoint table shows ${rowsShown} rows`);
  if (expectedFrames - startFrame >= 2) {
    // Playing steps every 120 ms, but a frame of a large scene on a software rasteriser can take
    // longer: wait (up to 10 s) for the first steps rather than a fixed time.
    await evaluate(`document.getElementById('sg-play').click()`);
    const playing = Date.now();
    do {
      await sleep(200);
      s = await evaluate(state);
    } while (Number(s.frame) <= startFrame && Date.now() - playing < 10000);
    await evaluate(`document.getElementById('sg-play').click()`);
    s = await evaluate(state);
    check(Number(s.frame) > startFrame, `play did not advance the frame (still ${s.frame})`);
  }
  const hasPlots = await evaluate(`!!document.getElementById('sg-plot-joints')`);
  check(hasPlots === !planMode, `the page ${hasPlots ? 'has' : 'has no'} plots`);
  const clicked = !hasPlots ? { current: 0, cursor: 0, expected: 0, spacing: 1 } : await evaluate(`(() => { const svg = document.getElementById('sg-plot-joints');
    const r = svg.getBoundingClientRect(); const first = Number(svg.dataset.xFirst), last = Number(svg.dataset.xLast);
    const vb = svg.viewBox.baseVal; const x = r.left + (first + 0.25 * (last - first)) / vb.width * r.width;
    svg.dispatchEvent(new MouseEvent('click', { clientX: x, clientY: r.top + r.height / 2, bubbles: true }));
    const cursor = svg.querySelector('.sg-cursor').getAttribute('x1');
    return { current: document.body.dataset.currentWaypoint, cursor: Number(cursor),
      expected: first + 0.25 * (last - first), spacing: (last - first) / Math.max(1, ${n} - 1) }; })()`);
  check(!hasPlots || n < 2 || Number(clicked.current) === Math.round(0.25 * (n - 1)) + 1, `plot click chose waypoint ${clicked.current}`);
  check(!hasPlots || n < 2 || Math.abs(clicked.cursor - clicked.expected) <= 0.5 * clicked.spacing + 0.2,
    `plot cursor at ${clicked.cursor}, expected near ${clicked.expected.toFixed(1)}`);
  const layerNames = ['structure', 'meshes', 'clouds', 'scan-regions', 'env', 'surface', 'robot', 'robot-spheres', 'path', 'planned',
    ...(replanMode ? ['added', 'old-motion', 'new-motion'] : [])];
  for (const name of layerNames) {
    await evaluate(`(() => { const b = document.getElementById('sg-toggle-${name}'); if (!b.disabled) { b.click(); b.click(); } })()`);
  }
  await evaluate(`document.getElementById('sg-toggle-surface').click()`);
  await frames();
  await evaluate(`document.getElementById('sg-toggle-surface').click()`);

  // The meshes and clouds show: with the environment spheres (which cover them) hidden, the view
  // changes when their layer is switched off; a layer with nothing in it has a disabled toggle.
  const viewport = await evaluate(`(() => { window.scrollTo(0, 0); const r = document.getElementById('sg-viewport').getBoundingClientRect();
    return { x: r.left, y: r.top, width: r.width, height: r.height, scale: 1 }; })()`);
  const viewShot = async () => {
    await frames();
    return (await page('Page.captureScreenshot', { format: 'png', clip: viewport })).data;
  };
  const toggle = (name) => evaluate(`document.getElementById('sg-toggle-${name}').click()`);
  await toggle('env');
  const drawnLayers = [['meshes', expectedMeshes], ['clouds', expectedCloudPoints], ['scan-regions', expectedRegions], ['planned', expectedPlanned],
    ...(replanMode ? [['added', expectedAdded], ['old-motion', expectedOldPoints], ['new-motion', expectedNewPoints]] : [])];
  for (const [name, drawn] of drawnLayers) {
    const disabled = await evaluate(`document.getElementById('sg-toggle-${name}').disabled`);
    check(disabled === (drawn === 0), `the ${name} toggle is ${disabled ? '' : 'not '}disabled with ${drawn} drawn`);
    if (drawn === 0) continue;
    const on = await viewShot();
    await toggle(name);
    const off = await viewShot();
    await toggle(name);
    check(on !== off, `switching the ${name} layer off does not change the view`);
  }
  await toggle('env');

  // 5. The screenshot, at a waypoint worth showing.
  const shown = Math.min(n, Math.max(1, Number(args.waypoint || mid)));
  const shownFrame = n > 0 ? frameOf(shown) : Math.max(1, Math.round(expectedFrames / 2));
  await evaluate(`(() => { const s = document.getElementById('sg-slider'); s.value = '${shownFrame}';
    s.dispatchEvent(new Event('input', { bubbles: true })); window.scrollTo(0, 0); })()`);
  await frames();
  await sleep(300);
  await frames();
  const shot = await page('Page.captureScreenshot', { format: 'png' });
  const png = path.join(out, 'report.png');
  fs.writeFileSync(png, Buffer.from(shot.data, 'base64'));
  if (args['copy-screenshot']) fs.copyFileSync(png, args['copy-screenshot']);
  const stats = await evaluate(`(async () => {
    const image = new Image(); image.src = 'data:image/png;base64,${shot.data}'; await image.decode();
    const canvas = document.createElement('canvas'); canvas.width = image.width; canvas.height = image.height;
    const ctx = canvas.getContext('2d'); ctx.drawImage(image, 0, 0);
    const spread = (x0, y0, w, h) => { const d = ctx.getImageData(x0, y0, w, h).data; let s = 0, s2 = 0; const colours = new Set();
      for (let i = 0; i < d.length; i += 4) { const l = 0.2126 * d[i] + 0.7152 * d[i + 1] + 0.0722 * d[i + 2]; s += l; s2 += l * l;
        if (colours.size < 5000) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]); }
      const n = d.length / 4; return { std: Math.sqrt(Math.max(0, s2 / n - (s / n) ** 2)), colours: colours.size }; };
    const v = document.getElementById('sg-viewport').getBoundingClientRect();
    return { width: image.width, height: image.height, page: spread(0, 0, image.width, image.height),
      view: spread(Math.round(v.left) + 2, Math.round(v.top) + 2, Math.round(v.width) - 4, Math.round(v.height) - 4) }; })()`);
  log(`screenshot ${png}: ${stats.width}x${stats.height}, luminance std ${stats.page.std.toFixed(1)} (page), ` +
    `${stats.view.std.toFixed(1)} (3D view), ${stats.view.colours} colours in the view`);
  check(stats.page.std > 20, `the screenshot looks blank (luminance std ${stats.page.std.toFixed(1)} <= 20)`);
  check(stats.view.std > 8 && stats.view.colours > 50, `the 3D view looks blank (std ${stats.view.std.toFixed(1)}, ${stats.view.colours} colours)`);

  // 6. Console errors, exceptions and requests, over the whole visit.
  await sleep(100);
  s = await evaluate(state);
  check(s.error === undefined, `data-viewer-error="${s.error}" after using the controls`);
  for (const e of events) {
    if (e.method === 'Runtime.exceptionThrown') {
      failures.push(`uncaught exception: ${e.params.exceptionDetails.exception?.description || e.params.exceptionDetails.text}`);
    } else if (e.method === 'Runtime.consoleAPICalled' && (e.params.type === 'error' || e.params.type === 'assert')) {
      failures.push(`console.${e.params.type}: ${e.params.args.map((a) => a.value ?? a.description).join(' ')}`);
    } else if (e.method === 'Log.entryAdded' && e.params.entry.level === 'error') {
      failures.push(`browser error (${e.params.entry.source}): ${e.params.entry.text} ${e.params.entry.url || ''}`);
    } else if (e.method === 'Network.requestWillBeSent' && !/^(file|data|blob|about):/.test(e.params.request.url)) {
      failures.push(`network request: ${e.params.request.url}`);
    }
  }
  const warnings = events.filter((e) => e.method === 'Runtime.consoleAPICalled' && e.params.type === 'warning').length;
  log(`${events.length} protocol events, ${warnings} console warnings`);
}

main()
  .catch((error) => failures.push(`test error: ${error.message}`))
  .finally(async () => {
    clearTimeout(watchdog);
    await cleanup();
    if (failures.length) {
      for (const f of failures) console.error(`FAIL: ${f}`);
      process.exit(1);
    }
    log(`report browser test passed (${path.join(out, 'report.png')})`);
    process.exit(0);
  });
