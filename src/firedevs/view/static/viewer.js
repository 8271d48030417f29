// firedevs report viewer: plain canvas code, no library. Every text from the data goes through
// textContent (never innerHTML), so names and paths from scenarios show as text.
"use strict";
const DATA = JSON.parse(document.getElementById("report-data").textContent);
const UNBURNED = 65535, NONFLAMMABLE = 65534;
const $ = (id) => document.getElementById(id);
function el(tag, text, attrs) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = String(text);
  for (const [k, v] of Object.entries(attrs || {})) node.setAttribute(k, v);
  return node;
}
async function unpack(b64, Type) {
  const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Type(await new Response(stream).arrayBuffer());
}
function loadImage(url) {
  return new Promise((resolve, reject) => { const img = new Image(); img.onload = () => resolve(img); img.onerror = reject; img.src = url; });
}
function rgb(hex) { return [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16)); }
function fmt(value, digits) { return typeof value === "number" ? (Number.isInteger(value) ? String(value) : value.toFixed(digits)) : String(value); }
const G = DATA.grid;
const COLOURS = DATA.colours ? Object.fromEntries(Object.entries(DATA.colours).map(([k, v]) => [k, rgb(v)])) : {};

// One map: the landscape (or plain colours) under the fire at time t, from the arrival codes.
class FireMap {
  constructor(parent, label, codes, background) {
    this.codes = codes; this.background = background;
    const panel = el("div", null, { class: "panel" });
    if (label) panel.appendChild(el("h3", label));
    const w = G.page_cols * G.scale, h = G.page_rows * G.scale;
    this.canvas = el("canvas", null, { width: w, height: h, class: "map" });
    this.overlay = el("canvas", null, { width: w, height: h, class: "overlay" });
    const holder = el("div", null, { style: "position:relative" });
    holder.append(this.canvas, this.overlay); panel.appendChild(holder); parent.appendChild(panel);
    this.cells = el("canvas", null, { width: G.page_cols, height: G.page_rows });
    this.image = this.cells.getContext("2d").createImageData(G.page_cols, G.page_rows);
    this.canvas.addEventListener("mousemove", (event) => readout(event, this));
  }
  draw(m, plain, overlays) {
    const { codes } = this, n = G.page_cols, rows = G.page_rows, px = this.image.data;
    const front = COLOURS.front, burned = COLOURS.burned, green = COLOURS.unburned, grey = COLOURS.nonflammable;
    for (let r = 0; r < rows; r++) {
      for (let c = 0; c < n; c++) {
        const i = r * n + c, code = codes[i];
        let colour = null;
        if (code <= m) {
          // A burned cell with an unburned flammable neighbour (of 8) is still burning: the front.
          colour = burned;
          for (let dr = -1; dr <= 1 && colour === burned; dr++) {
            const rr = r + dr; if (rr < 0 || rr >= rows) continue;
            for (let dc = -1; dc <= 1; dc++) {
              const cc = c + dc; if (cc < 0 || cc >= n) continue;
              const other = codes[rr * n + cc];
              if (other !== NONFLAMMABLE && other > m) { colour = front; break; }
            }
          }
        } else if (plain) colour = code === NONFLAMMABLE ? grey : green;
        const o = 4 * i;
        if (colour) { px[o] = colour[0]; px[o + 1] = colour[1]; px[o + 2] = colour[2]; px[o + 3] = 255; } else px[o + 3] = 0;
      }
    }
    this.cells.getContext("2d").putImageData(this.image, 0, 0);
    const ctx = this.canvas.getContext("2d");
    ctx.imageSmoothingEnabled = false;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    if (!plain && this.background) ctx.drawImage(this.background, 0, 0, this.canvas.width, this.canvas.height);
    ctx.drawImage(this.cells, 0, 0, this.canvas.width, this.canvas.height);
    drawOverlay(this.overlay, overlays, m);
  }
}

