/* dexgroup's report page: the 3-D view of a hand at its grasp, and what its object can do.
 *
 * The scene comes from the page's JSON data block (written by dexgroup.render.scene): the
 * elements of `dexgroup draw` (palm frame, links, joint axes, contacts and normals, the object,
 * the free and uncontrolled screws) with their points, and per screw the frames its slider
 * steps through (the hand and object along that motion, computed by dexgroup). Every name is
 * put on the page with textContent: it is shown as text, never read as markup.
 */
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("dexgroup-scene").textContent);
  const host = document.getElementById("view3d");
  const tip = document.getElementById("tip");
  const COLOR = {
    free: 0x1f77b4, uncontrolled: 0xd62728, joint: 0x808080, link: 0x404040, reach: 0xa0a0a0,
    contact: 0x111111, normal: 0x2ca02c, object: 0xff7f0e, frame: 0x222222, palm: 0x000000,
  };
  const L = data.scale > 0 ? data.scale : 1;

  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (err) {
    const p = document.createElement("p");
    p.className = "no-webgl";
    p.textContent = "This browser cannot draw the 3-D view: WebGL is not available (" + err.message + ").";
    host.appendChild(p);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const camera = new THREE.PerspectiveCamera(35, 1, L * 1e-3, L * 1e4);
  camera.up.set(0, 0, 1);
  scene.add(camera, new THREE.AmbientLight(0xffffff, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1, 1.5, 2);
  camera.add(sun);

  // -- drawing primitives: unit shapes placed by position, rotation and scale -------------
  const ROD = new THREE.CylinderGeometry(1, 1, 1, 14);
  const CONE = new THREE.ConeGeometry(1, 1, 18);
  const BALL = new THREE.SphereGeometry(1, 18, 12);
  const RING = new THREE.TorusGeometry(1, 0.12, 8, 32, 1.5 * Math.PI);
  const UP = new THREE.Vector3(0, 1, 0), OUT = new THREE.Vector3(0, 0, 1);
  const materials = {};
  function material(color, opacity) {
    const key = color + "/" + (opacity || 1);
    if (!materials[key]) {
      materials[key] = opacity ? new THREE.MeshBasicMaterial({ color, transparent: true, opacity,
        side: THREE.DoubleSide, depthWrite: false }) : new THREE.MeshLambertMaterial({ color });
    }
    return materials[key];
  }
  const v3 = (p) => new THREE.Vector3(p[0], p[1], p[2]);

  function rod(group, color, r) {
    const m = new THREE.Mesh(ROD, material(color));
    group.add(m);
    return (a, b) => {
      const d = new THREE.Vector3().subVectors(b, a), n = d.length();
      m.position.copy(a).addScaledVector(d, 0.5);
      m.quaternion.setFromUnitVectors(UP, n > 0 ? d.divideScalar(n) : UP);
      m.scale.set(r, Math.max(n, 1e-9), r);
    };
  }
  function arrow(group, color, r) {
    const shaft = rod(group, color, r), head = new THREE.Mesh(CONE, material(color));
    group.add(head);
    return (a, b) => {
      const d = new THREE.Vector3().subVectors(b, a), n = d.length(), h = Math.min(0.3 * n, 0.12 * L);
      const u = n > 0 ? d.clone().divideScalar(n) : UP;
      const base = b.clone().addScaledVector(u, -h);
      shaft(a, base);
      head.position.copy(base).addScaledVector(u, h / 2);
      head.quaternion.setFromUnitVectors(UP, u);
      head.scale.set(2.6 * r, h, 2.6 * r);
    };
  }
  function ball(group, color, r) {
    const m = new THREE.Mesh(BALL, material(color));
    m.scale.setScalar(r);
    group.add(m);
    return (a) => m.position.copy(a);
  }
  function ring(group, color, r) {  // three quarters of a circle about an axis: "turns about this line"
    const m = new THREE.Mesh(RING, material(color));
    m.scale.setScalar(r);
    group.add(m);
    return (at, u) => { m.position.copy(at); m.quaternion.setFromUnitVectors(OUT, u); };
  }
  function along(a, b, t) { return a.clone().lerp(b, t); }

  // -- one part per element: its meshes and how to move them to new points ---------------
  function build(e) {
    const g = new THREE.Group();
    let place;
    const k = e.kind, motion = e.motion || "";
    if (k === "frame") {
      place = arrow(g, COLOR.frame, 0.012 * L);
      const f = place;
      place = (P) => f(P[0], P[1]);
    } else if (k === "palm") {
      const f = ball(g, COLOR.palm, 0.05 * L);
      place = (P) => f(P[0]);
    } else if (k === "link") {
      const reach = rod(g, COLOR.reach, 0.008 * L), segs = [];
      for (let i = 1; i + 1 < e.points.length; i++) segs.push(rod(g, COLOR.link, 0.03 * L));
      const joints = e.points.slice(1, -1).map(() => ball(g, COLOR.link, 0.036 * L));
      place = (P) => {
        reach(P[0], P[1]);
        segs.forEach((f, i) => f(P[i + 1], P[i + 2]));
        joints.forEach((f, i) => f(P[i + 1]));
      };
    } else if (k === "joint" && e.points.length === 1) {  // universal or spherical: a ball at its point
      const f = ball(g, COLOR.joint, (motion === "spherical" ? 0.07 : 0.05) * L);
      place = (P) => f(P[0]);
    } else if (k === "joint" && motion === "translation") {
      const f = arrow(g, COLOR.joint, 0.016 * L);
      place = (P) => f(P[0], P[1]);
    } else if (k === "joint") {
      const f = rod(g, COLOR.joint, 0.016 * L), r = ring(g, COLOR.joint, 0.07 * L);
      place = (P) => {
        f(P[0], P[1]);
        r(along(P[0], P[1], 0.8), new THREE.Vector3().subVectors(P[1], P[0]).normalize());
      };
    } else if (k === "contact") {
      const f = ball(g, COLOR.contact, 0.045 * L);
      place = (P) => f(P[0]);
    } else if (k === "normal") {
      const f = arrow(g, COLOR.normal, 0.01 * L);
      place = (P) => f(P[0], P[1]);
    } else if (k === "object") {
      place = objectPart(g, e.points.length);
    } else if (k === "motion") {
      const color = e.role === "uncontrolled" ? COLOR.uncontrolled : COLOR.free;
      const r = (e.role === "uncontrolled" ? 0.02 : 0.012) * L;
      if (motion === "translation") {
        const f = arrow(g, color, r);
        place = (P) => f(P[1], P[2]);
      } else {
        const f = rod(g, color, r), turn = ring(g, color, 0.1 * L), turn2 = motion === "helical" ? ring(g, color, 0.1 * L) : null;
        place = (P) => {
          f(P[1], P[2]);
          const u = new THREE.Vector3().subVectors(P[2], P[1]).normalize();
          turn(along(P[1], P[2], 0.85), u);
          if (turn2) turn2(along(P[1], P[2], 0.85).addScaledVector(u, 0.06 * L), u);
        };
      }
    } else {
      place = () => {};
    }
    g.traverse((m) => { if (m.isMesh) m.userData.part = e.id; });
    return { group: g, place };
  }

  function objectPart(g, n) {  // the object, as the polygon of its contact points
    if (n === 1) {
      const f = ball(g, COLOR.object, 0.08 * L);
      return (P) => f(P[0]);
    }
    if (n === 2) {
      const f = rod(g, COLOR.object, 0.02 * L);
      return (P) => f(P[0], P[1]);
    }
    const geo = new THREE.BufferGeometry();
    const pos = new Float32Array(9 * n);
    geo.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
    const fan = new THREE.Mesh(geo, material(COLOR.object, 0.22));
    g.add(fan);
    const edges = [];
    for (let i = 0; i < n; i++) edges.push(rod(g, COLOR.object, 0.01 * L));
    return (P) => {
      const c = new THREE.Vector3();
      P.forEach((p) => c.add(p));
      c.divideScalar(n);
      const a = geo.attributes.position;
      for (let i = 0; i < n; i++) {
        const p = P[i], q = P[(i + 1) % n];
        a.setXYZ(3 * i, c.x, c.y, c.z);
        a.setXYZ(3 * i + 1, p.x, p.y, p.z);
        a.setXYZ(3 * i + 2, q.x, q.y, q.z);
        edges[i](p, q);
      }
      a.needsUpdate = true;
      geo.computeBoundingSphere();
    };
  }

  const parts = data.elements.map((e) => {
    const part = build(e);
    part.element = e;
    part.points = e.points.map(v3);
    part.place(part.points);
    scene.add(part.group);
    return part;
  });
  const pickable = () => parts.filter((p) => visibleIn(p.group)).flatMap((p) => p.group.children);
  function visibleIn(o) {
    for (; o; o = o.parent) if (!o.visible) return false;
    return true;
  }

  // -- camera: the whole hand in view, from the front and a little above ------------------
  const all = parts.flatMap((p) => p.points);
  const box = new THREE.Box3().setFromPoints(all);
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, L);
  camera.position.copy(centre).add(new THREE.Vector3(1.1, -2.0, 1.2).normalize().multiplyScalar(2.3 * radius));
  camera.lookAt(centre);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();

  let frames = 0, pending = false;
  function redraw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      renderer.render(scene, camera);
      frames += 1;
    });
  }
  controls.addEventListener("change", redraw);
  function resize() {
    const w = Math.max(host.clientWidth, 100), h = Math.max(host.clientHeight, 100);
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    redraw();
  }
  new ResizeObserver(resize).observe(host);
  resize();

  // -- labels on hover -----------------------------------------------------------------------
  const ray = new THREE.Raycaster();
  function hit(clientX, clientY) {
    const r = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    ray.setFromCamera(ndc, camera);
    const hits = ray.intersectObjects(pickable(), false);
    return hits.length ? parts[hits[0].object.userData.part] : null;
  }
  function show(part, clientX, clientY) {
    if (!part) {
      tip.hidden = true;
      return;
    }
    const [title, detail] = part.element.hover;
    tip.replaceChildren();
    const t = document.createElement("strong");
    t.textContent = title;
    tip.appendChild(t);
    if (detail) {
      const d = document.createElement("span");
      d.textContent = detail;
      tip.appendChild(d);
    }
    const r = host.getBoundingClientRect();
    tip.style.left = Math.min(clientX - r.left + 14, r.width - 40) + "px";
    tip.style.top = Math.max(clientY - r.top - 10, 0) + "px";
    tip.hidden = false;
  }
  renderer.domElement.addEventListener("pointermove", (ev) => show(hit(ev.clientX, ev.clientY), ev.clientX, ev.clientY));
  renderer.domElement.addEventListener("pointerleave", () => { tip.hidden = true; });

  // -- toggles and sliders -----------------------------------------------------------------
  function checkbox(list, text, swatch, onchange) {
    const label = document.createElement("label");
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = true;
    box.addEventListener("change", () => { onchange(box.checked); redraw(); });
    label.appendChild(box);
    if (swatch) {
      const s = document.createElement("span");
      s.className = "swatch " + swatch;
      label.appendChild(s);
    }
    label.appendChild(document.createTextNode(text));
    list.appendChild(label);
    return box;
  }
  const fingerList = document.getElementById("finger-toggles");
  data.fingers.forEach((f) => {
    const box = checkbox(fingerList, f.name, "", (on) => f.elements.forEach((i) => { parts[i].group.visible = on; }));
    box.dataset.finger = f.name;
  });

  const screwList = document.getElementById("screw-controls");
  data.analyses.forEach((text) => {
    const p = document.createElement("p");
    p.className = "analysis";
    p.textContent = text;
    screwList.appendChild(p);
  });
  const sliders = [];
  function pose(screw, k) {  // the hand and object at frame k of the screw's path
    const frame = screw.frames[k];
    let at = 0;
    screw.moving.forEach((i) => {
      const part = parts[i];
      const P = part.element.points.map((_, j) => new THREE.Vector3(frame[at + 3 * j], frame[at + 3 * j + 1], frame[at + 3 * j + 2]));
      at += 3 * P.length;
      part.points = P;
      part.place(P);
    });
  }
  data.screws.forEach((screw) => {
    const row = document.createElement("div");
    row.className = "screw " + screw.role;
    screwList.appendChild(row);
    const box = checkbox(row, screw.title, screw.role, (on) => { parts[screw.id].group.visible = on; });
    box.dataset.screw = String(screw.id);
    const slide = document.createElement("div");
    slide.className = "slide";
    const input = document.createElement("input");
    input.type = "range";
    input.min = "0";
    input.max = String(screw.values.length - 1);
    input.step = "1";
    input.value = String(screw.zero);
    input.dataset.screw = String(screw.id);
    input.setAttribute("aria-label", "move the object along " + screw.title);
    const out = document.createElement("output");
    const note = document.createElement("span");
    note.className = "mode " + screw.mode;
    note.textContent = screw.note;
    const readout = () => {
      const s = screw.values[Number(input.value)];
      out.textContent = (s >= 0 ? "+" : "−") + Math.abs(s).toPrecision(2) + " " + screw.unit;
    };
    input.addEventListener("input", () => {
      sliders.forEach((other) => {
        if (other.input !== input && other.input.value !== String(other.screw.zero)) {
          other.input.value = String(other.screw.zero);
          other.readout();
        }
      });
      parts.forEach((p) => { p.points = p.element.points.map(v3); p.place(p.points); });
      pose(screw, Number(input.value));
      readout();
      redraw();
    });
    readout();
    slide.append(input, out, note);
    row.appendChild(slide);
    sliders.push({ input, screw, readout });
  });

  // -- for tests and for people reading the page with the browser's console ----------------
  window.dexgroupView = {
    frames: () => frames,
    visible: (id) => visibleIn(parts[id].group),
    position: (id) => parts[id].points.map((p) => [p.x, p.y, p.z]),
    point: (id, t) => {  // where on the screen a point of a part is: t along its first segment (or its drawn line)
      const P = parts[id].points, e = parts[id].element;
      const [a, b] = e.kind === "motion" ? [P[1], P[2]] : [P[0], P[1] || P[0]];
      const q = along(a, b, t).project(camera), r = renderer.domElement.getBoundingClientRect();
      return { x: r.left + (q.x + 1) / 2 * r.width, y: r.top + (1 - q.y) / 2 * r.height };
    },
  };
})();
