// The report viewer: reads the embedded data, builds the 3D view (or a 2D fallback without WebGL),
// wires the controls, and marks <body> with data-viewer-ready, data-env-spheres, data-meshes,
// data-cloud-points, data-waypoints, data-frames, data-planned-motions, data-added-spheres,
// data-old-motion-points, data-new-motion-points (and data-viewer-error on any error) for people
// and browser tests alike.
import './style.css';

import { motionFrames, readReportData } from './data.js';
import { createView2d } from './fallback2d.js';
import { createView3d, probeWebgl } from './scene3d.js';
import { fillLegend, fillWaypointTable, frameLabel, setupPlayer, setupPlots, setupToggles } from './ui.js';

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
  const frames = motionFrames(data);
  const count = frames.length;
  const waypoints = data.waypoints.length;
  const viewport = document.getElementById('sg-viewport');
  let view = null;
  let reason = 'no WebGL 2 context';
  const webgl = probeWebgl();
  body.dataset.glRenderer = webgl.renderer;
  if (webgl.available) {
    try {
      view = createView3d(viewport, data, frames, { software: webgl.software });
    } catch (error) {
      reason = error && error.message ? error.message : String(error);
      viewport.querySelectorAll('canvas').forEach((canvas) => canvas.remove());
    }
  }
  if (!view) view = createView2d(viewport, data, frames, reason);
  body.dataset.renderer = view.kind;
  fillLegend(document.getElementById('sg-legend'), data);

  const slider = document.getElementById('sg-slider');
  const label = document.getElementById('sg-waypoint-label');
  const title = document.getElementById('sg-frame-title');
  const table = document.getElementById('sg-wp-table');
  // The frame of each waypoint (0-based), for plot clicks.
  const frameOf = [];
  frames.forEach((f, i) => {
    if (f.waypoint > 0) frameOf[f.waypoint - 1] = i;
  });
  let current = 0;
  let moveCursors = () => {};
  const setCurrent = (i) => {
    if (count === 0) return;
    current = Math.min(count - 1, Math.max(0, i));
    slider.value = String(current + 1);
    const f = frames[current];
    const text = frameLabel(data, f);
    label.textContent = `${text} \u00b7 frame ${current + 1} / ${count}`;
    label.classList.toggle('sg-bad', !f.solved);
    title.textContent = text.charAt(0).toUpperCase() + text.slice(1);
    fillWaypointTable(table, data, f);
    moveCursors(f.x);
    view.setFrame(f);
    body.dataset.currentFrame = String(current + 1);
    body.dataset.currentKind = f.kind;
    body.dataset.currentWaypoint = String(f.waypoint > 0 ? f.waypoint : 0);
  };
  moveCursors = setupPlots(document, waypoints, (w) => {
    if (frameOf[w] !== undefined) setCurrent(frameOf[w]);
  });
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
  body.dataset.scanRegions = String(view.scanRegions);
  body.dataset.waypoints = String(waypoints);
  body.dataset.frames = String(count);
  body.dataset.plannedMotions = String(view.plannedCount);
  body.dataset.addedSpheres = String(view.addedCount || 0);
  body.dataset.oldMotionPoints = String(view.oldMotionPoints || 0);
  body.dataset.newMotionPoints = String(view.newMotionPoints || 0);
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
