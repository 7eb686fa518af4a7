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

/** The structure meshes that the report embeds (those without `omitted`). */
export function drawnMeshes(data) {
  return (data.meshes || []).filter((m) => m.positions_f32 && m.indices_u32);
}