function niceLength(span) {
  const target = span / 5, power = 10 ** Math.floor(Math.log10(target));
  return Math.max(...[1, 2, 5].map((s) => s * power).filter((v) => v <= target));
}
function drawOverlay(canvas, show, m) {
  const ctx = canvas.getContext("2d"), w = canvas.width, h = canvas.height, s = G.scale;
  ctx.clearRect(0, 0, w, h);
  if (!show) return;
  const perimeters = DATA.perimeters || [];
  perimeters.forEach((p, k) => {
    ctx.strokeStyle = `hsl(${(40 * k) % 360},90%,45%)`; ctx.lineWidth = 1.5;
    ctx.globalAlpha = p.time_s <= m * DATA.arrival.quantum_s ? 1 : 0.35;
    for (const ring of p.rings) {
      ctx.beginPath(); ring.forEach(([x, y], j) => (j ? ctx.lineTo(x * s, y * s) : ctx.moveTo(x * s, y * s))); ctx.stroke();
    }
  });
  ctx.globalAlpha = 1;
  // Scale bar: a round length near a fifth of the width, bottom left; north arrow top right (grid north).
  const metresPerPixel = (G.cell_size_m * G.block) / s, widthM = w * metresPerPixel, length = niceLength(widthM);
  const barPx = length / metresPerPixel;
  ctx.fillStyle = "rgba(255,255,255,0.85)"; ctx.fillRect(6, h - 34, barPx + 20, 28);
  ctx.fillStyle = "#000"; ctx.fillRect(16, h - 14, barPx, 3);
  ctx.font = "12px sans-serif"; ctx.fillText(length >= 1000 ? `${length / 1000} km` : `${length} m`, 16, h - 19);
  ctx.beginPath(); ctx.moveTo(w - 22, 8); ctx.lineTo(w - 30, 30); ctx.lineTo(w - 14, 30); ctx.closePath();
  ctx.fillStyle = "#000"; ctx.fill(); ctx.strokeStyle = "#fff"; ctx.stroke();
  ctx.font = "bold 13px sans-serif"; ctx.fillStyle = "#000"; ctx.fillText("N", w - 27, 44);
}

function readout(event, map) {
  const rect = map.canvas.getBoundingClientRect();
  const px = ((event.clientX - rect.left) * map.canvas.width) / rect.width / G.scale;
  const py = ((event.clientY - rect.top) * map.canvas.height) / rect.height / G.scale;
  const [a, , c, , e, f] = G.transform;
  const x = c + a * px * G.block, y = f + e * py * G.block;
  const row = Math.floor(py * G.block), col = Math.floor(px * G.block);
  const code = map.codes[Math.floor(py) * G.page_cols + Math.floor(px)];
  let what;
  if (map.probability) what = `burn probability ${map.probability[Math.floor(py) * G.page_cols + Math.floor(px)].toFixed(3)}`;
  else if (code === NONFLAMMABLE) what = "nonflammable";
  else if (code === UNBURNED) what = "never burned";
  else what = `arrival ${(code * DATA.arrival.quantum_s).toFixed(2)} s (to the next ${DATA.arrival.quantum_s} s)`;
  const where = G.block > 1 ? ` (block of ${G.block} x ${G.block} cells)` : "";
  $("readout").textContent = `x ${x.toFixed(1)}, y ${y.toFixed(1)}; row ${row}, col ${col}${where}: ${what}`;
}

function summaryTable(rows) {
  const table = $("summary");
  for (const [key, value] of rows) { const tr = el("tr"); tr.append(el("th", key), el("td", fmt(value, 4))); table.appendChild(tr); }
}

// Burned cells at code m: the histogram of the full grid's codes, cumulated (exact for every cell).
function cumulative(histCodes, histCounts) {
  const total = new Float64Array(histCodes.length);
  let sum = 0; for (let k = 0; k < histCodes.length; k++) { sum += histCounts[k]; total[k] = sum; }
  return (m) => { let lo = 0, hi = histCodes.length; while (lo < hi) { const mid = (lo + hi) >> 1; if (histCodes[mid] <= m) lo = mid + 1; else hi = mid; } return lo ? total[lo - 1] : 0; };
}

