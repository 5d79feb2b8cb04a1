// The pushgrasp workbench page: talks to `pushgrasp serve`'s JSON API (docs/serve.md) and draws the
// part, the candidates and the selected grasp as SVG. Plain modern JavaScript, no dependencies.

const SVG = "http://www.w3.org/2000/svg";
const $ = (selector) => document.querySelector(selector);
const $$ = (selector) => [...document.querySelectorAll(selector)];

const app = {
  session: "",
  state: null,     // the server's /api/state
  counts: null,    // per candidate [pulls, successes] of the ranking
  ranking: null,   // the finished ranking (rank --json)
  selected: null,  // {id, center, angle_deg, opening}
  plan: null,      // the finished plan (plan.json)
  study: null,     // the finished sensing study (tradeoff.json)
  polling: false,
};

// ---- The API ----

async function call(method, path, body, raw) {
  const options = { method, headers: { "X-Pushgrasp-Session": app.session } };
  if (method === "POST") {
    options.body = raw !== undefined ? raw : JSON.stringify(body ?? {});
    options.headers["Content-Type"] = raw !== undefined ? "application/octet-stream" : "application/json";
  }
  const response = await fetch(path, options);
  let json;
  try {
    json = await response.json();
  } catch {
    json = { error: `HTTP ${response.status}` };
  }
  if (!response.ok) {
    showError(json.field || "job", json.error || `HTTP ${response.status}`);
    return null;
  }
  return json;
}

// The message next to the field it names (every element that shows that field's errors).
function showError(field, message) {
  const places = $$(`[data-error-for="${CSS.escape(field)}"]`);
  (places.length ? places : $$('[data-error-for="job"]')).forEach((e) => (e.textContent = message));
}
function clearErrors(field) {
  $$(field ? `[data-error-for="${CSS.escape(field)}"]` : "[data-error-for]").forEach((e) => (e.textContent = ""));
}

// ---- Opening and settings ----

function adopt(state) {
  if (!state) return;
  const partChanged = !app.state || app.state.opened !== state.opened ||
    JSON.stringify(app.state.candidates.candidates) !== JSON.stringify(state.candidates.candidates);
  app.state = state;
  if (partChanged) {
    app.counts = null;
    app.ranking = null;
    app.selected = null;
    app.plan = null;
    showGrasp();
    app.study = null;
    for (const link of ["#download-plan", "#download-report", "#download-tradeoff-json", "#download-tradeoff-html"])
      $(link).classList.add("disabled");
    $("#plan-result").textContent = "";
    $("#tradeoff-recommendation").textContent = "";
    $("#tradeoff-frontier").hidden = true;
  }
  $("#opened").textContent = `${state.opened} (part ${state.part.name}, ${state.candidates.candidates.length} candidates)`;
  $("#download-scenario").href = `/api/download/scenario.yaml?session=${app.session}`;
  for (const [link, name] of [["#download-plan", "plan.json"], ["#download-report", "report.html"],
    ["#download-tradeoff-json", "tradeoff.json"], ["#download-tradeoff-html", "tradeoff.html"]])
    $(link).href = `/api/download/${name}?session=${app.session}`;
  renderSettings();
  renderSliders();
  drawMap();
}

async function openUpload(file) {
  clearErrors();
  const content = await file.arrayBuffer();
  adopt(await call("POST", `/api/open?name=${encodeURIComponent(file.name)}`, undefined, content));
  if (app.state && app.state.opened === file.name) await startRank();
}

async function openBundled(name) {
  clearErrors();
  adopt(await call("POST", "/api/open", { bundled: name }));
  if (app.state && app.state.opened === name) await startRank();
}

// Applies one setting; true if the server took it.
async function set(key, value) {
  clearErrors(key);
  const state = await call("POST", "/api/set", { key, value });
  if (!state) return false;
  adopt(state);
  return true;
}

