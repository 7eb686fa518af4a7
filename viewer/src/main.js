// The report viewer: reads the embedded data, builds the 3D view (or a 2D fallback without WebGL),
// wires the controls, and marks <body> with data-viewer-ready, data-env-spheres, data-meshes,
// data-cloud-points, data-waypoints (and data-viewer-error on any error) for people and browser
// tests alike.
import './style.css';

import { readReportData } from './data.js';
import { createView2d } from './fallback2d.js';
import { createView3d, probeWebgl } from './scene3d.js';
import { fillWaypointTable, setupPlayer, setupPlots, setupToggles } from './ui.js';

function markError(error) {
  const message = error && error.message ? error.message : String(error);
  if (window.sphereguardMarkError) {
    window.sphereguardMarkError(message);
  } else if (!document.body.hasAttribute('data-viewer-error')) {
    document.body.setAttribute('data-viewer-error', message);
  }
}

async function start() {
  const body = document.body;
  const data = readReportData();
  const count = data.waypoints.length;
  const viewport = document.getElementById('sg-viewport');
  let view = null;
  let reason = 'no WebGL 2 context';
  const webgl = probeWebgl();
  body.dataset.glRenderer = webgl.renderer;
  if (webgl.available) {
    try {
      view = createView3d(viewport, data, { software: webgl.software });
    } catch (error) {
      reason = error && error.message ? error.message : String(error);
      viewport.querySelectorAll('canvas').forEach((canvas) => canvas.remove());
    }
  }
  if (!view) view = createView2d(viewport, data, reason);
  body.dataset.renderer = view.kind;

  const slider = document.getElementById('sg-slider');
  const label = document.getElementById('sg-waypoint-label');
  const number = document.getElementById('sg-wp-number');
  const table = document.getElementById('sg-wp-table');
  let current = 0;
  let moveCursors = () => {};
  const setCurrent = (i) => {
    if (count === 0) return;
    current = Math.min(count - 1, Math.max(0, i));
    slider.value = String(current + 1);
    const w = data.waypoints[current];
    label.textContent = `waypoint ${current + 1} / ${count}${w.solved ? '' : ' (FAILED)'}`;
    label.classList.toggle('sg-bad', !w.solved);
    number.textContent = String(current + 1);
    fillWaypointTable(table, data, current);
    moveCursors(current);
    view.setWaypoint(current);
    body.dataset.currentWaypoint = String(current + 1);
  };
  moveCursors = setupPlots(document, count, setCurrent);
  const player = setupPlayer(document.getElementById('sg-play'), count, () => current, setCurrent);
  slider.addEventListener('input', () => {
    player.stop();
    setCurrent(Number(slider.value) - 1);
  });
  setupToggles(document, view, data);
  setCurrent(0);
  await view.whenRendered();
  body.dataset.envSpheres = String(view.envCount);
  body.dataset.meshes = String(view.meshCount);
  body.dataset.cloudPoints = String(view.cloudPoints);
  body.dataset.waypoints = String(count);
  body.dataset.viewerReady = 'true';
}

function boot() {
  start().catch((error) => {
    markError(error);
    console.error(error);
  });
}

if (document.readyState === 'loading') {
  document.addEventListener('DOMContentLoaded', boot);
} else {
  boot();
}
