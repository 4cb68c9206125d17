// wsort tune-hsv --serve: the page. Plain JavaScript, no library, nothing loaded from outside.
// The page holds the configuration; the server analyses it on the newest frame and writes only its --out file.
"use strict";

const FIELDS = [["hmin_deg", "H min", 360, 0.5], ["hmax_deg", "H max", 360, 0.5], ["smin", "S min", 255, 1],
                ["smax", "S max", 255, 1], ["vmin", "V min", 255, 1], ["vmax", "V max", 255, 1]];
const HANDLE_PX = 10;      // grab distance of a ROI corner [image px]
const MIN_ROI_PX = 8;      // smallest ROI side [image px]
const CLICK_SLOP_PX = 3;   // a press that moves less than this is a click [image px]
const LIVE_POLL_MS = 400;  // analysis rate of a live source [ms]

const $ = (sel, root = document) => root.querySelector(sel);
const el = (tag, cls, text) => { const e = document.createElement(tag); if (cls) e.className = cls;
                                 if (text !== undefined) e.textContent = text; return e; };

const state = { config: null, live: false, width: 0, height: 0, seq: -1, frame: null, overlay: null,
                analysis: null, pixel: null, hidden: new Set(), analyses: 0 };
const canvas = $("#view");
const ctx = canvas.getContext("2d");

async function api(method, url, body) {
  const opts = { method, headers: {} };
  if (body !== undefined) { opts.headers["Content-Type"] = "application/json"; opts.body = JSON.stringify(body); }
  const r = await fetch(url, opts);
  let data = null;
  try { data = await r.json(); } catch (e) { data = { error: `HTTP ${r.status}` }; }
  if (!r.ok) throw new Error(data.error || `HTTP ${r.status}`);
  return data;
}

function status(text, kind) { const s = $("#status"); s.textContent = text; s.className = kind || ""; }
function setWarnings(list) {
  const ul = $("#warnings"); ul.replaceChildren(...list.map((w) => el("li", "", w)));
}

function hueRgb(deg, s = 0.85, v = 1.0) {  // HSV -> CSS rgb(), hue in degrees
  const h = ((deg % 360) + 360) % 360 / 60, c = v * s, x = c * (1 - Math.abs((h % 2) - 1)), m = v - c;
  const [r, g, b] = h < 1 ? [c, x, 0] : h < 2 ? [x, c, 0] : h < 3 ? [0, c, x] : h < 4 ? [0, x, c] : h < 5 ? [x, 0, c] : [c, 0, x];
  return `rgb(${Math.round((r + m) * 255)}, ${Math.round((g + m) * 255)}, ${Math.round((b + m) * 255)})`;
}
const wraps = (c) => c.hmin_deg > c.hmax_deg;
const midHue = (c) => (c.hmin_deg + ((wraps(c) ? c.hmax_deg + 360 : c.hmax_deg) - c.hmin_deg) / 2) % 360;

// ---------------------------------------------------------------------------------------------- colour cards

function drawHueBar(cv, c) {
  const g = cv.getContext("2d"), w = cv.width, h = cv.height;
  for (let x = 0; x < w; x++) {
    const deg = (x + 0.5) * 360 / w;
    const inside = wraps(c) ? (deg >= c.hmin_deg || deg <= c.hmax_deg) : (deg >= c.hmin_deg && deg <= c.hmax_deg);
    g.fillStyle = hueRgb(deg, inside ? 0.9 : 0.25, inside ? 1.0 : 0.35);
    g.fillRect(x, 0, 1, h);
  }
}

