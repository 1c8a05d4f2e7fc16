// The run report's 3-D viewer: model.ply's points (subsampled) and mesh.ply,
// with the model's OBB, from the data the page embeds (framework/report/src/
// viewer.cpp). Bundled with three.js into one script by esbuild; the page
// fetches nothing, so it opens offline from a file:// URL.
import {
  AmbientLight, BoxGeometry, BufferAttribute, BufferGeometry, Color, DirectionalLight, DoubleSide, EdgesGeometry,
  LineBasicMaterial, LineSegments, Mesh, MeshLambertMaterial, PerspectiveCamera, Points, PointsMaterial, Scene,
  Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

function bytes(base64) {
  const text = atob(base64);
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
  return out;
}

// Positions arrive as int16 steps of `scale` metres from `origin` (6 bytes a point).
function positions(encoded, origin, scale) {
  const q = new Int16Array(bytes(encoded).buffer);
  const xyz = new Float32Array(q.length);
  for (let i = 0; i < q.length; ++i) xyz[i] = origin[i % 3] + q[i] * scale;
  return xyz;
}

// Colour bytes are sRGB (the camera's, the legends'); three.js takes vertex
// colours as linear and encodes its output as sRGB, so they are decoded first
// and the canvas shows the bytes the legends show.
const LINEAR = Float32Array.from({ length: 256 }, (_, i) => {
  const c = i / 255;
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
});

function rgbColours(encoded) {
  const rgb = bytes(encoded);
  const out = new Float32Array(rgb.length);
  for (let i = 0; i < rgb.length; ++i) out[i] = LINEAR[rgb[i]];
  return out;
}

// One byte a point indexing a colour table: the distance ramp the page's legend
// draws (viewer.cpp: distanceRamp), or the loop palette (loopColour).
function rampColours(encoded, ramp) {
  const steps = bytes(encoded);
  const out = new Float32Array(steps.length * 3);
  for (let i = 0; i < steps.length; ++i) {
    const c = ramp[Math.min(steps[i], ramp.length - 1)];
    out.set([LINEAR[c[0]], LINEAR[c[1]], LINEAR[c[2]]], 3 * i);
  }
  return out;
}

function pointCloud(data) {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions(data.points.xyz, data.origin, data.scale), 3));
  const colours = { model: rgbColours(data.points.rgb) };
  if (data.points.distance) colours.distance = rampColours(data.points.distance, data.ramp);
  if (data.points.loop) colours.loop = rampColours(data.points.loop, data.points.loop_palette);
  geometry.setAttribute('color', new BufferAttribute(colours[data.points.distance ? 'distance' : 'model'], 3));
  const size = Math.max(data.points.size_m, 1e-4);
  const points = new Points(geometry, new PointsMaterial({ size, vertexColors: true, sizeAttenuation: true }));
  return { points, colours };
}

function triangleMesh(data) {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions(data.mesh.xyz, data.origin, data.scale), 3));
  if (data.mesh.rgb) geometry.setAttribute('color', new BufferAttribute(rgbColours(data.mesh.rgb), 3));
  const raw = bytes(data.mesh.faces);
  geometry.setIndex(new BufferAttribute(data.mesh.index_bytes === 2 ? new Uint16Array(raw.buffer) : new Uint32Array(raw.buffer), 1));
  geometry.computeVertexNormals();
  const material = new MeshLambertMaterial({ vertexColors: !!data.mesh.rgb, color: data.mesh.rgb ? 0xffffff : 0xb0b0b0, side: DoubleSide });
  return new Mesh(geometry, material);
}

function obbLines(obb) {
  const box = new BoxGeometry(obb.extents[0], obb.extents[1], obb.extents[2]);
  const lines = new LineSegments(new EdgesGeometry(box), new LineBasicMaterial({ color: 0xff8c00 }));
  lines.matrixAutoUpdate = false;
  lines.matrix.fromArray(obb.T_M_B_column_major);
  return lines;
}

// Only the legend of the colouring shown (data-aom-legend: distance, loop).
function showLegend(colouring) {
  for (const legend of document.querySelectorAll('[data-aom-legend]')) legend.hidden = legend.dataset.aomLegend !== colouring;
}

function bind(id, event, action) {
  const element = document.getElementById(id);
  if (element) element.addEventListener(event, () => action(element));
}

function start() {
  const host = document.getElementById('aom-viewer');
  const source = document.getElementById('aom-viewer-data');
  if (!host || !source) return;
  const data = JSON.parse(source.textContent);
  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  const width = () => Math.max(host.clientWidth, 200), height = () => host.clientHeight || 440;
  renderer.setSize(width(), height());
  renderer.setClearColor(new Color(0xf7f7f7));
  host.appendChild(renderer.domElement);

  const scene = new Scene();
  scene.add(new AmbientLight(0xffffff, 1.4));
  const sun = new DirectionalLight(0xffffff, 1.6);
  scene.add(sun);
  const shown = {};
  if (data.points) {
    const cloud = pointCloud(data);
    shown.points = cloud.points;
    const colour = (name) => {
      if (!cloud.colours[name]) return;
      cloud.points.geometry.setAttribute('color', new BufferAttribute(cloud.colours[name], 3));
      showLegend(name);
    };
    const select = document.getElementById('aom-viewer-colour');
    if (select) colour(select.value);  // a reload may keep the reader's last choice
    bind('aom-viewer-colour', 'change', (e) => { colour(e.value); draw(); });
  }
  if (data.mesh) shown.mesh = triangleMesh(data);
  if (data.obb) shown.obb = obbLines(data.obb);
  for (const [name, object] of Object.entries(shown)) {
    object.visible = name !== 'mesh' || !data.points;
    scene.add(object);
    bind('aom-viewer-' + name, 'change', (e) => { object.visible = e.checked; draw(); });
  }

  // The camera looks at the model's centre from the side and above, z up (table frame axes).
  const centre = new Vector3().fromArray(data.centre);
  const camera = new PerspectiveCamera(35, width() / height(), data.radius / 50, data.radius * 50);
  camera.up.set(0, 0, 1);
  const home = () => {
    camera.position.copy(centre).add(new Vector3(1.6, -2.2, 1.4).multiplyScalar(data.radius * 1.25));
    camera.lookAt(centre);
  };
  home();
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  function draw() {
    sun.position.copy(camera.position);
    renderer.render(scene, camera);
  }
  controls.addEventListener('change', draw);
  bind('aom-viewer-home', 'click', () => { home(); controls.target.copy(centre); controls.update(); draw(); });
  window.addEventListener('resize', () => {
    renderer.setSize(width(), height());
    camera.aspect = width() / height();
    camera.updateProjectionMatrix();
    draw();
  });
  draw();
  host.dataset.drawn = 'yes';
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
