// MRNAV replay page (docs/viewer.md): reads an output directory of mrnav-experiment or of the
// stack (summary.json and scene_<run>.json), draws robots, obstacles, trails and plans with
// three.js, and offers a time slider, play/pause/speed, a list of collision events that jumps to
// each one, and a robot panel (click a robot) with its plans and planning failures.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const params = new URLSearchParams(location.search);
const dir = params.get("dir") ?? "run/";
const runIndex = Number(params.get("run") ?? 0);
const $ = (id) => document.getElementById(id);

async function fetchJson(name, required) {
  const response = await fetch(dir + name, { cache: "no-store" });
  if (!response.ok) {
    if (!required) return null;
    throw new Error(`${dir}${name}: HTTP ${response.status}`);
  }
  return response.json();
}

function rgb(c) { return new THREE.Color(c[0], c[1], c[2]); }

class Viewer {
  constructor(scene, summary) {
    this.data = scene;
    this.summary = summary;
    this.frames = scene.frames;
    this.count = scene.robots.length;
    this.frame = 0;
    this.selected = -1;
    this.playing = false;
    this.playTime = 0;
    this.stateColors = scene.states.map((s) => rgb(s.color));
    this.events = (summary?.collision_events ?? []).filter((e) => e.run === runIndex);
    this.buildRenderer();
    this.buildWorld();
    this.buildControls();
    this.setFrame(0);
  }

  buildRenderer() {
    const view = $("view");
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setSize(view.clientWidth, view.clientHeight);
    this.renderer.setClearColor(0x1d2026);
    view.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    const lo = new THREE.Vector3(...this.data.workspace.min);
    const hi = new THREE.Vector3(...this.data.workspace.max);
    this.center = lo.clone().add(hi).multiplyScalar(0.5);
    const diagonal = hi.clone().sub(lo).length();
    this.camera = new THREE.PerspectiveCamera(45, view.clientWidth / view.clientHeight, 0.05, 20 * diagonal);
    this.camera.up.set(0, 0, 1);
    this.camera.position.copy(this.center).add(new THREE.Vector3(0.1, -0.58, 0.5).multiplyScalar(diagonal));
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(this.center);
    this.controls.update();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(0.3, -0.5, 1.0);
    this.scene.add(sun);
    window.addEventListener("resize", () => this.resize());
  }

  resize() {
    const view = $("view");
    this.camera.aspect = view.clientWidth / view.clientHeight;
    this.camera.updateProjectionMatrix();
    this.renderer.setSize(view.clientWidth, view.clientHeight);
  }

