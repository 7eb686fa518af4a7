// The 3D view (three.js, WebGL 2): structure boxes and meshes, scanned clouds (one Points each),
// environment spheres (one InstancedMesh; on a replan's report the added ones another, in their
// own colour, and the old and updated runs' nozzle-tip paths), the virtual surface, the path with
// the nozzle direction at every waypoint, the nozzle-tip path of every planned motion (a tube in
// its colour), and the robot (DH skeleton, joint axes, nozzle, collision spheres) at the current
// frame. World frame z up, m.
// Renders on demand only: nothing is drawn while nothing changes.
import {
  AmbientLight,
  AxesHelper,
  BoxGeometry,
  BufferAttribute,
  BufferGeometry,
  CatmullRomCurve3,
  Color,
  ConeGeometry,
  CylinderGeometry,
  DirectionalLight,
  DoubleSide,
  EdgesGeometry,
  Group,
  HemisphereLight,
  InstancedMesh,
  Line,
  LineBasicMaterial,
  LineSegments,
  Matrix4,
  Mesh,
  MeshLambertMaterial,
  MeshStandardMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Quaternion,
  Scene,
  SphereGeometry,
  TubeGeometry,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Line2 } from 'three/addons/lines/Line2.js';
import { LineGeometry } from 'three/addons/lines/LineGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';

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

const UP = new Vector3(0, 1, 0);

/**
 * Probes WebGL 2 (three.js needs it): {available, renderer (the GPU's name when the browser tells
 * it), software (a CPU rasteriser such as SwiftShader or llvmpipe: the view then skips MSAA)}.
 */
export function probeWebgl() {
  try {
    const canvas = document.createElement('canvas');
    const gl = canvas.getContext('webgl2');
    if (!gl) return { available: false, renderer: '', software: false };
    const info = gl.getExtension('WEBGL_debug_renderer_info');
    const renderer = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER) || '');
    const lose = gl.getExtension('WEBGL_lose_context');
    if (lose) lose.loseContext();
    return { available: true, renderer, software: /swiftshader|llvmpipe|softpipe|software/i.test(renderer) };
  } catch (error) {
    return { available: false, renderer: '', software: false };
  }
}

// Places a unit cylinder (radius 1, height 1 along y) between a and b with the given radius.
function placeCylinder(mesh, a, b, radius) {
  const dir = new Vector3().subVectors(b, a);
  const length = dir.length();
  if (length < 1e-9) {
    mesh.visible = false;
    return;
  }
  mesh.visible = true;
  mesh.position.copy(a).addScaledVector(dir, 0.5);
  mesh.quaternion.setFromUnitVectors(UP, dir.divideScalar(length));
  mesh.scale.set(radius, length, radius);
}

const v3 = (p) => new Vector3(p[0], p[1], p[2]);

function boxMatrix(box) {
  const r = box.rotation;
  const c = box.center;
  return new Matrix4().set(
    r[0][0], r[0][1], r[0][2], c[0],
    r[1][0], r[1][1], r[1][2], c[1],
    r[2][0], r[2][1], r[2][2], c[2],
    0, 0, 0, 1,
  );
}

// The structure's steel and its outlines, shared by the boxes and the meshes.
const STEEL = { color: 0x9aa3ad, metalness: 0.2, roughness: 0.75 };
const EDGE_COLOUR = 0x3d4650;

function buildStructure(data) {
  const group = new Group();
  const material = new MeshStandardMaterial(STEEL);
  const edges = new LineBasicMaterial({ color: EDGE_COLOUR });
  for (const box of data.boxes) {
    const h = box.half_extents;
    const geometry = new BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]);
    const matrix = boxMatrix(box);
    const mesh = new Mesh(geometry, material);
    const outline = new LineSegments(new EdgesGeometry(geometry), edges);
    for (const object of [mesh, outline]) {
      object.matrixAutoUpdate = false;
      object.matrix.copy(matrix);
      group.add(object);
    }
  }
  return group;
}

