// SPDX-License-Identifier: MIT
// The 3D scene: the deformable body's surface, the robot as capsules between link origins (or handles as
// small grippers), cables, the contact planes, the targets; ghosts are extra bodies and robots at other frames.
import * as THREE from 'three';
import { frameOfStep, meanOf } from './data.js';

const Y = new THREE.Vector3(0, 1, 0);
const Z = new THREE.Vector3(0, 0, 1);

function material(color, opacity) {
  return new THREE.MeshStandardMaterial({
    color, roughness: 0.75, metalness: 0.05, flatShading: true, side: THREE.DoubleSide,
    transparent: opacity < 1, opacity, depthWrite: opacity >= 1,
  });
}

/** The deformable body at a frame: its surface triangles, or spheres for meshes without tets (a point mass). */
export class Body {
  constructor(data, opacity = 1) {
    this.data = data;
    this.group = new THREE.Group();
    const tris = data.mesh.triangles;
    if (tris.length > 0) {
      this.geometry = new THREE.BufferGeometry();
      this.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * data.mesh.nodes), 3));
      this.geometry.setIndex(tris);
      this.group.add(new THREE.Mesh(this.geometry, material(0xe08a2c, opacity)));
    } else {
      this.points = [];
      const ball = new THREE.SphereGeometry(0.02, 16, 12);
      for (let n = 0; n < Math.min(data.mesh.nodes, 200); ++n) {
        this.points.push(new THREE.Mesh(ball, material(0xe08a2c, opacity)));
        this.group.add(this.points[n]);
      }
    }
  }

  show(frame) {
    const x = this.data.mesh.positions[frame];
    if (this.geometry) {
      const attr = this.geometry.getAttribute('position');
      attr.array.set(x);
      attr.needsUpdate = true;
      this.geometry.computeVertexNormals();
      this.geometry.computeBoundingSphere();
    } else {
      this.points.forEach((p, n) => p.position.set(x[3 * n], x[3 * n + 1], x[3 * n + 2]));
    }
  }

  /** Sum of the drawn vertex coordinates, weighted by index: changes whenever the drawn mesh moves. */
  checksum() {
    const a = this.geometry ? this.geometry.getAttribute('position').array : this.points.flatMap((p) => p.position.toArray());
    let s = 0;
    for (let i = 0; i < a.length; ++i) s += a[i] * (1 + (i % 97));
    return s;
  }
}

/** The robot from its link frames: a sphere at each link origin, a capsule body from its parent's origin. */
export class Links {
  constructor(data, opacity = 1) {
    this.links = data.links;
    this.group = new THREE.Group();
    this.robot = this.links.kind === 'robot';
    const radius = this.robot ? 0.03 : 0.02;
    const mat = material(this.robot ? 0x8f9aa8 : 0x4a6fa5, opacity);
    const n = this.links.names.length;
    const hasChild = new Array(n).fill(false);
    this.links.parents.forEach((p) => { if (p >= 0) hasChild[p] = true; });
    const joint = new THREE.SphereGeometry(radius, 20, 14);
    const rod = new THREE.CylinderGeometry(radius, radius, 1, 20, 1, true);
    const hand = new THREE.BoxGeometry(0.04, 0.04, 0.04);
    this.parts = [];
    for (let i = 0; i < n; ++i) {
      const part = { origin: new THREE.Mesh(this.robot ? joint : hand, mat), parent: this.links.parents[i] };
      this.group.add(part.origin);
      if (part.parent >= 0) (part.rod = new THREE.Mesh(rod, mat)), this.group.add(part.rod);
      // Grippers (links without children) show their frame: x red, y green, z blue.
      if (!hasChild[i]) (part.axes = new THREE.AxesHelper(0.08)), this.group.add(part.axes);
      this.parts.push(part);
    }
    this.shapes = this.parts.length;
  }

  show(frame) {
    const f = this.links.frames[frame];
    const at = (i) => new THREE.Vector3(f[7 * i], f[7 * i + 1], f[7 * i + 2]);
    this.parts.forEach((part, i) => {
      const p = at(i);
      const q = new THREE.Quaternion(f[7 * i + 3], f[7 * i + 4], f[7 * i + 5], f[7 * i + 6]);
      part.origin.position.copy(p);
      part.origin.quaternion.copy(q);
      if (part.axes) part.axes.position.copy(p), part.axes.quaternion.copy(q);
      if (part.rod) {
        const d = p.clone().sub(at(part.parent));
        const length = d.length();
        part.rod.visible = length > 1e-4;  // fixed joints without offset: nothing to draw
        if (part.rod.visible) {
          part.rod.position.copy(at(part.parent)).addScaledVector(d, 0.5);
          part.rod.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
          part.rod.scale.set(1, length, 1);
        }
      }
    });
  }
}

/** Cables as lines from their anchor to their node: dark when taut (‖x − a‖ ≥ L), light and dashed when slack. */
export class Cables {
  constructor(data, opacity = 1) {
    this.data = data;
    this.cables = data.cables ?? [];
    this.group = new THREE.Group();
    const faded = { transparent: opacity < 1, opacity };
    this.tautMaterial = new THREE.LineBasicMaterial({ color: 0x202020, ...faded });
    this.slackMaterial = new THREE.LineDashedMaterial({ color: 0x9a9a9a, dashSize: 0.012, gapSize: 0.008, ...faded });
    this.lines = this.cables.map(() => {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
      const line = new THREE.Line(geometry, this.tautMaterial);
      this.group.add(line);
      return line;
    });
    this.taut = this.cables.map(() => true);
  }