function buildCards() {
  const box = $("#colors");
  box.replaceChildren();
  $("#no-colors").hidden = state.config.colors.length > 0;
  state.config.colors.forEach((c) => {
    const card = el("div", "color"); card.id = `color-${c.name}`; card.dataset.name = c.name;
    const head = el("div", "head");
    const sw = el("span", "swatch"); sw.style.background = hueRgb(midHue(c));
    const show = el("input", "show"); show.type = "checkbox"; show.checked = !state.hidden.has(c.name);
    show.title = "show this colour's mask";
    show.addEventListener("change", () => { if (show.checked) state.hidden.delete(c.name); else state.hidden.add(c.name); analyze(); });
    const counts = el("span", "counts");
    counts.append(el("span", "pixels", "–"), " px · ", el("span", "cubes", "–"), " cubes");
    const remove = el("button", "remove", "remove"); remove.type = "button";
    remove.addEventListener("click", () => { state.config.colors = state.config.colors.filter((o) => o !== c); buildCards(); analyze(); });
    head.append(sw, el("b", "", c.name), show, counts, remove);
    const bar = el("canvas", "huebar"); bar.width = 360; bar.height = 12;
    card.append(head, bar);
    const note = el("div", "wrapnote");
    FIELDS.forEach(([key, label, max, step]) => {
      const row = el("label", "slider"); const input = el("input", key); const out = el("output", "", String(c[key]));
      input.type = "range"; input.min = "0"; input.max = String(max); input.step = String(step); input.value = String(c[key]);
      input.setAttribute("aria-label", `${c.name} ${label}`);
      input.addEventListener("input", () => {
        c[key] = Number(input.value); out.textContent = input.value;
        drawHueBar(bar, c); sw.style.background = hueRgb(midHue(c));
        note.textContent = wraps(c) ? "hue wraps through 0°" : ""; analyze();
      });
      row.append(el("span", "", label), input, out); card.append(row);
    });
    note.textContent = wraps(c) ? "hue wraps through 0°" : "";
    card.append(note);
    drawHueBar(bar, c);
    box.append(card);
  });
}

function showCounts() {
  const a = state.analysis; if (!a) return;
  a.counts.forEach((n) => {
    const card = document.getElementById(`color-${n.name}`); if (!card) return;
    $(".pixels", card).textContent = String(n.pixels); $(".cubes", card).textContent = String(n.cubes);
  });
  $("#problem").textContent = a.problem || "";
  const rows = a.blobs.map((b, i) => {
    const tr = el("tr"); const [x, y, w, h] = b.bbox;
    tr.append(el("td", "", String(i + 1)), el("td", "", b.color), el("td", "", `${Math.round(x + w / 2)}, ${Math.round(y + h / 2)}`),
              el("td", "", String(b.area_px)), el("td", "", String(b.cubes)),
              el("td", b.reason ? "reason" : "ok", b.reason || "detected"));
    return tr;
  });
  $("#blobs tbody").replaceChildren(...rows);
  const rejected = a.blobs.filter((b) => b.reason).length;
  $("#blob-summary").textContent = `${a.detections.length} cube(s) detected, ${rejected} blob(s) rejected`;
}

// ---------------------------------------------------------------------------------------------- drawing

function draw() {
  if (!state.frame) return;
  ctx.drawImage(state.frame, 0, 0);
  if (state.overlay) ctx.drawImage(state.overlay, 0, 0);
  const [x, y, w, h] = state.config.roi;
  ctx.fillStyle = "rgba(0, 0, 0, 0.6)";  // dim what the detector does not look at
  ctx.fillRect(0, 0, canvas.width, y); ctx.fillRect(0, y + h, canvas.width, canvas.height - y - h);
  ctx.fillRect(0, y, x, h); ctx.fillRect(x + w, y, canvas.width - x - w, h);
  ctx.strokeStyle = "#39c5d6"; ctx.lineWidth = 1.5; ctx.strokeRect(x + 0.5, y + 0.5, w - 1, h - 1);
  ctx.fillStyle = "#39c5d6";
  for (const [cx, cy] of corners()) ctx.fillRect(cx - 4, cy - 4, 8, 8);
  const a = state.analysis;
  if (a) {
    ctx.font = "11px system-ui, sans-serif"; ctx.textBaseline = "bottom";
    a.blobs.forEach((b, i) => {
      if (!b.reason || b.outline.length < 2) return;
      ctx.setLineDash([4, 3]); ctx.strokeStyle = "#ff6b6b"; ctx.lineWidth = 1.5; ctx.beginPath();
      b.outline.forEach(([u, v], k) => (k ? ctx.lineTo(u + 0.5, v + 0.5) : ctx.moveTo(u + 0.5, v + 0.5)));
      ctx.closePath(); ctx.stroke(); ctx.setLineDash([]);
      label(`#${i + 1} ${b.color}: rejected`, b.bbox[0], b.bbox[1] - 2, "#ff9a9a");
    });
    a.detections.forEach((d) => {
      const side = Math.sqrt(d.area_px), t = -d.yaw_deg * Math.PI / 180;  // image edge angle (table y = -image u)
      ctx.save(); ctx.translate(d.u, d.v); ctx.rotate(t);
      ctx.strokeStyle = "#ffffff"; ctx.lineWidth = 1.5; ctx.strokeRect(-side / 2, -side / 2, side, side);
      ctx.beginPath(); ctx.moveTo(-5, 0); ctx.lineTo(5, 0); ctx.moveTo(0, -5); ctx.lineTo(0, 5); ctx.strokeStyle = "#000"; ctx.stroke();
      ctx.restore();
      label(`${d.color} ${d.yaw_deg.toFixed(0)}°`, d.u - side / 2, d.v - side / 2 - 2, "#ffffff");
    });
  }
  if (state.pixel) {
    const { x: px, y: py } = state.pixel;
    ctx.strokeStyle = "#ffff00"; ctx.lineWidth = 1; ctx.strokeRect(px - 3.5, py - 3.5, 8, 8);
  }
}