function renderSettings() {
  const table = $("#settings");
  table.textContent = "";
  let section = "";
  for (const field of app.state.form) {
    if (field.section !== section) {
      section = field.section;
      const header = table.insertRow();
      const th = document.createElement("th");
      th.colSpan = 2;
      th.textContent = section;
      header.appendChild(th);
    }
    const row = table.insertRow();
    if (field.edited) row.classList.add("edited");
    row.title = `${field.key}: ${field.doc}`;  // the declaration's line
    row.insertCell().textContent = field.key.slice(section.length + 1);
    const cell = row.insertCell();
    const input = document.createElement("input");
    input.name = field.key;
    // Numbers as number fields with the declared closed ends; the server checks every end anyway.
    if (field.kind === "number" || field.kind === "integer") {
      input.type = "number";
      input.step = field.kind === "integer" ? "1" : "any";
      if ("min" in field) input.min = field.min;
      if ("max" in field) input.max = field.max;
    }
    input.value = field.value;
    input.title = `${field.key}: ${field.doc}`;
    input.addEventListener("change", async () => {
      if (field.section !== "part") {
        if (await set(field.key, input.value.trim())) reevaluate();
        return;
      }
      // The part's mass keys are valid only together: every one changed is sent at once.
      const edits = app.state.form.filter((f) => f.section === "part")
        .map((f) => ({ key: f.key, value: $(`#settings input[name="${CSS.escape(f.key)}"]`).value.trim(), was: f.value }))
        .filter((e) => e.key === field.key || e.value !== e.was).map(({ key, value }) => ({ key, value }));
      clearErrors();
      const state = await call("POST", "/api/set", { edits });
      if (state) {
        adopt(state);
        reevaluate();
      }
    });
    cell.appendChild(input);
    if (field.unit) {
      const unit = document.createElement("span");
      unit.className = "unit";
      unit.textContent = field.unit;
      cell.appendChild(unit);
    }
    const range = document.createElement("span");
    range.className = "range";
    range.textContent = field.range || (field.choices ? field.choices.join(" | ") : "");
    cell.appendChild(range);
    const error = document.createElement("div");
    error.className = "error";
    error.dataset.errorFor = field.key;
    cell.appendChild(error);
  }
}

function formValue(key) {
  const field = app.state.form.find((f) => f.key === key);
  return field ? field.value : "";
}

function renderSliders() {
  const position = $("#slider-position");
  // Round steps (0.1 mm for a part of 150 mm), so that a slider's values read back as typed.
  const step = 10 ** Math.floor(Math.log10(app.state.part.diameter / 200));
  position.step = step;
  position.max = Math.round(app.state.part.diameter / 2 / step) * step;
  for (const slider of [position, $("#slider-orientation")]) {
    slider.value = formValue(slider.dataset.key);
    slider.parentElement.querySelector("output").textContent = `${formValue(slider.dataset.key)} ${slider === position ? app.state.units : ""}`;
  }
}

// ---- The map ----