// One Mesh per embedded structure mesh (flat-shaded, double-sided: open meshes are sheets), with
// its feature edges (faces meeting at more than 30 deg) outlined like the boxes' edges.
function buildMeshes(data) {
  const group = new Group();
  const material = new MeshStandardMaterial({ ...STEEL, flatShading: true, side: DoubleSide });
  const edges = new LineBasicMaterial({ color: EDGE_COLOUR });
  const meshes = drawnMeshes(data);
  for (const m of meshes) {
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(decodeFloat32(m.positions_f32), 3));
    geometry.setIndex(new BufferAttribute(decodeUint32(m.indices_u32), 1));
    geometry.computeVertexNormals();
    const mesh = new Mesh(geometry, material);
    mesh.name = m.name;
    group.add(mesh, new LineSegments(new EdgesGeometry(geometry, 30), edges));
  }
  return { group, count: meshes.length };
}

// The scan regions as outlined boxes (their points' bounds, 5 mm larger so a flat region shows),
// in their own colour, drawn over the structure.
function buildScanRegions(data) {
  const group = new Group();
  const material = new LineBasicMaterial({ color: new Color(SCAN_REGION_COLOUR), depthTest: false });
  const regions = scanRegions(data);
  for (const r of regions) {
    const size = [0, 1, 2].map((k) => r.max[k] - r.min[k] + 0.005);
    const outline = new LineSegments(new EdgesGeometry(new BoxGeometry(...size)), material);
    outline.position.set(...[0, 1, 2].map((k) => (r.min[k] + r.max[k]) / 2));
    outline.renderOrder = 1;
    outline.name = `scan region: ${r.cloud}`;
    group.add(outline);
  }
  return { group, count: regions.length };
}

// One Points per scanned cloud (the embedded subsample), 2 px a point, a colour per cloud.
function buildClouds(data) {
  const group = new Group();
  let count = 0;
  (data.clouds || []).forEach((c, i) => {
    const xyz = decodeFloat32(c.points_f32);
    if (xyz.length < 3) return;
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(xyz, 3));
    const points = new Points(
      geometry,
      new PointsMaterial({ color: new Color(cloudColour(i)), size: 2, sizeAttenuation: false }),
    );
    points.name = c.name;
    group.add(points);
    count += Math.floor(xyz.length / 3);
  });
  return { group, count };
}

// The environment spheres as one InstancedMesh, and those a change added (indices in `added`, a
// replan's report) as another in their own colour; count: all drawn, addedCount: the added ones.
function buildEnvSpheres(data, added) {
  const env = data.env_spheres;
  const centres = decodeFloat32(env.centers_f32);
  const total = Math.floor(centres.length / 3);
  const geometry = new SphereGeometry(env.radius, 10, 6);
  const kept = [];
  const extra = [];
  for (let i = 0; i < total; ++i) (added.has(i) ? extra : kept).push(i);
  const instanced = (indices, colour) => {
    const mesh = new InstancedMesh(geometry, new MeshLambertMaterial({ color: colour }), Math.max(indices.length, 1));
    mesh.count = indices.length;
    const m = new Matrix4();
    indices.forEach((i, k) => {
      m.makeTranslation(centres[3 * i], centres[3 * i + 1], centres[3 * i + 2]);
      mesh.setMatrixAt(k, m);
    });
    mesh.instanceMatrix.needsUpdate = true;
    mesh.computeBoundingSphere();
    return mesh;
  };
  return {
    mesh: instanced(kept, 0xe0a040),
    added: extra.length ? instanced(extra, new Color(ADDED_COLOUR)) : null,
    count: total,
    addedCount: extra.length,
  };
}

// A replan's executed nozzle-tip paths, 3 px wide (Line2): the updated run's solid (inside the
// planned motions' tubes there), the old run's dashed in a muted colour over everything else, so
// that neither the spheres nor the robot hide it (where a motion was kept the two coincide and the
// dashes alternate with the updated one's colour). null where there is none.
function buildMotionPaths(replan) {
  const build = (paths, colour, dashed) => {
    if (!paths.length) return null;
    const material = new LineMaterial({
      color: new Color(colour), linewidth: 3, dashed, dashSize: 0.025, gapSize: 0.015, depthTest: !dashed,
    });
    const group = new Group();
    for (const path of paths) {
      const geometry = new LineGeometry();
      geometry.setPositions(path.flat());
      const line = new Line2(geometry, material);
      line.computeLineDistances();
      line.renderOrder = dashed ? 2 : 0;
      group.add(line);
    }
    return group;
  };
  if (!replan) return { old: null, updated: null };
  return { old: build(replan.oldPaths, OLD_MOTION_COLOUR, true), updated: build(replan.newPaths, NEW_MOTION_COLOUR, false) };
}