function label(text, x, y, color) {
  const w = ctx.measureText(text).width;
  x = clamp(x, 2, canvas.width - w - 2); y = clamp(y, 14, canvas.height - 1);
  ctx.fillStyle = "rgba(20, 20, 20, 0.8)"; ctx.fillRect(x - 2, y - 13, w + 4, 14);
  ctx.fillStyle = color; ctx.fillText(text, x, y);
}

function loadImage(url) {
  return new Promise((resolve, reject) => { const im = new Image(); im.onload = () => resolve(im);
                                            im.onerror = () => reject(new Error("image decoding failed")); im.src = url; });
}

// ---------------------------------------------------------------------------------------------- analysis

let inflight = false, again = false;
async function analyze() {
  if (!state.config) return;
  if (inflight) { again = true; return; }
  inflight = true; again = false;
  try {
    const shown = state.config.colors.map((c) => c.name).filter((n) => !state.hidden.has(n));
    const a = await api("POST", "/api/analyze", { config: state.config, have_seq: state.seq, shown });
    if (a.frame) { state.frame = await loadImage(a.frame); state.seq = a.seq; }
    state.overlay = await loadImage(a.overlay);
    state.analysis = a;
    showCounts(); showPixel(); draw();
    state.analyses += 1; document.body.dataset.analyses = String(state.analyses);
  } catch (e) {
    status(e.message, "error");
  } finally {
    inflight = false;
    if (again) analyze();
  }
}

// ---------------------------------------------------------------------------------------------- ROI and pixels

function corners() {
  const [x, y, w, h] = state.config.roi;
  return [[x, y], [x + w, y], [x, y + h], [x + w, y + h]];
}
function imagePoint(ev) {
  const r = canvas.getBoundingClientRect();
  return [(ev.clientX - r.left) * canvas.width / r.width, (ev.clientY - r.top) * canvas.height / r.height];
}
const clamp = (v, lo, hi) => Math.max(lo, Math.min(hi, v));

let drag = null;
canvas.addEventListener("mousedown", (ev) => {
  if (!state.config) return;
  const [px, py] = imagePoint(ev);
  const k = corners().findIndex(([cx, cy]) => Math.abs(cx - px) <= HANDLE_PX && Math.abs(cy - py) <= HANDLE_PX);
  const [x, y, w, h] = state.config.roi;
  const inside = px >= x && px < x + w && py >= y && py < y + h;
  drag = { mode: k >= 0 ? "resize" : inside ? "move" : "none", corner: k, start: [px, py], roi: [x, y, w, h], moved: false };
  ev.preventDefault();
});
window.addEventListener("mousemove", (ev) => {
  if (!drag) {
    if (!state.config) return;
    const [px, py] = imagePoint(ev);
    const onCorner = corners().some(([cx, cy]) => Math.abs(cx - px) <= HANDLE_PX && Math.abs(cy - py) <= HANDLE_PX);
    canvas.className = onCorner ? "resize" : "";
    return;
  }
  const [px, py] = imagePoint(ev);
  const dx = px - drag.start[0], dy = py - drag.start[1];
  if (!drag.moved && Math.hypot(dx, dy) < CLICK_SLOP_PX) return;
  drag.moved = true;
  let [x, y, w, h] = drag.roi;
  if (drag.mode === "move") {
    x = clamp(Math.round(x + dx), 0, state.width - w); y = clamp(Math.round(y + dy), 0, state.height - h);
  } else if (drag.mode === "resize") {
    let x0 = x, y0 = y, x1 = x + w, y1 = y + h;
    if (drag.corner % 2 === 0) x0 = clamp(Math.round(x0 + dx), 0, x1 - MIN_ROI_PX); else x1 = clamp(Math.round(x1 + dx), x0 + MIN_ROI_PX, state.width);
    if (drag.corner < 2) y0 = clamp(Math.round(y0 + dy), 0, y1 - MIN_ROI_PX); else y1 = clamp(Math.round(y1 + dy), y0 + MIN_ROI_PX, state.height);
    [x, y, w, h] = [x0, y0, x1 - x0, y1 - y0];
  } else return;
  state.config.roi = [x, y, w, h];
  draw(); analyze();
});
window.addEventListener("mouseup", (ev) => {
  if (!drag) return;
  const d = drag; drag = null;
  if (d.moved) return;
  const [px, py] = imagePoint(ev);
  readPixel(clamp(Math.floor(px), 0, state.width - 1), clamp(Math.floor(py), 0, state.height - 1));
});

