// The page's controls: the slider and play button over the motion's frames, layer toggles (boxes,
// meshes, clouds, scan regions, environment spheres, surface, robot, its spheres, path, planned motions), the
// legend, the current-frame table and the cursors of the two Fig. 8 plots (inline SVG written by
// the C++ report).
import {
  ADDED_COLOUR,
  drawnPlanned,
  NEW_MOTION_COLOUR,
  OLD_MOTION_COLOUR,
  plannedColour,
  replanData,
  SCAN_REGION_COLOUR,
  scanRegions,
} from './data.js';

/** The layers, by the ids of their toggles (#sg-toggle-NAME, written by the C++ report). */
export const LAYERS = [
  'structure', 'meshes', 'clouds', 'scan-regions', 'env', 'surface', 'robot', 'robot-spheres', 'path', 'planned',
  'added', 'old-motion', 'new-motion', // a replan's report only
];

// Why a layer's toggle is disabled (the view has nothing to show in it), or '' when it is not.
function emptyLayerReason(name, view, data) {
  if (name === 'surface' && !view.hasSurface) {
    return data.surface && data.surface.omitted
      ? `virtual surface left out: ${data.surface.omitted}`
      : 'this report has no virtual-surface mesh';
  }
  if (name === 'meshes' && view.meshCount === 0) {
    const omitted = (data.meshes || []).filter((m) => m.omitted);
    return omitted.length
      ? `structure meshes left out: ${omitted.map((m) => `${m.name}: ${m.omitted}`).join('; ')}`
      : 'this scene has no structure mesh';
  }
  if (name === 'path' && data.waypoints.length === 0) return 'this report has no cleaning path';
  if (name === 'planned' && view.plannedCount === 0) {
    return (data.planned || []).length ? 'no planned motion was solved' : 'this run planned no motion';
  }
  if (name === 'scan-regions' && view.scanRegions === 0) {
    return (data.clouds || []).length ? 'the scans found nothing off the CAD' : 'this scene has no scanned cloud';
  }
  if (name === 'added' && !view.addedCount) return 'the change added no environment sphere';
  if (name === 'old-motion' && !view.oldMotionPoints) return 'the old run has no executed motion to draw';
  if (name === 'new-motion' && !view.newMotionPoints) return 'the updated run has no executed motion to draw';
  if (name === 'clouds' && view.cloudPoints === 0) {
    return (data.clouds || []).length ? 'no cloud point fits the report' : 'this scene has no scanned cloud';
  }
  return '';
}

/** Wires the layer toggles to view.setVisible; a layer with nothing to show gets a disabled toggle. */
export function setupToggles(root, view, data) {
  for (const name of LAYERS) {
    const box = root.getElementById(`sg-toggle-${name}`);
    if (!box) continue;
    const reason = emptyLayerReason(name, view, data);
    if (reason) {
      box.disabled = true;
      box.parentElement.title = reason;
    }
    view.setVisible(name, box.checked);
    box.addEventListener('change', () => view.setVisible(name, box.checked));
  }
}

const fmt = (v, digits) => (v === null || v === undefined ? '-' : Number(v).toFixed(digits));

function cell(row, tag, text, className) {
  const element = document.createElement(tag);
  element.textContent = text;
  if (className) element.className = className;
  row.appendChild(element);
}

/** One line naming frame f: "waypoint 5 / 88", "planned home -> waypoint 1 (2 / 4)", "home". */
export function frameLabel(data, f) {
  if (f.waypoint > 0) return `waypoint ${f.waypoint} / ${data.waypoints.length}${f.solved ? '' : ' (FAILED)'}`;
  const m = f.planned >= 0 ? data.planned[f.planned] : null;
  if (m) return `planned ${m.from} -> ${m.to} (${f.step} / ${f.steps})`;
  return f.kind;
}

/** Fills the current-frame table: a waypoint's target, joints and distances, else the row's joints. */
export function fillWaypointTable(table, data, f) {
  table.replaceChildren();
  const add = (key, value, className) => {
    const row = table.insertRow();
    cell(row, 'th', key);
    cell(row, 'td', value, className);
  };
  if (f.t_s !== null && f.t_s !== undefined) add('t (s)', fmt(f.t_s, 3));
  if (!(f.waypoint > 0)) {
    const m = f.planned >= 0 ? data.planned[f.planned] : null;
    add('kind', m ? `planned motion ${m.from} -> ${m.to}` : f.kind, 'sg-ok');
    if (m) add('configuration', `${f.step} of ${f.steps} between its ends`);
    (f.q_deg || []).forEach((q, j) => add(`q${j + 1} (deg)`, fmt(q, 1)));
    return;
  }
  const w = data.waypoints[f.waypoint - 1];
  add('status', w.solved ? 'solved and verified' : `FAILED: ${w.failure || 'no pose'}`, w.solved ? 'sg-ok' : 'sg-bad');
  add('target (m)', w.target.map((v) => fmt(v, 3)).join(', '));
  add('normal', w.normal.map((v) => fmt(v, 2)).join(', '));
  w.q_deg.forEach((q, j) => add(`q${j + 1} (deg)`, w.solved ? fmt(q, 1) : `${fmt(q, 1)} (last iterate)`));
  distanceRows(data, w.d).forEach(([label, d, closest]) => {
    add(`${label} (m)`, closest ? `${fmt(d, 4)} (${closest})` : fmt(d, 4), d !== null && d <= 0 ? 'sg-bad' : '');
  });
}

