// Without WebGL: a 2D side view (y to the right, z up, seen from +x) on a canvas, with a notice.
// Same interface as the 3D view, so the rest of the page works unchanged.
import { decodeFloat32, focusBounds } from './data.js';

export function createView2d(container, data, reason) {
  const notice = document.createElement('div');
  notice.className = 'sg-notice';
  notice.textContent = `WebGL is not available here (${reason}): a 2D side view (y right, z up) is shown instead.`;
  const canvas = document.createElement('canvas');
  container.append(canvas, notice);
  const ctx = canvas.getContext('2d');
  const env = decodeFloat32(data.env_spheres.centers_f32);
  const envCount = Math.floor(env.length / 3);
  const visible = { structure: true, env: true, surface: false, robot: true, 'robot-spheres': true, path: true };
  let current = 0;

  // Frame the robot, the path and the structure.
  const { min, max } = focusBounds(data);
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
    if (visible.env) {
      ctx.fillStyle = 'rgba(224, 160, 64, 0.5)';
      const r = Math.max(1, data.env_spheres.radius * scale);
      for (let i = 0; i < envCount; ++i) {
        ctx.beginPath();
        ctx.arc(X(env[3 * i + 1]), Y(env[3 * i + 2]), r, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
    if (visible.path) {
      ctx.strokeStyle = '#111827';
      ctx.beginPath();
      data.waypoints.forEach((w, i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, X(w.target[1]), Y(w.target[2])));
      ctx.stroke();
    }
    const w = data.waypoints[current];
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
    hasSurface: false,
    setWaypoint(i) {
      current = i;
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
