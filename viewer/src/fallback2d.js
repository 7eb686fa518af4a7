// Without WebGL: a 2D side view (y to the right, z up, seen from +x) on a canvas, with a notice:
// boxes as their bounding rectangles, structure meshes as their filled triangles with outlines,
// cloud points as dots, scan regions as outlined rectangles, planned motions as their nozzle-tip
// paths; on a replan's report the added spheres in their own colour and the old (dashed) and
// updated runs' nozzle-tip paths. Same interface as the 3D view,
// so the rest of the page works unchanged.
import {
  ADDED_COLOUR,
  cloudColour,
  decodeFloat32,
  decodeUint32,
  drawnMeshes,
  drawnPlanned,
  focusBounds,
  NEW_MOTION_COLOUR,
  OLD_MOTION_COLOUR,
  pathPoints,
  plannedColour,
  replanData,
  SCAN_REGION_COLOUR,
  scanRegions,
} from './data.js';
import { createOverlay } from './overlay.js';

// Seen from +x: y to the right, z up, x towards the viewer.
const SIDE_AXES = [
  { screen: [0, 0], towards: true },
  { screen: [1, 0], towards: false },
  { screen: [0, -1], towards: false },
];

// Grows [min, max] in y and z (indices 1, 2) by the points of a flat x, y, z array.
function growYz(min, max, xyz) {
  for (let i = 0; i + 2 < xyz.length; i += 3) {
    for (let k = 1; k < 3; ++k) {
      min[k] = Math.min(min[k], xyz[i + k]);
      max[k] = Math.max(max[k], xyz[i + k]);
    }
  }
}

// Adds the triangles of a mesh, projected by X(y), Y(z), to the current path, each wound the same
// way so that one nonzero fill gives their union.
function traceTriangles(ctx, mesh, X, Y) {
  const { positions, indices } = mesh;
  for (let t = 0; t + 2 < indices.length; t += 3) {
    const a = 3 * indices[t];
    const b = 3 * indices[t + 1];
    const c = 3 * indices[t + 2];
    const ay = X(positions[a + 1]);
    const az = Y(positions[a + 2]);
    let by = X(positions[b + 1]);
    let bz = Y(positions[b + 2]);
    let cy = X(positions[c + 1]);
    let cz = Y(positions[c + 2]);
    if ((by - ay) * (cz - az) - (bz - az) * (cy - ay) < 0) [by, bz, cy, cz] = [cy, cz, by, bz];
    ctx.moveTo(ay, az);
    ctx.lineTo(by, bz);
    ctx.lineTo(cy, cz);
    ctx.closePath();
  }
}