function drawCurve(burnedAt, m) {
  const canvas = $("curve"), ctx = canvas.getContext("2d"), W = canvas.width, H = canvas.height, L = 50, B = 30;
  const q = DATA.arrival.quantum_s, end = Math.max(DATA.end_time_s, ...(DATA.report_times_s || [0]), q);
  const haPerCell = (G.cell_size_m ** 2) / 10000;
  const paper = DATA.paper_points || [];
  const top = Math.max(burnedAt(Math.ceil(end / q)) * haPerCell, ...paper.map((p) => p[1]), 1e-9) * 1.05;
  const X = (t) => L + ((W - L - 10) * t) / end, Y = (ha) => H - B - ((H - B - 10) * ha) / top;
  ctx.clearRect(0, 0, W, H); ctx.strokeStyle = "#000"; ctx.strokeRect(L, 10, W - L - 10, H - B - 10);
  ctx.fillStyle = "#000"; ctx.font = "11px sans-serif";
  ctx.fillText("0", L - 4, H - B + 14); ctx.fillText(`${fmt(end, 0)} s`, W - 50, H - B + 14);
  ctx.fillText(`${top.toPrecision(3)} ha`, 2, 18); ctx.fillText("time (s)", W / 2, H - 4);
  ctx.beginPath(); ctx.strokeStyle = "#c00";
  const steps = 600;
  for (let k = 0; k <= steps; k++) { const t = (end * k) / steps, y = Y(burnedAt(Math.floor(t / q)) * haPerCell); k ? ctx.lineTo(X(t), y) : ctx.moveTo(X(t), y); }
  ctx.stroke();
  ctx.strokeStyle = "#000";
  for (const [t, ha] of paper) { ctx.strokeRect(X(t) - 4, Y(ha) - 4, 8, 8); }
  if (paper.length) ctx.fillText("squares: the paper's figures (its 260 x 260 run, section 5.2)", L + 8, 24);
  ctx.strokeStyle = "#06c"; ctx.beginPath(); ctx.moveTo(X(m * q), 10); ctx.lineTo(X(m * q), H - B); ctx.stroke();
}

function setupTime(q, end, redraw) {
  const slider = $("time"), last = Math.ceil(end / q);
  slider.min = "0"; slider.max = String(last * q); slider.step = String(q); slider.value = String(last * q);
  const update = () => { const m = Math.round(Number(slider.value) / q); $("time-text").textContent = fmt(m * q, 4); redraw(m); };
  slider.addEventListener("input", update); slider.addEventListener("change", update);
  $("background").addEventListener("change", update); $("overlays").addEventListener("change", update);
  let playing = null;
  $("play").addEventListener("click", () => {
    if (playing) { cancelAnimationFrame(playing); playing = null; $("play").textContent = "play"; return; }
    if (Number(slider.value) >= last * q) slider.value = "0";
    $("play").textContent = "pause";
    const perFrame = Math.max(1, Math.ceil(last / 300)); // about 5 s from start to end at 60 frames/s
    const step = () => {
      const m = Math.min(last, Math.round(Number(slider.value) / q) + perFrame);
      slider.value = String(m * q); update();
      if (m < last) playing = requestAnimationFrame(step); else { playing = null; $("play").textContent = "play"; }
    };
    playing = requestAnimationFrame(step);
  });
  update();
}

async function runPage() {
  const background = DATA.background ? await loadImage(DATA.background) : null;
  const codes = await unpack(DATA.arrival.codes, Uint16Array);
  const burnedAt = cumulative(await unpack(DATA.arrival.histogram_codes, Uint16Array), await unpack(DATA.arrival.histogram_counts, Uint32Array));
  const map = new FireMap($("maps"), null, codes, background);
  const legend = $("legend");
  legend.appendChild(el("span", `underneath: ${DATA.background_kind}`));
  const entries = [...(DATA.legend || []).map((e) => [e.label, e.colour]), ["burning front", DATA.colours.front], ["burned", DATA.colours.burned], ["unburned (plain)", DATA.colours.unburned]];
  for (const [label, colour] of entries) { legend.append(el("span", null, { class: "swatch", style: `background:${colour}` }), el("span", label)); }
  (DATA.perimeters || []).forEach((p, k) => { legend.append(el("span", null, { class: "swatch", style: `background:hsl(${(40 * k) % 360},90%,45%)` }), el("span", `perimeter ${fmt(p.time_s, 1)} s${p.final ? " (end)" : ""}: ${fmt(p.burned_ha, 3)} ha`)); });
  const haPerCell = (G.cell_size_m ** 2) / 10000;
  setupTime(DATA.arrival.quantum_s, Math.max(DATA.end_time_s, ...DATA.report_times_s), (m) => {
    const cells = burnedAt(m);
    $("burned-cells").textContent = String(cells); $("burned-ha").textContent = (cells * haPerCell).toFixed(4);
    map.draw(m, $("background").value === "plain", $("overlays").checked);
    drawCurve(burnedAt, m);
  });
  summaryTable(Object.entries(DATA.summary));
}