// Viridis, by five stops.
function colour(q) {
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const x = Math.min(Math.max(q, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2);
  const t = x - i;
  const c = stops[i].map((v, k) => Math.round(v + (stops[i + 1][k] - v) * t));
  return `rgb(${c.join(",")})`;
}

// A candidate's estimate: the ranking's posterior mean (1 + s) / (2 + n), as rank --json reports it.
function estimate(index) {
  const count = app.counts && app.counts[index];
  if (!count || count[0] === 0) return null;
  return { pulls: count[0], successes: count[1], mean: (1 + count[1]) / (2 + count[0]) };
}

function axisEnds(c) {
  const a = (c.angle_deg * Math.PI) / 180;
  const dx = (Math.cos(a) * c.opening) / 2, dy = (Math.sin(a) * c.opening) / 2;
  return [[c.center[0] - dx, c.center[1] - dy], [c.center[0] + dx, c.center[1] + dy]];
}

function element(name, attributes, parent) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function drawMap() {
  const svg = $("#map");
  svg.textContent = "";
  if (!app.state) return;
  const { part, candidates } = app.state;
  const points = [...part.outline];
  for (const c of candidates.candidates) points.push(...axisEnds(c));
  const xs = points.map((p) => p[0]), ys = points.map((p) => p[1]);
  const pad = part.diameter * 0.08;
  const [x0, x1, y0, y1] = [Math.min(...xs) - pad, Math.max(...xs) + pad, Math.min(...ys) - pad, Math.max(...ys) + pad];
  svg.setAttribute("viewBox", `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`);
  const g = element("g", { transform: "scale(1,-1)" }, svg);  // the part frame, y up
  const path = (polygon) => "M" + polygon.map((p) => p.join(",")).join("L") + "Z";
  element("path", { d: path(part.outline), class: "part", "stroke-width": part.diameter / 300 }, g);
  for (const hole of part.holes) element("path", { d: path(hole), class: "hole", "stroke-width": part.diameter / 300 }, g);
  const width = part.diameter / 150;
  candidates.candidates.forEach((c, index) => {
    const [a, b] = axisEnds(c);
    const e = estimate(index);
    const line = element("line", {
      x1: a[0], y1: a[1], x2: b[0], y2: b[1], class: "candidate", "data-id": c.id, "data-index": index,
      stroke: e ? colour(e.mean) : "#b8b8b8", "stroke-width": width, "stroke-opacity": 0.75,
    }, g);
    if (app.selected && app.selected.id === c.id) line.classList.add("selected");
    line.addEventListener("mousemove", (event) => showTooltip(event, c, index));
    line.addEventListener("mouseleave", () => ($("#tooltip").hidden = true));
    line.addEventListener("click", () => select(c));
  });
  if (app.plan) {
    const [a, b] = axisEnds(app.plan.best.grasp);
    element("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], class: "best", "stroke-width": width / 2 }, g);
  }
  // The outline once more on top, so that the grip lines do not hide it.
  element("path", { d: path(part.outline), fill: "none", stroke: "#222", "stroke-width": part.diameter / 250 }, g);
  if (app.selected) draggable(drawJaws(g, app.selected), g);
  element("circle", { cx: part.centroid[0], cy: part.centroid[1], r: part.diameter / 150, fill: "#222" }, g);
}

// Both jaws at the pre-grasp pose, jaw 1 (the pushing one) at −opening/2 along the closing axis.
function drawJaws(parent, grasp) {
  const { jaw_length: length, jaw_thickness: thickness } = app.state.gripper;
  const g = element("g", { class: "jaws" }, parent);
  for (const side of [-1, 1]) {
    const x = side * (grasp.opening / 2 + thickness / 2);
    element("rect", {
      x: x - thickness / 2, y: -length / 2, width: thickness, height: length, class: "jaw",
      "stroke-width": app.state.part.diameter / 400,
      transform: `translate(${grasp.center[0]},${grasp.center[1]}) rotate(${grasp.angle_deg})`,
    }, g);
  }
  return g;
}

// Dragging the jaws moves the grasp's center (angle and opening kept); on release the moved grasp
// is evaluated like a candidate.
function draggable(jaws, frame) {
  const toPart = (event) => {
    const point = new DOMPoint(event.clientX, event.clientY).matrixTransform(frame.getScreenCTM().inverse());
    return [point.x, point.y];
  };
  jaws.addEventListener("pointerdown", (down) => {
    down.preventDefault();
    jaws.setPointerCapture(down.pointerId);
    const start = toPart(down);
    let delta = [0, 0];
    const move = (event) => {
      const at = toPart(event);
      delta = [at[0] - start[0], at[1] - start[1]];
      jaws.setAttribute("transform", `translate(${delta[0]},${delta[1]})`);
    };
    const up = () => {
      jaws.removeEventListener("pointermove", move);
      jaws.removeEventListener("pointerup", up);
      if (Math.hypot(...delta) < app.state.part.diameter / 500) return;  // a click, not a drag
      const g = app.selected;
      const round = (v) => +v.toFixed(3);
      select({ id: "dragged", center: [round(g.center[0] + delta[0]), round(g.center[1] + delta[1])], angle_deg: g.angle_deg, opening: g.opening });
    };
    jaws.addEventListener("pointermove", move);
    jaws.addEventListener("pointerup", up);
  });
}

function showTooltip(event, c, index) {
  const tip = $("#tooltip");
  const e = estimate(index);
  const units = app.state.units;
  tip.textContent = `${c.id}: center (${c.center.map((v) => v.toFixed(2)).join(", ")}) ${units}\n` +
    `angle ${c.angle_deg.toFixed(2)} deg, opening ${c.opening.toFixed(2)} ${units}\n` +
    (e ? `estimate ${e.mean.toFixed(3)} (${e.successes}/${e.pulls} samples)` : "not sampled yet");
  const box = $("#map-panel").getBoundingClientRect();
  tip.style.left = `${event.clientX - box.left + 12}px`;
  tip.style.top = `${event.clientY - box.top + 12}px`;
  tip.hidden = false;
}

// ---- Jobs ----

function progress(kind, status) {
  if (!kind) return;
  const bar = $(`#${kind === "evaluate" ? "eval" : kind}-progress`);
  const label = $(`#${kind === "evaluate" ? "eval" : kind}-state`);
  bar.value = status.total > 0 ? status.done / status.total : 0;
  label.textContent = status.state === "running" ? `${status.stage || "starting"} ${status.done}/${status.total}` : status.state;
  label.dataset.state = status.state;
  $(`.cancel[data-kind="${kind}"]`).hidden = status.state !== "running";
}

async function poll() {
  if (app.polling) return;
  app.polling = true;
  try {
    for (;;) {
      const status = await call("GET", "/api/job");
      if (!status || status.state === "none") break;
      handle(status);
      if (status.state !== "running") break;
      await new Promise((resolve) => setTimeout(resolve, 150));
    }
  } finally {
    app.polling = false;
  }
}

function handle(status) {
  progress(status.kind, status);
  if (status.error) showError(status.field || "job", status.error);
  if (status.kind === "rank") {
    if (status.counts) app.counts = status.counts;
    if (status.result) {
      app.ranking = status.result;
      const byId = new Map(status.result.ranking.map((r) => [r.id, r]));
      app.counts = app.state.candidates.candidates.map((c) => {
        const r = byId.get(c.id);
        return r ? [r.pulls, r.successes] : [0, 0];
      });
      $("#rank-state").textContent = `done: recommended ${status.result.recommended}, ${status.result.samples} samples`;
    }
    drawMap();
  } else if (status.kind === "evaluate") {
    const q = status.result || status.partial;
    if (q) showQuality(q, status.state);
  } else if (status.kind === "plan" && status.result) {
    app.plan = status.result;
    showPlan(status.result);
    drawMap();
  } else if (status.kind === "tradeoff" && status.result) {
    app.study = status.result;
    showStudy(status);
  }
}

async function start(kind, body) {
  clearErrors("job");
  const status = await call("POST", `/api/${kind}`, body);
  if (status) {
    handle(status);
    await poll();
  }
}
const startRank = () => start("rank");

function select(c) {
  app.selected = { id: c.id, center: c.center, angle_deg: c.angle_deg, opening: c.opening };
  showGrasp();
  drawMap();
  reevaluate();
  showRuns();
}

// ---- The push-grasp replayed, and the strip of sampled outcomes ----

const graspOf = (g) => ({ center: g.center, angle_deg: g.angle_deg, opening: g.opening });

// The nominal push-grasp animated, then the strip of samples 0…15 (each click replays one).
async function showRuns() {
  const grasp = app.selected;
  const nominal = await call("POST", "/api/runs", { grasp: graspOf(grasp), error: { dx: 0, dy: 0, dtheta_deg: 0 } });
  if (!nominal || app.selected !== grasp) return;
  animate(nominal.runs[0], nominal.friction);
  const strip = await call("POST", "/api/runs", { grasp: graspOf(grasp), samples: 16 });
  if (!strip || app.selected !== grasp) return;
  const box = $("#strip");
  box.textContent = "";
  for (const run of strip.runs) {
    const chip = document.createElement("span");
    chip.className = `chip ${run.success ? "success" : "failure"}`;
    chip.textContent = run.label.replace("sample ", "");
    chip.title = `${run.label}: ${run.outcome}; pose error dx ${run.error.dx.toFixed(2)}, dy ${run.error.dy.toFixed(2)}, dtheta ${run.error.dtheta_deg.toFixed(2)} deg`;
    chip.addEventListener("click", async () => {
      const replay = await call("POST", "/api/runs", { grasp: graspOf(grasp), error: run.error, label: run.label });
      if (!replay) return;
      $$("#strip .chip").forEach((c) => c.classList.remove("playing"));
      chip.classList.add("playing");
      animate(replay.runs[0], replay.friction);
    });
    box.appendChild(chip);
  }
}

// One push-grasp in the gripper frame, frame by frame (at most 60 frames, the pre-grasp pose first),
// ending on its contacts with their friction cones.
function animate(run, friction) {
  const svg = $("#replay");
  const { part, gripper } = app.state;
  const opening = app.selected.opening;
  const c = part.centroid;
  const frames = [{ phase: "pre-grasp", part_pose: run.start, jaw1_x: -opening / 2, jaw2_x: opening / 2 }];
  const every = Math.max(1, Math.ceil(run.frames.length / 59));
  run.frames.forEach((s, i) => (i % every === 0 || i === run.frames.length - 1) && frames.push(s));
  // p_gripper = R(θ)·p_part + (x, y)
  const place = (p) => {
    const t = (p.theta_deg * Math.PI) / 180;
    return part.outline.map(([x, y]) => [Math.cos(t) * x - Math.sin(t) * y + p.x, Math.sin(t) * x + Math.cos(t) * y + p.y]);
  };
  // One view for every frame: the part wherever it goes, and both jaws.
  const all = frames.flatMap((f) => place(f.part_pose));
  const pad = part.diameter * 0.05, L = gripper.jaw_length, T = gripper.jaw_thickness;
  const x0 = Math.min(-opening / 2 - T, ...all.map((q) => q[0])) - pad, x1 = Math.max(opening / 2 + T, ...all.map((q) => q[0])) + pad;
  const y0 = Math.min(-L / 2, ...all.map((q) => q[1])) - pad, y1 = Math.max(L / 2, ...all.map((q) => q[1])) + pad;
  svg.setAttribute("viewBox", `${x0} ${-y1} ${x1 - x0} ${y1 - y0}`);
  const width = part.diameter / 250;
  const draw = (frame, last) => {
    svg.textContent = "";
    const g = element("g", { transform: "scale(1,-1)" }, svg);
    const points = place(frame.part_pose);
    element("path", { d: "M" + points.map((q) => q.join(",")).join("L") + "Z", class: "part", "stroke-width": width }, g);
    element("rect", { x: frame.jaw1_x - T, y: -L / 2, width: T, height: L, class: "jaw", "stroke-width": width }, g);
    element("rect", { x: frame.jaw2_x, y: -L / 2, width: T, height: L, class: "jaw", "stroke-width": width }, g);
    if (last) {
      const a = Math.atan(friction), r = part.diameter * 0.12;
      for (const contact of run.contacts) {
        const [px, py] = contact.point, [nx, ny] = contact.normal;
        for (const s of [-1, 1]) {
          const ex = Math.cos(s * a) * nx - Math.sin(s * a) * ny, ey = Math.sin(s * a) * nx + Math.cos(s * a) * ny;
          element("line", { x1: px, y1: py, x2: px + r * ex, y2: py + r * ey, class: "cone", "stroke-width": width * 1.5 }, g);
        }
        element("circle", { cx: px, cy: py, r: width * 3, fill: "#e4572e" }, g);
      }
    }
    $("#replay-caption").textContent = `${run.label}: ${frame.phase}${last ? ` → ${run.outcome}` : ""}` +
      (last && run.contacts.length ? ` (${run.contacts.length} contacts, friction cones drawn)` : "");
  };
  clearInterval(app.animation);
  let i = 0;
  draw(frames[0], frames.length === 1);
  app.animation = setInterval(() => {
    i++;
    draw(frames[i], i === frames.length - 1);
    if (i === frames.length - 1) clearInterval(app.animation);
  }, 60);
}

function reevaluate() {
  if (!app.selected) return;
  clearErrors("grasp");
  const { center, angle_deg, opening } = app.selected;
  $("#quality").textContent = "…";
  start("evaluate", { grasp: { center, angle_deg, opening }, replace: true });
}

function showGrasp() {
  const g = app.selected;
  const info = $("#grasp-info");
  if (!g) {
    info.textContent = "none: click a candidate on the map";
    $("#quality").textContent = "—";
    $("#interval").textContent = "";
    $("#outcomes").textContent = "";
    $("#strip").textContent = "";
    $("#replay").textContent = "";
    $("#replay-caption").textContent = "";
    return;
  }
  const units = app.state.units;
  const f = (v) => String(+v.toFixed(3));
  info.textContent = `${g.id}: center (${g.center.map(f).join(", ")}) ${units}, angle ${f(g.angle_deg)} deg, opening ${f(g.opening)} ${units}`;
}

function showQuality(q, state) {
  const quality = $("#quality");
  quality.textContent = q.quality.toFixed(4);
  quality.dataset.quality = q.quality;
  quality.dataset.samples = q.samples;
  quality.dataset.final = state === "done" ? "yes" : "no";
  quality.dataset.grasp = JSON.stringify(q.grasp);
  $("#interval").textContent = `95% [${q.ci_low.toFixed(4)}, ${q.ci_high.toFixed(4)}] over ${q.samples} samples (seed ${q.seed})`;
  $("#outcomes").textContent = Object.entries(q.outcomes).filter(([, n]) => n > 0).map(([name, n]) => `${name} ${n}`).join(", ");
}

function showPlan(p) {
  const box = $("#plan-result");
  box.textContent = "";
  const b = p.best, g = p.best.grasp;
  const units = app.state.units;
  const head = document.createElement("p");
  head.id = "plan-best";
  head.dataset.quality = b.quality;
  head.textContent = `best ${b.id}: quality ${b.quality.toFixed(4)} [${b.ci_low.toFixed(4)}, ${b.ci_high.toFixed(4)}]` +
    ` on ${b.samples} fresh samples${b.refined ? " (refined)" : ""}; center (${g.center.map((v) => v.toFixed(3)).join(", ")}) ${units},` +
    ` angle ${g.angle_deg.toFixed(3)} deg, opening ${g.opening.toFixed(3)} ${units}`;
  box.appendChild(head);
  if (b.robot) {
    const table = document.createElement("table");
    table.id = "robot-terms";
    const caption = table.createCaption();
    caption.textContent = "in robot terms (docs/plan.md, \"Executing the plan\")";
    const number = (x) => (typeof x === "number" ? String(+x.toFixed(4)) : String(x));
    // A distribution {mean, q05, median, q95} as "median (q05 to q95)", one row.
    const flatten = (object, prefix) => {
      for (const [k, v] of Object.entries(object)) {
        const distribution = v && typeof v === "object" && "median" in v;
        if (v && typeof v === "object" && !Array.isArray(v) && !distribution) {
          flatten(v, `${prefix}${k}.`);
          continue;
        }
        const row = table.insertRow();
        row.insertCell().textContent = prefix + k;
        row.insertCell().textContent = distribution ? `${number(v.median)} (${number(v.q05)} to ${number(v.q95)})`
          : Array.isArray(v) ? v.map(number).join(", ") : number(v);
      }
    };
    flatten(b.robot, "");
    box.appendChild(table);
  }
  $("#download-plan").classList.remove("disabled");
  $("#download-report").classList.remove("disabled");
}

// ---- The sensing study ----

// A row of the sensors table: a sensor's keys as the sensors file names them (docs/tradeoff.md).
const sensorKeys = ["name", "position_std", "orientation_std_deg", "along_axis_std", "sensing_time_s"];
function addSensor(values) {
  const body = $("#sensors tbody");
  const row = body.insertRow();
  for (const key of sensorKeys) {
    const cell = row.insertCell();
    const input = document.createElement("input");
    input.dataset.key = key;
    if (key !== "name") {
      input.type = "number";
      input.step = "any";
      input.min = "0";
    }
    input.value = values[key] ?? "";
    cell.appendChild(input);
    const error = document.createElement("div");
    error.className = "error";
    cell.appendChild(error);
  }
  const remove = document.createElement("button");
  remove.textContent = "×";
  remove.title = "remove this sensor";
  remove.addEventListener("click", () => {
    row.remove();
    numberSensors();
  });
  row.insertCell().appendChild(remove);
  numberSensors();
}
// Each field's error place by the key the sensors file's messages name: sensors[i].position_std.
function numberSensors() {
  $$("#sensors tbody tr").forEach((row, i) => row.querySelectorAll("input").forEach((input) => {
    input.parentElement.querySelector(".error").dataset.errorFor = `sensors[${i}].${input.dataset.key}`;
  }));
}
// A typed value as the request gives it: a number if it reads as one, else the text (which the
// server refuses with the sensors file's message).
function typed(text) {
  const t = text.trim();
  return t !== "" && Number.isFinite(Number(t)) ? Number(t) : t;
}
async function startTradeoff() {
  clearErrors();
  const sensors = $$("#sensors tbody tr").map((row) =>
    Object.fromEntries([...row.querySelectorAll("input")].map((input) => [input.dataset.key, typed(input.value)])));
  const body = { sensors };
  for (const input of $$(".study-options input")) body[input.name] = typed(input.value);
  $("#tradeoff-recommendation").textContent = "";
  await start("tradeoff", body);
}
function showStudy(status) {
  $("#tradeoff-recommendation").textContent = status.recommendation;
  const frontier = $("#tradeoff-frontier");
  frontier.src = `/api/download/tradeoff_frontier.svg?session=${app.session}&t=${Date.now()}`;
  frontier.hidden = false;
  $("#download-tradeoff-json").classList.remove("disabled");
  $("#download-tradeoff-html").classList.remove("disabled");
}

// ---- Start ----

async function main() {
  const response = await fetch("/api/session", { method: "POST", body: "{}", headers: { "Content-Type": "application/json" } });
  const state = await response.json();
  if (!response.ok) {
    showError(state.field || "session", state.error);
    return;
  }
  app.session = state.session;
  const bundled = $("#bundled");
  for (const name of state.bundled) bundled.add(new Option(name, name));
  adopt(state);
  $("#file-input").addEventListener("change", (e) => e.target.files[0] && openUpload(e.target.files[0]));
  bundled.addEventListener("change", () => bundled.value && openBundled(bundled.value));
  $("#rank-button").addEventListener("click", startRank);
  $("#plan-button").addEventListener("click", () => start("plan"));
  $("#tradeoff-button").addEventListener("click", startTradeoff);
  $("#add-sensor").addEventListener("click", () => addSensor({}));
  // Two sensors to start from: a camera, and a slower, more accurate probe (lengths as the part's).
  const d = state.part.diameter;
  const round = (v) => +v.toPrecision(2);
  addSensor({ name: "camera", position_std: round(d / 15), orientation_std_deg: 5, along_axis_std: round(d / 15), sensing_time_s: 0.1 });
  addSensor({ name: "probe", position_std: round(d / 60), orientation_std_deg: 1, along_axis_std: round(d / 60), sensing_time_s: 2 });
  for (const tab of $$(".tab"))
    tab.addEventListener("click", () => {
      $$(".tab").forEach((t) => t.classList.toggle("active", t === tab));
      $$(".tab-page").forEach((page) => (page.hidden = page.id !== tab.dataset.tab));
    });
  for (const button of $$(".cancel")) button.addEventListener("click", () => call("POST", "/api/cancel", {}));
  for (const slider of [$("#slider-position"), $("#slider-orientation")]) {
    slider.addEventListener("input", () => (slider.parentElement.querySelector("output").textContent = slider.value));
    slider.addEventListener("change", async () => {
      if (await set(slider.dataset.key, slider.value)) {
        reevaluate();
        if (app.selected) showRuns();
      }
    });
  }
  document.body.dataset.ready = "yes";
  await startRank();
}

main();
