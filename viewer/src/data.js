// Reads the report's embedded data (<script type="application/json" id="sg-data">) and decodes its
// base64 little-endian arrays.

/** The parsed report data (format 1, see viewer/README.md). */
export function readReportData(doc = document) {
  const element = doc.getElementById('sg-data');
  if (!element) throw new Error('sphereguard report: the data block #sg-data is missing');
  const data = JSON.parse(element.textContent);
  if (data.format !== 1) throw new Error(`sphereguard report: unknown data format ${data.format}`);
  return data;
}

function bytesOf(base64) {
  const text = atob(base64 || '');
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return bytes;
}

const littleEndian = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/** base64 of little-endian float32 values -> Float32Array. */
export function decodeFloat32(base64) {
  const bytes = bytesOf(base64);
  if (littleEndian) return new Float32Array(bytes.buffer, 0, bytes.length >> 2);
  const view = new DataView(bytes.buffer);
  const out = new Float32Array(bytes.length >> 2);
  for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
  return out;
}

/** base64 of little-endian uint32 values -> Uint32Array. */
export function decodeUint32(base64) {
  const bytes = bytesOf(base64);
  if (littleEndian) return new Uint32Array(bytes.buffer, 0, bytes.length >> 2);
  const view = new DataView(bytes.buffer);
  const out = new Uint32Array(bytes.length >> 2);
  for (let i = 0; i < out.length; ++i) out[i] = view.getUint32(4 * i, true);
  return out;
}

/** Axis-aligned bounds {min, max} of the parts of the scene that the camera should frame. */
export function focusBounds(data) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  const add = (p) => {
    if (!p) return;
    for (let k = 0; k < 3; ++k) {
      min[k] = Math.min(min[k], p[k]);
      max[k] = Math.max(max[k], p[k]);
    }
  };
  add(data.robot.base);
  for (const w of data.waypoints) {
    add(w.target);
    if (w.pose) w.pose.skeleton.forEach(add);
  }
  for (const row of data.motion || []) {
    if (row.pose) row.pose.skeleton.forEach(add);
  }
  for (const m of data.planned || []) (m.tip_path || []).forEach(add);
  if (!Number.isFinite(min[0])) {
    for (const b of data.boxes) add(b.center);
  }
  if (!Number.isFinite(min[0])) return { min: [-1, -1, -1], max: [1, 1, 1] };
  return { min, max };
}

/** The colour of scanned cloud i (CSS hex), the same in the 3D and the 2D view. */
export function cloudColour(i) {
  const palette = ['#d6336c', '#0ca678', '#7048e8', '#ae3ec9', '#1c7ed6', '#5c940d'];
  return palette[i % palette.length];
}

/** The colour of the scan regions (where the scans found more than the CAD), both views. */
export const SCAN_REGION_COLOUR = '#00b4d8'; // cyan: apart from the orange spheres and the clouds

/** The scan regions of the data: [{cloud, points, max_deviation_m, min, max, ...}], [] for none. */
export function scanRegions(data) {
  return (data.scan_regions || []).filter((r) => Array.isArray(r.min) && Array.isArray(r.max));
}

/** The structure meshes that the report embeds (those without `omitted`). */
export function drawnMeshes(data) {
  return (data.meshes || []).filter((m) => m.positions_f32 && m.indices_u32);
}

/** The colour of planned motion i (CSS hex), the same in the 3D and the 2D view and the legend. */
export function plannedColour(i) {
  const palette = ['#9333ea', '#0891b2', '#ea580c', '#be123c', '#4d7c0f', '#1d4ed8'];
  return palette[i % palette.length];
}

/** The planned motions drawn: solved ones with a nozzle-tip path of two points or more. */
export function drawnPlanned(data) {
  return (data.planned || [])
    .map((m, i) => ({ ...m, index: i }))
    .filter((m) => m.solved && (m.tip_path || []).length > 1);
}

/**
 * The frames the slider and the play button step through, one per row of the motion (the rows
 * of trajectory.csv or plan.csv): {kind, waypoint (1-based, 0 = none), planned (index in
 * data.planned, -1 = none), step and steps (of a planned row within its motion), t_s, pose,
 * solved, q_deg, x (where the plots' cursor goes: the 0-based waypoint, fractional between two)}.
 */
export function motionFrames(data) {
  const frames = (data.motion || []).map((row) => {
    const w = row.waypoint > 0 ? data.waypoints[row.waypoint - 1] : null;
    return {
      kind: row.kind,
      waypoint: row.waypoint,
      planned: row.planned,
      t_s: row.t_s,
      pose: w ? w.pose : row.pose,
      solved: w ? w.solved : !!row.pose,
      q_deg: w ? w.q_deg : row.q_deg,
      step: 0,
      steps: 0,
      x: 0,
    };
  });
  // Planned rows: their place within their motion.
  for (let i = 0; i < frames.length; ) {
    let end = i;
    if (frames[i].planned >= 0) {
      while (end + 1 < frames.length && frames[end + 1].planned === frames[i].planned) ++end;
      for (let k = i; k <= end; ++k) {
        frames[k].step = k - i + 1;
        frames[k].steps = end - i + 1;
      }
    }
    i = end + 1;
  }
  // The plots' coordinate: a waypoint's own; between the waypoints around it for the other rows.
  let previous = -1;
  for (let i = 0; i < frames.length; ++i) {
    if (frames[i].waypoint > 0) {
      previous = i;
      frames[i].x = frames[i].waypoint - 1;
      continue;
    }
    let next = i + 1;
    while (next < frames.length && !(frames[next].waypoint > 0)) ++next;
    if (previous >= 0 && next < frames.length) {
      const a = frames[previous].waypoint - 1;
      const b = frames[next].waypoint - 1;
      frames[i].x = a + ((b - a) * (i - previous)) / (next - previous);
    } else if (next < frames.length) {
      frames[i].x = frames[next].waypoint - 1;
    } else if (previous >= 0) {
      frames[i].x = frames[previous].waypoint - 1;
    }
  }
  return frames;
}

/** The colour of the environment spheres a change added (a replan's report), both views and the legend. */
export const ADDED_COLOUR = '#ff1744'; // red: apart from the orange spheres, the scan regions and the motions

/** The colours of the executed nozzle-tip paths on a replan's report: the old run's (muted, dashed), the updated run's. */
export const OLD_MOTION_COLOUR = '#4b5563';
export const NEW_MOTION_COLOUR = '#0f766e';

/**
 * A replan's report: {added (Set of the added spheres' indices into env_spheres' centres),
 * oldPaths and newPaths (the old and the updated run's nozzle-tip polylines, 2 points or more),
 * changes (summary.json's replan object)}; null for any other report.
 */
export function replanData(data) {
  const r = data.replan;
  if (!r) return null;
  const lines = (paths) => (paths || []).filter((line) => line.length > 1);
  return {
    added: new Set(decodeUint32(r.added_u32)),
    oldPaths: lines(r.old_tip_paths),
    newPaths: lines(r.new_tip_paths),
    changes: r.changes || {},
  };
}

/** The points of a list of polylines. */
export function pathPoints(paths) {
  return paths.reduce((n, line) => n + line.length, 0);
}