async function comparePage() {
  const forms = [];
  for (const f of DATA.forms) {
    const codes = await unpack(f.arrival.codes, Uint16Array);
    const burnedAt = cumulative(await unpack(f.arrival.histogram_codes, Uint16Array), await unpack(f.arrival.histogram_counts, Uint32Array));
    const m = f.measures;
    forms.push({ map: new FireMap($("maps"), `${f.form} form: simulation ${fmt(m.simulate_s, 3)} s, wall ${fmt(m.wall_s, 3)} s, peak RSS ${fmt(m.peak_rss_mib, 1)} MiB, ${fmt(m.bytes_per_cell, 1)} B/cell`, codes, null), burnedAt });
  }
  const differ = await unpack(DATA.differ_mask, Uint8Array);
  const verdict = DATA.differing_cells === 0 ? "the two forms agree in every cell" : `the forms differ in ${DATA.differing_cells} cells (magenta), first ${JSON.stringify(DATA.differing_sample)}`;
  $("legend").appendChild(el("span", verdict, { id: "differing" }));
  const haPerCell = (G.cell_size_m ** 2) / 10000;
  setupTime(DATA.arrival.quantum_s, DATA.end_time_s, (m) => {
    const cells = forms[1].burnedAt(m);
    $("burned-cells").textContent = String(cells); $("burned-ha").textContent = (cells * haPerCell).toFixed(4);
    for (const f of forms) {
      f.map.draw(m, true, false);
      const ctx = f.map.overlay.getContext("2d"); ctx.fillStyle = "#f0f";
      differ.forEach((v, i) => { if (v) ctx.fillRect((i % G.page_cols) * G.scale, Math.floor(i / G.page_cols) * G.scale, G.scale, G.scale); });
    }
    drawCurve(forms[1].burnedAt, m);
  });
  const rows = [["scenario", DATA.summary.scenario], ["cells", DATA.summary.cells], ["differing cells", DATA.differing_cells]];
  for (const f of DATA.forms) for (const [k, v] of Object.entries(f.measures)) rows.push([`${f.form} ${k}`, v]);
  summaryTable(rows);
}

async function ensemblePage() {
  for (const id of ["controls", "curve"]) $(id).style.display = "none";
  $("curve").parentElement.style.display = "none";
  const image = await loadImage(DATA.probability_image), bar = await loadImage(DATA.colour_bar);
  const panel = el("div", null, { class: "panel" });
  const canvas = el("canvas", null, { width: G.page_cols * G.scale, height: G.page_rows * G.scale, id: "probability" });
  const ctx = canvas.getContext("2d"); ctx.imageSmoothingEnabled = false; ctx.drawImage(image, 0, 0, canvas.width, canvas.height);
  const barBox = el("div", null, { class: "panel" });
  const barCanvas = el("canvas", null, { width: 16, height: canvas.height, id: "colour-bar" });
  barCanvas.getContext("2d").drawImage(bar, 0, 0, 16, canvas.height);
  barBox.append(el("div", "P(burn) 1"), barCanvas, el("div", "0"));
  panel.appendChild(canvas); $("maps").append(panel, barBox);
  const probability = await unpack(DATA.probability, Float32Array);
  const probe = { canvas, codes: new Uint16Array(probability.length), probability };
  canvas.addEventListener("mousemove", (event) => readout(event, probe));
  summaryTable(Object.entries(DATA.summary));
}

async function main() {
  $("title").textContent = DATA.title;
  if (DATA.kind === "compare") DATA.arrival = DATA.forms[1].arrival; // both forms share one quantum
  const notes = [];
  if (G.block > 1) notes.push(`The grid of ${G.rows} x ${G.cols} cells is drawn in blocks of ${G.block} x ${G.block} cells (at most 2048 on a side; a block shows the earliest arrival of its cells); the counts are of every cell, and the full rasters are the files beside this page.`);
  if (DATA.arrival) notes.push(`Arrival times are sent to the nearest ${DATA.arrival.quantum_s} s above (the slider's step), so the counts at each slider time are exact.`);
  if (DATA.source) notes.push(`From ${DATA.source}.`);
  $("note").textContent = notes.join(" ");
  $("scenario").textContent = DATA.scenario_text;
  if (DATA.kind === "run") await runPage(); else if (DATA.kind === "compare") await comparePage(); else await ensemblePage();
  document.body.dataset.ready = "true";
}
main().catch((error) => { console.error(error); $("note").textContent = `the page failed: ${error}`; });