function buildSurface(data) {
  const surface = data.surface;
  if (!surface || !surface.vertices_f32 || !surface.triangles) return null;
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(decodeFloat32(surface.vertices_f32), 3));
  geometry.setIndex(new BufferAttribute(decodeUint32(surface.indices_u32), 1));
  geometry.computeVertexNormals();
  const material = new MeshStandardMaterial({
    color: 0x4aa3df,
    roughness: 0.6,
    transparent: true,
    opacity: 0.7,
    side: DoubleSide,
  });
  const mesh = new Mesh(geometry, material);
  mesh.visible = false;
  return mesh;
}

// The path polyline, and per waypoint the nozzle direction: from the tip along the nozzle axis
// for a solved pose, else (dashed colour) the ideal approach along -normal.
function buildPath(data) {
  const group = new Group();
  const standoff = (data.task && data.task.standoff) || 0.1;
  const points = data.waypoints.map((w) => v3(w.target));
  if (points.length > 1) {
    const line = new Line(
      new BufferGeometry().setFromPoints(points),
      new LineBasicMaterial({ color: 0x111827 }),
    );
    group.add(line);
  }
  const shafts = [];
  const shaftColors = [];
  const heads = new InstancedMesh(
    new ConeGeometry(0.008, 0.025, 10),
    new MeshLambertMaterial({ color: 0xffffff }),
    Math.max(data.waypoints.length, 1),
  );
  heads.count = data.waypoints.length;
  const ok = new Color(0x15803d);
  const bad = new Color(0xdc2626);
  const m = new Matrix4();
  const q = new Quaternion();
  const one = new Vector3(1, 1, 1);
  data.waypoints.forEach((w, i) => {
    let from;
    let dir;
    if (w.pose) {
      from = v3(w.pose.tip);
      dir = v3(w.pose.nozzle_axis).normalize();
    } else {
      dir = v3(w.normal).multiplyScalar(-1).normalize();
      from = v3(w.target).addScaledVector(dir, -standoff);
    }
    const to = from.clone().addScaledVector(dir, standoff * 0.85);
    shafts.push(from, to);
    const color = w.solved ? ok : bad;
    shaftColors.push(color.r, color.g, color.b, color.r, color.g, color.b);
    q.setFromUnitVectors(UP, dir);
    m.compose(to, q, one);
    heads.setMatrixAt(i, m);
    heads.setColorAt(i, color);
  });
  const shaftGeometry = new BufferGeometry().setFromPoints(shafts);
  shaftGeometry.setAttribute('color', new BufferAttribute(new Float32Array(shaftColors), 3));
  group.add(new LineSegments(shaftGeometry, new LineBasicMaterial({ vertexColors: true })));
  heads.instanceMatrix.needsUpdate = true;
  if (heads.instanceColor) heads.instanceColor.needsUpdate = true;
  heads.computeBoundingSphere();
  group.add(heads);
  return group;
}

// The nozzle-tip path of each drawn planned motion: a tube (6 mm) through its samples, in its
// colour, with a small sphere at each end.
function buildPlanned(data) {
  const group = new Group();
  const planned = drawnPlanned(data);
  const end = new SphereGeometry(0.014, 16, 12);
  for (const m of planned) {
    const points = m.tip_path.map(v3);
    const curve = new CatmullRomCurve3(points, false, 'centripetal');
    const material = new MeshStandardMaterial({ color: new Color(plannedColour(m.index)), roughness: 0.5 });
    const tube = new Mesh(new TubeGeometry(curve, Math.max(8, 3 * points.length), 0.006, 8, false), material);
    tube.name = `planned ${m.from} -> ${m.to}`;
    group.add(tube);
    for (const p of [points[0], points[points.length - 1]]) {
      const ball = new Mesh(end, material);
      ball.position.copy(p);
      group.add(ball);
    }
  }
  return { group, count: planned.length };
}