async function readPixel(x, y) {
  try {
    const p = await api("GET", `/api/pixel?x=${x}&y=${y}`);
    state.pixel = p;
    showPixel();
    $("#sample").disabled = false;
    draw();
  } catch (e) { status(e.message, "error"); }
}
function showPixel() {  // the chosen pixel, and which colours' boxes hold it now
  const p = state.pixel; if (!p) return;
  const holders = state.config.colors.filter((c) => inRange(c, p)).map((c) => c.name);
  const chip = el("span", "chip"); chip.style.background = `rgb(${p.rgb.join(",")})`;
  $("#pixel-readout").replaceChildren(chip, `(${p.x}, ${p.y})  RGB ${p.rgb.join(", ")}  ·  H ${p.hue_deg.toFixed(1)}°  ` +
                                      `S ${p.s}  V ${p.v}  ·  ` + (holders.length ? `in ${holders.join(", ")}` : "in no colour"));
}
function inRange(c, p) {
  const h = p.hue_deg, hueIn = wraps(c) ? (h >= c.hmin_deg || h <= c.hmax_deg) : (h >= c.hmin_deg && h <= c.hmax_deg);
  return hueIn && p.s >= c.smin && p.s <= c.smax && p.v >= c.vmin && p.v <= c.vmax;
}

// ---------------------------------------------------------------------------------------------- actions

$("#sample").addEventListener("click", async () => {
  if (!state.pixel) return;
  const name = $("#new-name").value.trim();
  try {
    const r = await api("POST", "/api/sample", { config: state.config, x: state.pixel.x, y: state.pixel.y,
                                                 name: name === "" ? null : name });
    const c = { name: r.name, ...r.range };
    const i = state.config.colors.findIndex((o) => o.name === r.name);
    if (i >= 0) state.config.colors[i] = c; else state.config.colors.push(c);
    setWarnings(r.warnings);
    status(`${r.replaces ? "re-tuned" : "new colour"} ${r.name}: H ${r.range.hmin_deg}–${r.range.hmax_deg}°, ` +
           `S ${r.range.smin}–${r.range.smax}, V ${r.range.vmin}–${r.range.vmax}`, "ok");
    $("#new-name").value = "";
    buildCards(); analyze();
  } catch (e) { status(e.message, "error"); }
});

$("#auto").addEventListener("click", async () => {
  status("auto-tuning…");
  try {
    const r = await api("POST", "/api/auto", { config: state.config, margin_deg: Number($("#margin").value) });
    if (!r.ok) { status(r.error, "error"); return; }
    state.config = r.config;
    setWarnings(r.warnings);
    status(`auto-tuned: ${r.colors.map((c) => `${c.name} (${c.pixels} px)`).join(", ")}; cube top face ` +
           `${Math.round(r.cube_area_px)} px` + (r.warnings.length ? `; ${r.warnings.length} warning(s)` : "; no warnings"), "ok");
    buildCards(); analyze();
  } catch (e) { status(e.message, "error"); }
});

$("#save").addEventListener("click", async () => {
  try {
    const r = await api("POST", "/api/save", { config: state.config });
    if (r.ok) status(`wrote ${r.path} (${r.colors.join(", ")})`, "ok"); else status(r.error, "error");
  } catch (e) { status(e.message, "error"); }
});

async function start() {
  try {
    const s = await api("GET", "/api/state");
    Object.assign(state, { config: s.config, live: s.live, width: s.width, height: s.height });
    canvas.width = s.width; canvas.height = s.height;
    $("#source").textContent = `${s.source}${s.live ? " (live)" : ""}`;
    $("#out").textContent = s.out; $("#save").title = `write ${s.out}`;
    $("#margin").value = String(s.margin_deg);
    buildCards();
    await analyze();
    document.body.dataset.ready = "1";
    if (s.live) setInterval(() => { if (!inflight) analyze(); }, LIVE_POLL_MS);
  } catch (e) { status(e.message, "error"); }
}
start();