/**
 * The current frame's distances as [label, value (m) or null, closest column's label or ''] rows:
 * one per distance group (the paper's d1..d7, else the smallest per moving link, then the flange and
 * the nozzle tip), or one per column in data without groups.
 */
export function distanceRows(data, d) {
  const groups = data.distance_groups && data.distance_groups.length
    ? data.distance_groups
    : d.map((_, k) => ({ label: data.distance_labels[k] || `d${k + 1}`, columns: [k] }));
  return groups.map((g) => {
    let best = null;
    let closest = -1;
    for (const k of g.columns) {
      const v = d[k];
      if (v !== null && v !== undefined && (best === null || v < best)) {
        best = v;
        closest = k;
      }
    }
    const name = g.columns.length > 1 && closest >= 0 ? data.distance_labels[closest] || `d${closest + 1}` : '';
    return [g.label, best, name];
  });
}

/**
 * The legend of the view: the cleaning path, the scan regions, each planned motion in its colour,
 * and on a replan's report the added spheres and the old and updated motions.
 */
export function fillLegend(element, data) {
  if (!element) return;
  element.replaceChildren();
  const entry = (colour, text, title, dashed = false) => {
    const item = document.createElement('div');
    item.className = 'sg-legend-item';
    const swatch = document.createElement('span');
    swatch.className = 'sg-swatch';
    if (!colour) swatch.classList.add('sg-swatch-none');
    else if (dashed) {
      swatch.classList.add('sg-swatch-dashed');
      swatch.style.borderTopColor = colour;
    } else swatch.style.background = colour;
    item.append(swatch, document.createTextNode(text));
    if (title) item.title = title;
    element.appendChild(item);
  };
  if (data.waypoints.length) entry('#111827', 'cleaning path (targets)');
  const regions = scanRegions(data);
  if (regions.length) {
    const far = Math.max(...regions.map((r) => r.max_deviation_m));
    entry(SCAN_REGION_COLOUR, `scan regions off the CAD (${regions.length}, up to ${(1e3 * far).toFixed(0)} mm)`);
  }
  const drawn = new Set(drawnPlanned(data).map((m) => m.index));
  (data.planned || []).forEach((m, i) => {
    if (drawn.has(i)) entry(plannedColour(i), `planned ${m.from} -> ${m.to} (nozzle tip)`, m.message);
    else entry(null, `${m.from} -> ${m.to}: ${m.status}, not drawn`, m.message);
  });
  const replan = replanData(data);
  if (replan) {
    const n = replan.changes.added_spheres ?? replan.added.size;
    entry(ADDED_COLOUR, `added by the change (${n} spheres)`);
    entry(OLD_MOTION_COLOUR, "old run's motion (nozzle tip, dashed)", '', true);
    entry(NEW_MOTION_COLOUR, "updated run's motion (nozzle tip)");
  }
}

/**
 * Moves the dashed cursor of every plot to waypoint coordinate x (0-based, fractional between two
 * waypoints); clicks on a plot call pick(i) with the waypoint i (0-based) nearest the click.
 */
export function setupPlots(root, count, pick) {
  const plots = [...root.querySelectorAll('svg[data-count]')];
  for (const svg of plots) {
    const first = Number(svg.dataset.xFirst);
    const last = Number(svg.dataset.xLast);
    svg.style.cursor = 'crosshair';
    svg.addEventListener('click', (event) => {
      const matrix = svg.getScreenCTM();
      if (!matrix || count < 1) return;
      const point = new DOMPoint(event.clientX, event.clientY).matrixTransform(matrix.inverse());
      const t = count > 1 ? (point.x - first) / (last - first) : 0;
      pick(Math.min(count - 1, Math.max(0, Math.round(t * (count - 1)))));
    });
  }
  return (x) => {
    for (const svg of plots) {
      const first = Number(svg.dataset.xFirst);
      const last = Number(svg.dataset.xLast);
      const at = count > 1 ? first + (x / (count - 1)) * (last - first) : (first + last) / 2;
      const cursor = svg.querySelector('.sg-cursor');
      if (cursor) {
        cursor.setAttribute('x1', at.toFixed(1));
        cursor.setAttribute('x2', at.toFixed(1));
      }
    }
  };
}

/** Play/pause through the frames, one every `stepMs`; stops at the last one. */
export function setupPlayer(button, count, getCurrent, setCurrent, stepMs = 120) {
  let timer = null;
  const label = () => {
    button.textContent = timer ? '\u23F8 Pause' : '\u25B6 Play';
  };
  const stop = () => {
    if (timer) clearInterval(timer);
    timer = null;
    label();
  };
  button.addEventListener('click', () => {
    if (timer) {
      stop();
      return;
    }
    if (getCurrent() >= count - 1) setCurrent(0);
    timer = setInterval(() => {
      const next = getCurrent() + 1;
      if (next >= count) {
        stop();
        return;
      }
      setCurrent(next);
    }, stepMs);
    label();
  });
  return { stop, playing: () => timer !== null };
}
