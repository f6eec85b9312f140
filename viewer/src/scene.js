// The 3D scene: the field with its lines and goals (sizes from the status), robots built from each
// type's body shapes (status.bodies), the ball with its trail, and the agents' RoboViz drawings.
// World frame as on the server: x towards the right team's goal, y to the left of it, z up; metres.
import * as THREE from 'three';

export const TEAM_COLORS = [0x2f6fde, 0xd8322c];
const FIELD_GREEN = 0x2e7d32;
const LIMB_COLOR = 0xd9dde1;
const FALLEN_RING = 0xffa000;
export const TOP_MARGIN_M = 1.5; // seen around the field in the top-down camera

// Frees what a removed object holds on the GPU (three.js keeps geometries, materials and textures
// until they are disposed), then empties the group.
function clearGroup(group) {
  group.traverse((o) => {
    if (o === group) return;
    if (o.geometry) o.geometry.dispose();
    const materials = Array.isArray(o.material) ? o.material : o.material ? [o.material] : [];
    for (const m of materials) {
      if (m.map) m.map.dispose();
      m.dispose();
    }
  });
  group.clear();
}

export class Scene {
  constructor(canvas) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x10161c);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x445544, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.2);
    sun.position.set(-5, -8, 20);
    this.scene.add(sun);
    this.field = { length: 30, width: 20, goal_width: 2.1 };
    this.fieldGroup = new THREE.Group();
    this.scene.add(this.fieldGroup);
    this.robotGroup = new THREE.Group();
    this.scene.add(this.robotGroup);
    this.drawGroup = new THREE.Group();
    this.scene.add(this.drawGroup);
    this.beliefGroup = new THREE.Group();
    this.scene.add(this.beliefGroup);
    this.robots = new Map(); // "side:unum" -> {group, parts: Map(part index -> mesh), ring, label}
    this.bodies = [];
    this.partNames = [];
    this.ball = new THREE.Mesh(new THREE.SphereGeometry(0.042, 20, 14), new THREE.MeshLambertMaterial({ color: 0xffffff }));
    this.ball.visible = false;
    this.scene.add(this.ball);
    this.ballRing = new THREE.Mesh(new THREE.RingGeometry(0.1, 0.14, 24), new THREE.MeshBasicMaterial({ color: 0xffffff }));
    this.scene.add(this.ballRing);
    this.trailPoints = [];
    this.trail = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xffe000 }));
    this.scene.add(this.trail);
    this.ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 200);
    this.ortho.position.set(0, 0, 60);
    this.ortho.up.set(0, 1, 0);
    this.ortho.lookAt(0, 0, 0);
    this.persp = new THREE.PerspectiveCamera(45, 1, 0.05, 300);
    this.persp.up.set(0, 0, 1);
    this.cameraMode = 'top';
    this.buildField();
  }

  setStatus(status) {
    const f = status.field || this.field;
    if (f.length !== this.field.length || f.width !== this.field.width || f.goal_width !== this.field.goal_width) {
      this.field = { length: f.length, width: f.width, goal_width: f.goal_width };
      this.buildField();
    }
    if (status.bodies) this.bodies = status.bodies;
    if (status.parts) this.partNames = status.parts;
  }

  buildField() {
    const g = this.fieldGroup;
    clearGroup(g);
    const L = this.field.length, W = this.field.width, GW = this.field.goal_width;
    const grass = new THREE.Mesh(new THREE.PlaneGeometry(L + 2 * TOP_MARGIN_M, W + 2 * TOP_MARGIN_M), new THREE.MeshLambertMaterial({ color: FIELD_GREEN }));
    g.add(grass);
    const white = new THREE.LineBasicMaterial({ color: 0xffffff });
    const line = (pts) => {
      const geo = new THREE.BufferGeometry().setFromPoints(pts.map(([x, y]) => new THREE.Vector3(x, y, 0.005)));
      g.add(new THREE.Line(geo, white));
    };
    const hx = L / 2, hy = W / 2;
    line([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy], [-hx, -hy]]);
    line([[0, -hy], [0, hy]]);
    const circle = [];
    for (let i = 0; i <= 64; i++) circle.push([2 * Math.cos((i / 64) * 2 * Math.PI), 2 * Math.sin((i / 64) * 2 * Math.PI)]);
    line(circle);
    const pw = 3.9 / 2 + GW / 2, pl = 1.8; // the reference's penalty area: 1.8 deep, 6 wide
    for (const s of [-1, 1]) {
      line([[s * hx, pw], [s * (hx - pl), pw], [s * (hx - pl), -pw], [s * hx, -pw]]);
      // Goal: posts and crossbar in the defending team's colour, the net's outline behind.
      const color = s < 0 ? TEAM_COLORS[0] : TEAM_COLORS[1];
      const postMat = new THREE.MeshLambertMaterial({ color });
      for (const y of [GW / 2, -GW / 2]) {
        const post = new THREE.Mesh(new THREE.CylinderGeometry(0.02, 0.02, 0.8, 10), postMat);
        post.rotation.x = Math.PI / 2;
        post.position.set(s * hx, y, 0.4);
        g.add(post);
      }
      const bar = new THREE.Mesh(new THREE.CylinderGeometry(0.02, 0.02, GW, 10), postMat);
      bar.position.set(s * hx, 0, 0.8);
      g.add(bar);
      line([[s * hx, GW / 2], [s * (hx + 0.6), GW / 2], [s * (hx + 0.6), -GW / 2], [s * hx, -GW / 2]]);
    }
  }

  robotFor(side, unum, type) {
    const key = `${side}:${unum}`;
    let r = this.robots.get(key);
    if (r && r.type === type) return r;
    if (r) {
      clearGroup(r.group);
      this.robotGroup.remove(r.group);
    }
    const group = new THREE.Group();
    const team = new THREE.MeshLambertMaterial({ color: TEAM_COLORS[side] });
    const limb = new THREE.MeshLambertMaterial({ color: LIMB_COLOR });
    const shapes = this.bodies[type] || this.bodies[0] || {};
    const parts = new Map();
    this.partNames.forEach((name, index) => {
      const s = shapes[name] || (name === 'torso' ? ['box', 0.1, 0.1, 0.18] : null);
      if (!s) return;
      let geo;
      if (s[0] === 'box') geo = new THREE.BoxGeometry(s[1], s[2], s[3]);
      else if (s[0] === 'sphere') geo = new THREE.SphereGeometry(s[1], 16, 12);
      else {
        geo = new THREE.CapsuleGeometry(s[1], s[2], 4, 10);
        geo.rotateX(Math.PI / 2); // three's capsule is along y; the model's along z
      }
      const mesh = new THREE.Mesh(geo, name === 'torso' || name === 'head' ? team : limb);
      mesh.visible = false;
      group.add(mesh);
      parts.set(index, mesh);
    });
    // On the grass: a disc in the team's colour with a heading tick (what a top-down view reads), and a
    // ring around it while the robot is down.
    const disc = new THREE.Group();
    disc.add(new THREE.Mesh(new THREE.CircleGeometry(0.22, 32), new THREE.MeshBasicMaterial({ color: TEAM_COLORS[side], transparent: true, opacity: 0.7 })));
    const tick = new THREE.Mesh(new THREE.PlaneGeometry(0.08, 0.22), new THREE.MeshBasicMaterial({ color: 0xffffff }));
    tick.position.set(0.18, 0, 0.001);
    tick.rotation.z = Math.PI / 2;
    disc.add(tick);
    disc.position.z = 0.006;
    group.add(disc);
    const ring = new THREE.Mesh(new THREE.RingGeometry(0.26, 0.34, 32), new THREE.MeshBasicMaterial({ color: FALLEN_RING }));
    ring.position.z = 0.01;
    ring.visible = false;
    group.add(ring);
    const label = makeLabel(String(unum), side);
    group.add(label);
    this.robotGroup.add(group);
    r = { group, parts, ring, disc, label, type };
    this.robots.set(key, r);
    return r;
  }

  // One frame of the log (FrameJson on the server).
  showFrame(frame, trailFrames) {
    const seen = new Set();
    for (const [side, unum, type, fallen, parts] of frame.robots) {
      const r = this.robotFor(side, unum, type);
      seen.add(`${side}:${unum}`);
      r.group.visible = true;
      for (const m of r.parts.values()) m.visible = false;
      let torso = null;
      for (const [index, x, y, z, qw, qx, qy, qz] of parts) {
        const m = r.parts.get(index);
        if (!m) continue;
        m.visible = true;
        m.position.set(x, y, z);
        m.quaternion.set(qx, qy, qz, qw);
        if (index === 0) torso = [x, y, z, qw, qx, qy, qz];
      }
      if (torso) {
        // The heading: the torso's forward axis (the model's y) projected on the ground.
        const q = new THREE.Quaternion(torso[4], torso[5], torso[6], torso[3]);
        const fwd = new THREE.Vector3(0, 1, 0).applyQuaternion(q);
        r.disc.position.set(torso[0], torso[1], 0.006);
        r.disc.rotation.z = Math.atan2(fwd.y, fwd.x);
        r.ring.visible = !!fallen;
        r.ring.position.set(torso[0], torso[1], 0.01);
        r.label.position.set(torso[0], torso[1] + 0.55, 0.75); // beside, so it never hides the robot from above
      }
    }
    for (const [key, r] of this.robots) if (!seen.has(key)) r.group.visible = false;
    if (frame.ball) {
      this.ball.visible = true;
      this.ball.position.set(frame.ball[0], frame.ball[1], frame.ball[2]);
      this.ballRing.visible = true;
      this.ballRing.position.set(frame.ball[0], frame.ball[1], 0.008);
    } else {
      this.ball.visible = false;
      this.ballRing.visible = false;
    }
    const pts = trailFrames.filter((f) => f.ball).map((f) => new THREE.Vector3(f.ball[0], f.ball[1], 0.02));
    this.trail.geometry.dispose();
    this.trail.geometry = new THREE.BufferGeometry().setFromPoints(pts);
  }

  // The agents' beliefs (a bus recording) beside the truth: a ring at the believed position with its
  // heading, a pink line from the robot's true torso to it, and the believed ball as a small orange ring.
  showBeliefs(beliefs, frame) {
    clearGroup(this.beliefGroup);
    if (!beliefs) return;
    const truth = new Map();
    for (const [side, unum, , , parts] of frame ? frame.robots : []) {
      const t = parts.find((p) => p[0] === 0);
      if (t) truth.set(`${side}:${unum}`, t);
    }
    for (const [side, unum, x, y, heading, lost, , ballKnown, bx, by] of beliefs) {
      const color = lost ? 0xff00ff : side === 0 ? 0x9cc2ff : 0xffb0ac;
      const ring = new THREE.Mesh(new THREE.RingGeometry(0.24, 0.29, 32), new THREE.MeshBasicMaterial({ color }));
      ring.position.set(x, y, 0.012);
      this.beliefGroup.add(ring);
      const nose = [new THREE.Vector3(x, y, 0.013), new THREE.Vector3(x + 0.45 * Math.cos(heading), y + 0.45 * Math.sin(heading), 0.013)];
      this.beliefGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(nose), new THREE.LineBasicMaterial({ color })));
      const t = truth.get(`${side}:${unum}`);
      if (t) {
        const err = [new THREE.Vector3(t[1], t[2], 0.014), new THREE.Vector3(x, y, 0.014)];
        this.beliefGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(err), new THREE.LineBasicMaterial({ color: 0xff66ff })));
      }
      if (ballKnown) {
        const ball = new THREE.Mesh(new THREE.RingGeometry(0.06, 0.08, 20), new THREE.MeshBasicMaterial({ color: 0xff9000 }));
        ball.position.set(bx, by, 0.012);
        this.beliefGroup.add(ball);
      }
    }
  }

  // The RoboViz drawings shown now, minus the sets switched off.
  showDrawings(sets, hidden) {
    clearGroup(this.drawGroup);
    for (const [name, shapes] of Object.entries(sets)) {
      if (hidden(name)) continue;
      for (const s of shapes) {
        const color = new THREE.Color(s.c[0] / 255, s.c[1] / 255, s.c[2] / 255);
        const p = s.p.map(([x, y, z]) => new THREE.Vector3(x, y, z + 0.01));
        if (s.k === 'line') {
          this.drawGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(p), new THREE.LineBasicMaterial({ color })));
        } else if (s.k === 'circle') {
          const pts = [];
          for (let i = 0; i <= 48; i++) pts.push(new THREE.Vector3(p[0].x + s.s * Math.cos((i / 48) * 2 * Math.PI), p[0].y + s.s * Math.sin((i / 48) * 2 * Math.PI), 0.02));
          this.drawGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color })));
        } else if (s.k === 'point' || s.k === 'sphere') {
          const r = s.k === 'sphere' ? s.s : 0.01 * Math.max(1, s.s);
          const m = new THREE.Mesh(new THREE.SphereGeometry(r, 12, 8), new THREE.MeshBasicMaterial({ color }));
          m.position.copy(p[0]);
          this.drawGroup.add(m);
        } else if (s.k === 'polygon' && p.length >= 3) {
          const shape = new THREE.Shape(p.map((v) => new THREE.Vector2(v.x, v.y)));
          const m = new THREE.Mesh(new THREE.ShapeGeometry(shape), new THREE.MeshBasicMaterial({ color, transparent: s.c[3] < 255, opacity: s.c[3] / 255, side: THREE.DoubleSide }));
          m.position.z = p[0].z;
          this.drawGroup.add(m);
        } else if (s.k === 'annotation') {
          const label = makeText(s.text, color.getStyle());
          label.position.copy(p[0]);
          this.drawGroup.add(label);
        }
      }
    }
  }

  // The top-down camera frames the field and its margin in the canvas, centred, aspect kept:
  // what a test computes a world point's pixel from.
  topDownBounds(width, height) {
    const vw = this.field.length + 2 * TOP_MARGIN_M, vh = this.field.width + 2 * TOP_MARGIN_M;
    const scale = Math.min(width / vw, height / vh); // pixels per metre
    const hw = width / scale / 2, hh = height / scale / 2;
    return { left: -hw, right: hw, top: hh, bottom: -hh, pixelsPerMetre: scale };
  }

  render(width, height, ballAt) {
    if (this.renderer.domElement.width !== width || this.renderer.domElement.height !== height) {
      this.renderer.setSize(width, height, false);
    }
    let camera;
    if (this.cameraMode === 'top') {
      const b = this.topDownBounds(width, height);
      Object.assign(this.ortho, { left: b.left, right: b.right, top: b.top, bottom: b.bottom });
      this.ortho.updateProjectionMatrix();
      camera = this.ortho;
    } else {
      this.persp.aspect = width / height;
      const target = ballAt ? new THREE.Vector3(ballAt.x, ballAt.y, ballAt.z) : new THREE.Vector3(0, 0, 0);
      if (this.cameraMode === 'follow') {
        this.persp.position.set(target.x - 5, target.y - 5, 4);
      } else {
        this.persp.position.set(0, -this.field.width / 2 - 9, 11);
        target.set(0, 0, 0);
      }
      this.persp.lookAt(target);
      this.persp.updateProjectionMatrix();
      camera = this.persp;
    }
    this.renderer.render(this.scene, camera);
  }
}

function makeText(text, style) {
  const canvas = document.createElement('canvas');
  canvas.width = 256;
  canvas.height = 64;
  const ctx = canvas.getContext('2d');
  ctx.font = 'bold 40px sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.lineWidth = 6;
  ctx.strokeStyle = '#000';
  ctx.strokeText(text, 128, 32);
  ctx.fillStyle = style;
  ctx.fillText(text, 128, 32);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
  sprite.scale.set(2.0, 0.5, 1);
  return sprite;
}

function makeLabel(text, side) {
  return makeText(text, side === 0 ? '#9cc2ff' : '#ffb0ac');
}