class RobotView {
  constructor(data, frames) {
    this.group = new Group(); // shown while the waypoint has a pose
    this.linksGroup = new Group(); // the 'robot' toggle
    this.spheresGroup = new Group(); // the 'robot spheres' toggle
    this.group.add(this.linksGroup, this.spheresGroup);
    this.linkMaterial = new MeshStandardMaterial({ color: 0xf2f2f2, roughness: 0.5 });
    this.jointMaterial = new MeshStandardMaterial({ color: 0x2563eb, roughness: 0.5 });
    this.failedMaterial = new MeshStandardMaterial({ color: 0xdc2626, roughness: 0.5 });
    const unitCylinder = new CylinderGeometry(1, 1, 1, 16);
    const maxSkeleton = Math.max(
      2,
      ...frames.map((f) => (f.pose ? f.pose.skeleton.length : 0)),
    );
    this.links = [];
    for (let i = 0; i < maxSkeleton - 1; ++i) {
      const mesh = new Mesh(unitCylinder, this.linkMaterial);
      this.links.push(mesh);
      this.linksGroup.add(mesh);
    }
    this.joints = [];
    for (let i = 0; i < data.robot.joints; ++i) {
      const mesh = new Mesh(unitCylinder, this.jointMaterial);
      this.joints.push(mesh);
      this.linksGroup.add(mesh);
    }
    this.nozzle = new Mesh(unitCylinder, new MeshStandardMaterial({ color: 0x374151 }));
    this.linksGroup.add(this.nozzle);
    const base = data.robot.base;
    const pedestal = new Mesh(unitCylinder, new MeshStandardMaterial({ color: 0x6b7280 }));
    placeCylinder(pedestal, v3(base).add(new Vector3(0, 0, -0.06)), v3(base), 0.16);
    this.linksGroup.add(pedestal);
    this.spheres = data.robot.spheres.map((s, i) => {
      const hue = (0.58 + 0.13 * i) % 1;
      const material = new MeshStandardMaterial({
        color: new Color().setHSL(hue, 0.7, 0.55),
        transparent: true,
        opacity: 0.28,
        depthWrite: false,
      });
      const mesh = new Mesh(new SphereGeometry(s.radius, 32, 20), material);
      this.spheresGroup.add(mesh);
      return mesh;
    });
  }

  /** Shows the robot at frame w ({pose, solved}; hidden when it has no joint vector). */
  show(w) {
    const pose = w.pose;
    this.group.visible = !!pose;
    if (!pose) return;
    const material = w.solved ? this.linkMaterial : this.failedMaterial;
    const skeleton = pose.skeleton.map(v3);
    this.links.forEach((mesh, i) => {
      mesh.material = material;
      if (i + 1 < skeleton.length) {
        placeCylinder(mesh, skeleton[i], skeleton[i + 1], 0.035);
      } else {
        mesh.visible = false;
      }
    });
    this.joints.forEach((mesh, i) => {
      const joint = pose.joints[i];
      if (!joint) {
        mesh.visible = false;
        return;
      }
      const p = v3(joint.position);
      const a = v3(joint.axis).multiplyScalar(0.055);
      placeCylinder(mesh, p.clone().sub(a), p.clone().add(a), 0.05);
    });
    placeCylinder(this.nozzle, v3(pose.flange), v3(pose.tip), 0.014);
    this.spheres.forEach((mesh, i) => {
      const c = pose.spheres[i];
      mesh.visible = !!c;
      if (c) mesh.position.set(c[0], c[1], c[2]);
    });
  }
}

/**
 * Builds the WebGL view in `container` (no MSAA when `software`) for the frames of motionFrames.
 * Returns {setFrame(frame), setVisible(name, on), envCount (all drawn), meshCount, cloudPoints
 * (drawn), scanRegions (drawn), plannedCount (planned motions drawn), addedCount (environment
 * spheres a change added, drawn in their own colour), oldMotionPoints and newMotionPoints (the
 * points of a replan's old and updated nozzle-tip paths), hasSurface, kind: 'webgl2',
 * whenRendered(): Promise resolved after the first frame}.
 */