export function createView2d(container, data, frames, reason) {
  const notice = document.createElement('div');
  notice.className = 'sg-notice';
  notice.textContent = `WebGL is not available here (${reason}): a 2D side view (y right, z up) is shown instead.`;
  const canvas = document.createElement('canvas');
  container.append(canvas, notice);
  const ctx = canvas.getContext('2d');
  const overlay = createOverlay(container);
  const env = decodeFloat32(data.env_spheres.centers_f32);
  const envCount = Math.floor(env.length / 3);
  const meshes = drawnMeshes(data).map((m) => ({
    positions: decodeFloat32(m.positions_f32),
    indices: decodeUint32(m.indices_u32),
  }));
  const clouds = (data.clouds || []).map((c, i) => ({ points: decodeFloat32(c.points_f32), colour: cloudColour(i) }));
  const cloudPoints = clouds.reduce((n, c) => n + Math.floor(c.points.length / 3), 0);
  const visible = {
    structure: true, meshes: true, clouds: true, 'scan-regions': true, env: true, surface: false, robot: true, 'robot-spheres': true, path: true,
    planned: true, added: true, 'old-motion': true, 'new-motion': true,
  };
  const replan = replanData(data);
  const added = replan ? replan.added : new Set();
  const addedCount = [...added].filter((i) => i < envCount).length;
  const planned = drawnPlanned(data);
  const regions = scanRegions(data);
  let current = null;

  // Frame the robot, the path and the structure (boxes, meshes, clouds).
  const { min, max } = focusBounds(data);
  for (const m of meshes) growYz(min, max, m.positions);
  for (const c of clouds) growYz(min, max, c.points);
  for (const b of data.boxes) {
    for (let k = 1; k < 3; ++k) {
      const h = Math.abs(b.half_extents[0] * b.rotation[k][0]) + Math.abs(b.half_extents[1] * b.rotation[k][1]) +
        Math.abs(b.half_extents[2] * b.rotation[k][2]);
      min[k] = Math.min(min[k], b.center[k] - h);
      max[k] = Math.max(max[k], b.center[k] + h);
    }
  }

  const draw = () => {
    const width = Math.max(1, container.clientWidth);
    const height = Math.max(1, container.clientHeight);
    const ratio = window.devicePixelRatio || 1;
    canvas.width = width * ratio;
    canvas.height = height * ratio;
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.fillStyle = '#f4f6f8';
    ctx.fillRect(0, 0, width, height);
    const top = notice.offsetHeight + 16; // keep the drawing clear of the notice
    const scale = 0.9 * Math.min(width / (max[1] - min[1] || 1), (height - top) / (max[2] - min[2] || 1));
    const cy = (min[1] + max[1]) / 2;
    const cz = (min[2] + max[2]) / 2;
    const X = (y) => width / 2 + (y - cy) * scale;
    const Y = (z) => top + (height - top) / 2 - (z - cz) * scale;
    overlay.update(SIDE_AXES, scale);
    if (visible.structure) {
      ctx.fillStyle = '#9aa3ad';
      for (const b of data.boxes) {
        const hy = Math.abs(b.half_extents[0] * b.rotation[1][0]) + Math.abs(b.half_extents[1] * b.rotation[1][1]) +
          Math.abs(b.half_extents[2] * b.rotation[1][2]);
        const hz = Math.abs(b.half_extents[0] * b.rotation[2][0]) + Math.abs(b.half_extents[1] * b.rotation[2][1]) +
          Math.abs(b.half_extents[2] * b.rotation[2][2]);
        ctx.fillRect(X(b.center[1] - hy), Y(b.center[2] + hz), 2 * hy * scale, 2 * hz * scale);
      }
    }
    if (visible.meshes && meshes.length) {
      ctx.beginPath();
      for (const m of meshes) traceTriangles(ctx, m, X, Y);
      ctx.fillStyle = '#9aa3ad';
      ctx.fill();
      ctx.strokeStyle = 'rgba(61, 70, 80, 0.5)';
      ctx.lineWidth = 0.5;
      ctx.stroke();
      ctx.lineWidth = 1;
    }
    if (visible.clouds) {
      for (const c of clouds) {
        ctx.fillStyle = c.colour;
        for (let i = 0; i + 2 < c.points.length; i += 3) {
          ctx.fillRect(X(c.points[i + 1]) - 0.75, Y(c.points[i + 2]) - 0.75, 1.5, 1.5);
        }
      }
    }
    const r = Math.max(1, data.env_spheres.radius * scale);
    const disc = (i) => {
      ctx.beginPath();
      ctx.arc(X(env[3 * i + 1]), Y(env[3 * i + 2]), r, 0, 2 * Math.PI);
      ctx.fill();
    };
    if (visible.env) {
      ctx.fillStyle = 'rgba(224, 160, 64, 0.5)';
      for (let i = 0; i < envCount; ++i) {
        if (!added.has(i)) disc(i);
      }
    }
    if (visible.added && addedCount) {
      ctx.fillStyle = ADDED_COLOUR;
      ctx.globalAlpha = 0.7;
      for (const i of added) {
        if (i < envCount) disc(i);
      }
      ctx.globalAlpha = 1;
    }
    if (visible['scan-regions']) {
      ctx.strokeStyle = SCAN_REGION_COLOUR;
      ctx.lineWidth = 2;
      for (const r of regions) {
        ctx.strokeRect(X(r.min[1]) - 1, Y(r.max[2]) - 1, (r.max[1] - r.min[1]) * scale + 2, (r.max[2] - r.min[2]) * scale + 2);
      }
      ctx.lineWidth = 1;
    }
    if (visible.path) {
      ctx.strokeStyle = '#111827';
      ctx.beginPath();
      data.waypoints.forEach((w, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(w.target[1]), Y(w.target[2])));
      ctx.stroke();
    }
    if (visible.planned) {
      ctx.lineWidth = 2.5;
      for (const m of planned) {
        ctx.strokeStyle = plannedColour(m.index);
        ctx.beginPath();
        m.tip_path.forEach((p, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(p[1]), Y(p[2])));
        ctx.stroke();
      }
      ctx.lineWidth = 1;
    }
    if (replan) {
      const polylines = (paths, colour, dash) => {
        ctx.strokeStyle = colour;
        ctx.lineWidth = 2;
        ctx.setLineDash(dash);
        for (const line of paths) {
          ctx.beginPath();
          line.forEach((p, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(p[1]), Y(p[2])));
          ctx.stroke();
        }
        ctx.setLineDash([]);
        ctx.lineWidth = 1;
      };
      if (visible['new-motion']) polylines(replan.newPaths, NEW_MOTION_COLOUR, []);
      if (visible['old-motion']) polylines(replan.oldPaths, OLD_MOTION_COLOUR, [6, 4]);
    }
    const w = current;
    if (w && w.pose) {
      if (visible.robot) {
        ctx.strokeStyle = w.solved ? '#374151' : '#dc2626';
        ctx.lineWidth = 4;
        ctx.beginPath();
        w.pose.skeleton.forEach((p, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(p[1]), Y(p[2])));
        ctx.lineTo(X(w.pose.tip[1]), Y(w.pose.tip[2]));
        ctx.stroke();
        ctx.lineWidth = 1;
      }
      if (visible['robot-spheres']) {
        ctx.strokeStyle = '#2563eb';
        w.pose.spheres.forEach((c, i) => {
          ctx.beginPath();
          ctx.arc(X(c[1]), Y(c[2]), data.robot.spheres[i].radius * scale, 0, 2 * Math.PI);
          ctx.stroke();
        });
      }
    }
  };
  new ResizeObserver(draw).observe(container);
  draw();
  return {
    kind: '2d',
    envCount,
    meshCount: meshes.length,
    cloudPoints,
    scanRegions: regions.length,
    plannedCount: planned.length,
    addedCount,
    oldMotionPoints: replan ? pathPoints(replan.oldPaths) : 0,
    newMotionPoints: replan ? pathPoints(replan.newPaths) : 0,
    hasSurface: false,
    setFrame(f) {
      current = f;
      draw();
    },
    setVisible(name, on) {
      visible[name] = on;
      draw();
    },
    whenRendered() {
      return Promise.resolve();
    },
  };
}