  show(frame) {
    const x = this.data.mesh.positions[frame];
    this.cables.forEach((c, i) => {
      const a = c.anchors[frame];
      const n = 3 * c.node;
      const line = this.lines[i];
      const attr = line.geometry.getAttribute('position');
      attr.array.set([a[0], a[1], a[2], x[n], x[n + 1], x[n + 2]]);
      attr.needsUpdate = true;
      line.geometry.computeBoundingSphere();
      this.taut[i] = Math.hypot(x[n] - a[0], x[n + 1] - a[1], x[n + 2] - a[2]) >= c.rest_length;
      line.material = this.taut[i] ? this.tautMaterial : this.slackMaterial;
      if (!this.taut[i]) line.computeLineDistances();  // the dashes need them
    });
  }
}

/** Bounding box of everything that moves, over all frames. */
export function sceneBox(data) {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (const x of data.mesh.positions) for (let i = 0; i < x.length; i += 3) box.expandByPoint(v.set(x[i], x[i + 1], x[i + 2]));
  if (data.links) for (const f of data.links.frames) for (let i = 0; i < f.length; i += 7) box.expandByPoint(v.set(f[i], f[i + 1], f[i + 2]));
  for (const t of data.targets) for (const p of t.points) box.expandByPoint(v.fromArray(p));
  return box;
}

/** Contact planes as a shaded square with a grid, centred under the scene. */
export function planes(data, box) {
  const group = new THREE.Group();
  const center = box.getCenter(new THREE.Vector3());
  const size = Math.max(1, 2 * box.getSize(new THREE.Vector3()).length());
  for (const p of data.planes) {
    const n = new THREE.Vector3().fromArray(p.normal).normalize();
    const c = center.clone().addScaledVector(n, p.offset - n.dot(center));
    const square = new THREE.Mesh(
      new THREE.PlaneGeometry(size, size),
      new THREE.MeshStandardMaterial({ color: 0xd9d4c7, roughness: 1, side: THREE.DoubleSide, transparent: true, opacity: 0.85 }),
    );
    square.position.copy(c);
    square.quaternion.setFromUnitVectors(Z, n);
    const grid = new THREE.GridHelper(size, Math.round(size / 0.1), 0xa39d8f, 0xbdb7aa);
    grid.position.copy(c).addScaledVector(n, 1e-3);
    grid.quaternion.setFromUnitVectors(Y, n);
    group.add(square, grid);
  }
  return group;
}

/**
 * Task markers: a red ball at each target point, green balls at placement points, an arrow for a velocity
 * term (at its node set's mean at its step), and a small ball that follows each term's node set along its path.
 */
export class Targets {
  constructor(data) {
    this.data = data;
    this.group = new THREE.Group();
    const paths = new Set();  // one path per node set, however many terms read it
    this.items = data.targets.map((t) => {
      const color = t.kind === 'placement' ? 0x2e9e4f : t.kind === 'velocity' ? 0x7b3fb5 : 0xd62828;
      const mat = new THREE.MeshStandardMaterial({ color, emissive: 0x000000 });
      const item = { target: t, mat, marks: [] };
      for (const p of t.points) {
        const ball = new THREE.Mesh(new THREE.SphereGeometry(t.kind === 'placement' ? 0.008 : 0.018, 20, 14), mat);
        ball.position.fromArray(p);
        item.marks.push(ball);
        this.group.add(ball);
      }
      if (t.kind === 'velocity') {
        const d = new THREE.Vector3().fromArray(t.direction);
        const at = new THREE.Vector3().fromArray(meanOf(data, frameOfStep(data, t.step), t.nodes));
        const arrow = new THREE.ArrowHelper(d.clone().normalize(), at, Math.min(0.3, Math.max(0.08, 0.05 * d.length())), color);
        this.group.add(arrow);
      }
      if (t.kind !== 'placement') {
        // The node set's path over the whole motion: how the tip got to the target.
        if (!paths.has(t.nodes.join())) {
          paths.add(t.nodes.join());
          const path = data.mesh.positions.map((_, f) => new THREE.Vector3().fromArray(meanOf(data, f, t.nodes)));
          this.group.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(path), new THREE.LineBasicMaterial({ color })));
        }
        item.follower = new THREE.Mesh(new THREE.SphereGeometry(0.01, 16, 12), new THREE.MeshBasicMaterial({ color }));
        this.group.add(item.follower);
      }
      return item;
    });
  }

  /** Moves the followers to frame i; a term's markers glow at its hit moment. */
  show(frame) {
    const step = this.data.frames.steps[frame];
    for (const item of this.items) {
      if (item.follower) item.follower.position.fromArray(meanOf(this.data, frame, item.target.nodes));
      item.mat.emissive.setHex(step === item.target.step ? 0x803000 : 0x000000);
    }
  }
}

/**
 * Predicted paths of the task's node set (a plant run's model prediction, each closed-loop update's): dashed
 * lines; the latest one made by the shown frame's time is bright, earlier ones faint, later ones hidden.
 */
export class Predictions {
  constructor(data) {
    this.data = data;
    this.group = new THREE.Group();
    this.items = (data.predictions || []).map((p) => {
      const geometry = new THREE.BufferGeometry().setFromPoints(p.points.map((x) => new THREE.Vector3().fromArray(x)));
      const material = new THREE.LineDashedMaterial({ color: 0xf08c00, dashSize: 0.01, gapSize: 0.006, transparent: true });
      const line = new THREE.Line(geometry, material);
      line.computeLineDistances();
      this.group.add(line);
      return { time: p.time, line, material };
    });
  }

  show(frame) {
    const t = this.data.frames.times[frame] + 1e-9;
    let latest = -1;
    this.items.forEach((item, k) => {
      if (item.time <= t) latest = k;
    });
    this.items.forEach((item, k) => {
      item.line.visible = k <= latest;
      item.material.opacity = k === latest ? 1 : 0.25;
    });
  }
}