export function createView3d(container, data, frames, { software = false } = {}) {
  const renderer = new WebGLRenderer({ antialias: !software });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xf4f6f8);
  container.appendChild(renderer.domElement);

  const scene = new Scene();
  scene.add(new HemisphereLight(0xffffff, 0x8090a0, 1.6));
  scene.add(new AmbientLight(0xffffff, 0.35));
  const sun = new DirectionalLight(0xffffff, 2.0);
  sun.position.set(-3, -2, 5);
  scene.add(sun);

  const layers = {};
  layers.structure = buildStructure(data);
  const meshes = buildMeshes(data);
  layers.meshes = meshes.group;
  const clouds = buildClouds(data);
  layers.clouds = clouds.group;
  const regions = buildScanRegions(data);
  layers['scan-regions'] = regions.group;
  const replan = replanData(data);
  const env = buildEnvSpheres(data, replan ? replan.added : new Set());
  layers.env = env.mesh;
  layers.added = env.added;
  const motions = buildMotionPaths(replan);
  layers['old-motion'] = motions.old;
  layers['new-motion'] = motions.updated;
  layers.surface = buildSurface(data);
  layers.path = buildPath(data);
  const planned = buildPlanned(data);
  layers.planned = planned.group;
  const robot = new RobotView(data, frames);
  layers.robot = robot.linksGroup;
  layers['robot-spheres'] = robot.spheresGroup;
  for (const name of ['structure', 'meshes', 'clouds', 'scan-regions', 'env', 'added', 'surface', 'path', 'planned', 'old-motion', 'new-motion']) {
    if (layers[name]) scene.add(layers[name]);
  }
  scene.add(robot.group);
  const origin = new AxesHelper(0.2); // the world frame at its origin: x red, y green, z blue
  origin.name = 'world axes';
  scene.add(origin);
  const overlay = createOverlay(container);
  const marker = new Mesh(
    new SphereGeometry(0.012, 16, 12),
    new MeshStandardMaterial({ color: 0x111827 }),
  );
  scene.add(marker);

  // Camera: frame the robot and the path, from the -x, -y side, a little above.
  const { min, max } = focusBounds(data);
  const centre = new Vector3((min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2);
  const radius = Math.max(0.3, new Vector3(max[0] - min[0], max[1] - min[1], max[2] - min[2]).length() / 2);
  const camera = new PerspectiveCamera(40, 1, 0.01, 100);
  camera.up.set(0, 0, 1);
  const distance = (radius / Math.sin((20 * Math.PI) / 180)) * 1.05;
  const direction = new Vector3(-0.86, -0.42, 0.25).normalize();
  camera.position.copy(centre).addScaledVector(direction, distance);
  camera.near = distance / 200;
  camera.far = distance * 20;
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  let pending = false;
  let rendered = false;
  const waiting = [];
  const render = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      renderer.render(scene, camera);
      updateOverlay();
      if (!rendered) {
        rendered = true;
        waiting.splice(0).forEach((resolve) => resolve());
      }
    });
  };
  // The triad from the camera's rotation; the scale at the orbit centre's distance.
  const updateOverlay = () => {
    camera.updateMatrixWorld();
    const axes = [new Vector3(1, 0, 0), new Vector3(0, 1, 0), new Vector3(0, 0, 1)].map((e) => {
      const v = e.transformDirection(camera.matrixWorldInverse);
      return { screen: [v.x, -v.y], towards: v.z > 0 };
    });
    const depth = camera.position.distanceTo(controls.target);
    const height = Math.max(1, container.clientHeight);
    overlay.update(axes, height / (2 * depth * Math.tan((camera.fov * Math.PI) / 360)));
  };
  const resize = () => {
    const width = Math.max(1, container.clientWidth);
    const height = Math.max(1, container.clientHeight);
    renderer.setSize(width, height);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
    render();
  };
  controls.addEventListener('change', render);
  new ResizeObserver(resize).observe(container);
  resize();

  return {
    kind: 'webgl2',
    envCount: env.count,
    meshCount: meshes.count,
    cloudPoints: clouds.count,
    scanRegions: regions.count,
    plannedCount: planned.count,
    addedCount: env.addedCount,
    oldMotionPoints: replan ? pathPoints(replan.oldPaths) : 0,
    newMotionPoints: replan ? pathPoints(replan.newPaths) : 0,
    hasSurface: !!layers.surface,
    setFrame(f) {
      if (!f) return;
      robot.show(f);
      const w = f.waypoint > 0 ? data.waypoints[f.waypoint - 1] : null;
      marker.visible = !!w;
      if (w) marker.position.set(w.target[0], w.target[1], w.target[2]);
      render();
    },
    setVisible(name, on) {
      const object = layers[name];
      if (!object) return;
      object.visible = on;
      render();
    },
    whenRendered() {
      return rendered ? Promise.resolve() : new Promise((resolve) => waiting.push(resolve));
    },
  };
}