  buildWorld() {
    const d = this.data;
    const lo = new THREE.Vector3(...d.workspace.min);
    const hi = new THREE.Vector3(...d.workspace.max);
    const size = hi.clone().sub(lo);
    // Floor grid (1 m) and workspace outline.
    const extent = Math.ceil(Math.max(size.x, size.y));
    const grid = new THREE.GridHelper(extent, extent, 0x556070, 0x3a414c);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(this.center.x, this.center.y, lo.z);
    this.scene.add(grid);
    const outline = new THREE.LineSegments(
      new THREE.EdgesGeometry(new THREE.BoxGeometry(size.x, size.y, size.z)),
      new THREE.LineBasicMaterial({ color: 0x667080 }));
    outline.position.copy(this.center);
    this.scene.add(outline);
    // Obstacles: one instanced box mesh.
    const unit = new THREE.BoxGeometry(1, 1, 1);
    if (d.obstacles.length > 0) {
      const mesh = new THREE.InstancedMesh(unit,
        new THREE.MeshStandardMaterial({ color: 0x8c8f96, roughness: 0.9 }), d.obstacles.length);
      const m = new THREE.Matrix4();
      d.obstacles.forEach((b, i) => {
        m.makeScale(b[3] - b[0], b[4] - b[1], b[5] - b[2]);
        m.setPosition((b[0] + b[3]) / 2, (b[1] + b[4]) / 2, (b[2] + b[5]) / 2);
        mesh.setMatrixAt(i, m);
      });
      this.scene.add(mesh);
    }
    // Robots, goals, trails, collision markers, plans.
    this.robots = [];
    this.trails = [];
    this.markers = [];
    this.planLines = [];
    const positions = this.frames.positions;
    for (const r of d.robots) {
      const s = [r.max[0] - r.min[0], r.max[1] - r.min[1], r.max[2] - r.min[2]];
      const body = new THREE.Mesh(new THREE.BoxGeometry(...s),
        new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.5 }));
      body.userData.robot = r.id;
      body.add(new THREE.LineSegments(new THREE.EdgesGeometry(body.geometry),
        new THREE.LineBasicMaterial({ color: rgb(r.color) })));
      this.scene.add(body);
      this.robots.push(body);
      const goal = new THREE.Mesh(new THREE.SphereGeometry(0.06, 12, 8),
        new THREE.MeshBasicMaterial({ color: rgb(r.color), transparent: true, opacity: 0.7 }));
      goal.position.set(...r.goal);
      this.scene.add(goal);
      const trail = new Float32Array(3 * positions.length);
      positions.forEach((p, k) => trail.set(p.slice(3 * r.id, 3 * r.id + 3), 3 * k));
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute("position", new THREE.BufferAttribute(trail, 3));
      const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: rgb(r.color) }));
      this.scene.add(line);
      this.trails.push(line);
      const marker = new THREE.Mesh(new THREE.SphereGeometry(Math.max(...s), 20, 14),
        new THREE.MeshBasicMaterial({ color: 0xff2020, transparent: true, opacity: 0.35, depthWrite: false }));
      marker.visible = false;
      this.scene.add(marker);
      this.markers.push(marker);
      const plan = new THREE.Line(new THREE.BufferGeometry(),
        new THREE.LineBasicMaterial({ color: rgb(r.color).lerp(new THREE.Color(1, 1, 1), 0.4) }));
      plan.visible = false;
      this.scene.add(plan);
      this.planLines.push(plan);
    }
    this.raycaster = new THREE.Raycaster();
    this.renderer.domElement.addEventListener("click", (e) => this.pick(e));
  }

  buildControls() {
    const slider = $("slider");
    slider.max = String(this.frames.t.length - 1);
    slider.addEventListener("input", () => { this.playing = false; this.updatePlay(); this.setFrame(Number(slider.value)); });
    $("play").addEventListener("click", () => {
      if (this.frame >= this.frames.t.length - 1) this.setFrame(0);
      this.playing = !this.playing;
      this.playTime = this.frames.t[this.frame];
      this.last = performance.now();
      this.updatePlay();
    });
    $("trails").addEventListener("change", () => this.setFrame(this.frame));
    $("plans").addEventListener("change", () => this.setFrame(this.frame));
    const list = $("events");
    list.replaceChildren();
    this.events.forEach((e, i) => {
      const li = document.createElement("li");
      li.dataset.index = String(i);
      li.dataset.kind = e.kind;
      li.dataset.robots = e.robots.join(",");
      li.dataset.start = String(e.start_s);
      li.dataset.end = String(e.end_s);
      const who = e.kind === "teammate" ? `robots ${e.robots[0]} and ${e.robots[1]}` : `robot ${e.robots[0]} and an obstacle`;
      li.textContent = `${e.start_s.toFixed(2)}-${e.end_s.toFixed(2)} s: ${who}`;
      li.addEventListener("click", () => this.jumpToEvent(i));
      list.appendChild(li);
    });
    $("event-count").textContent = `(${this.events.length})`;
    const legend = $("legend");
    legend.replaceChildren(...this.data.states.map((s) => {
      const item = document.createElement("div");
      const sw = document.createElement("span");
      sw.className = "swatch";
      sw.style.background = `rgb(${s.color.map((c) => Math.round(255 * c)).join(",")})`;
      item.append(sw, s.name.replace("_", " "));
      return item;
    }));
    const s = this.summary;
    $("title").textContent = `${this.data.scenario} (run ${runIndex}, ${this.data.source})`;
    $("status").textContent = `${this.count} robots, ${this.frames.t.at(-1).toFixed(1)} s` +
      (s ? `, ${s.colliding_robots} colliding, ${s.deadlocked_robots} deadlocked, ${s.planning_failures} failed plans` : ", no summary.json");
  }

  updatePlay() { $("play").textContent = this.playing ? "Pause" : "Play"; }

  /// Frame at or after time t: a robot is drawn colliding at the first frame after the contact.
  frameAt(t) {
    const times = this.frames.t;
    let k = times.findIndex((x) => x >= t - 1e-9);
    if (k < 0) k = times.length - 1;
    return k;
  }

  jumpToEvent(i) {
    const e = this.events[i];
    this.playing = false;
    this.updatePlay();
    document.querySelectorAll("#events li").forEach((li) => li.classList.toggle("current", Number(li.dataset.index) === i));
    this.select(e.robots[0]);
    this.setFrame(this.frameAt(e.start_s));
  }

  activePlan(robot, t) {
    const plans = this.data.plans[robot];
    let lo = 0;
    let hi = plans.length - 1;
    let found = -1;
    while (lo <= hi) {  // last plan with t0 <= t
      const mid = (lo + hi) >> 1;
      if (plans[mid].t0 <= t + 1e-9) { found = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return found < 0 ? null : plans[found];
  }

  setFrame(k) {
    this.frame = Math.max(0, Math.min(k, this.frames.t.length - 1));
    const t = this.frames.t[this.frame];
    const p = this.frames.positions[this.frame];
    const states = this.frames.states[this.frame];
    const trails = $("trails").checked;
    const allPlans = $("plans").checked;
    for (let i = 0; i < this.count; ++i) {
      this.robots[i].position.set(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      this.robots[i].material.color.copy(this.stateColors[states[i]]);
      this.robots[i].scale.setScalar(i === this.selected ? 1.3 : 1.0);
      this.markers[i].visible = states[i] === 4;
      this.markers[i].position.copy(this.robots[i].position);
      this.trails[i].visible = trails;
      this.trails[i].geometry.setDrawRange(0, this.frame + 1);
      const show = allPlans || i === this.selected;
      const plan = show ? this.activePlan(i, t) : null;
      this.planLines[i].visible = plan !== null;
      if (plan !== null) {
        this.planLines[i].geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(plan.points), 3));
        this.planLines[i].geometry.computeBoundingSphere();
      }
    }
    $("slider").value = String(this.frame);
    $("time").textContent = `t = ${t.toFixed(2)} s`;
    document.body.dataset.frame = String(this.frame);
    this.updatePanel();
  }

  pick(event) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1,
      -((event.clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObjects(this.robots, false)[0];
    this.select(hit ? hit.object.userData.robot : -1);
    this.setFrame(this.frame);
  }

  select(robot) {
    this.selected = robot;
    const panel = $("robot-panel");
    panel.hidden = robot < 0;
    if (robot < 0) return;
    const failures = this.data.failures.filter((f) => f.robot === robot);
    const list = $("failures");
    list.replaceChildren(...failures.map((f) => {
      const li = document.createElement("li");
      li.textContent = `${f.t.toFixed(2)} s ${f.status}${f.message ? ": " + f.message : ""}`;
      li.addEventListener("click", () => this.setFrame(this.frameAt(f.t)));
      return li;
    }));
    $("failure-count").textContent = `(${failures.length})`;
  }

  updatePanel() {
    if (this.selected < 0) return;
    const r = this.selected;
    const t = this.frames.t[this.frame];
    const state = this.data.states[this.frames.states[this.frame][r]].name.replace("_", " ");
    const plan = this.activePlan(r, t);
    const outcome = this.summary?.per_robot?.find((o) => o.run === runIndex && o.robot === r);
    $("robot-title").textContent = `Robot ${r}: ${state}`;
    const lines = [
      plan ? `plan from ${plan.t0.toFixed(2)} s (${this.data.plans[r].length} plans in the run)` : "no plan yet",
    ];
    if (outcome) {
      lines.push(`${outcome.reached_goal ? "reached its goal" : "deadlocked"}` +
        (outcome.navigation_duration_s !== null ? ` at ${outcome.navigation_duration_s.toFixed(2)} s` : "") +
        `, ${outcome.collided ? `collided (${outcome.collision_duration_s.toFixed(2)} s)` : "no collision"}` +
        `, ${outcome.planning_failures}/${outcome.planning_iterations} plans failed`);
    }
    $("robot-outcome").textContent = lines.join("; ");
  }

  tick(now) {
    if (this.playing) {
      const speed = Number($("speed").value);
      this.playTime += ((now - this.last) / 1000) * speed;
      const k = this.frameAt(this.playTime);
      if (k !== this.frame) this.setFrame(k);
      if (this.frame >= this.frames.t.length - 1) { this.playing = false; this.updatePlay(); }
    }
    this.last = now;
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
  }
}

async function main() {
  const scene = await fetchJson(`scene_${runIndex}.json`, true);
  const summary = await fetchJson("summary.json", false);
  const viewer = new Viewer(scene, summary);
  window.mrnavViewer = viewer;
  const loop = (now) => { viewer.tick(now); requestAnimationFrame(loop); };
  viewer.tick(performance.now());
  document.body.dataset.ready = "1";
  requestAnimationFrame(loop);
}

main().catch((e) => {
  $("status").textContent = `cannot open the run: ${e.message} (run mrnav-experiment with --mcap)`;
  document.body.dataset.ready = "error";
  console.error(e);
});
