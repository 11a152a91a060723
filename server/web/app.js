// Tessera's web page: the job list, the submit form and a page per job.
// Every URL is relative to the server the page came from, so the page works
// with no network beyond that server (the server's CSP enforces it too).
"use strict";

const POLL_MS = 1000;
const FINAL = new Set(["done", "failed", "cancelled"]);
const PRIORITY_STEP = 10;

// ---- small helpers ----

const $ = (sel) => document.querySelector(sel);

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === "dataset") Object.assign(e.dataset, v);
    else if (k in e) e[k] = v;
    else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

/// An answer the API refused: its JSON error body's code, message and field.
class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field;
  }
}

async function api(method, path, body) {
  const init = { method, headers: { Accept: "application/json" } };
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const res = await fetch(path, init);
  const text = await res.text();
  let json = null;
  try {
    json = text ? JSON.parse(text) : null;
  } catch {
    // Not JSON: the status line alone says what went wrong.
  }
  if (!res.ok) {
    const e = (json && json.error) || {};
    throw new ApiError(res.status, e.code || `http_${res.status}`, e.message || `HTTP ${res.status} ${res.statusText}`, e.field || null);
  }
  return json;
}

function showError(err) {
  const field = err.field ? ` (${err.field})` : "";
  $("#error-message").textContent = `${err.message}${field}`;
  $("#error").dataset.code = err.code || "";
  $("#error").hidden = false;
}

function clearError() {
  $("#error").hidden = true;
}

function seconds(s) {
  if (s === null || s === undefined) return "";
  return s < 10 ? `${s.toFixed(2)} s` : s < 600 ? `${s.toFixed(1)} s` : `${(s / 60).toFixed(1)} min`;
}

function unixTime(t) {
  return t === null || t === undefined ? "" : new Date(t * 1000).toLocaleString();
}

function jobSize(job) {
  return `${job.width}×${job.height}`;
}
// Samples per pixel (the config's X × Y strata are on the job's page).
function jobSpp(job) {
  return String(job.spp);
}
function jobTime(job) {
  if (job.state === "queued") return `queued ${seconds(job.queued_seconds)}`;
  return seconds(job.running_seconds);
}
function hasPreview(job) {
  return job.state === "running" || job.state === "done";
}
// The preview changes while the job runs: a new URL per progress step
// makes the browser fetch it again; a finished image keeps its URL.
function previewUrl(job) {
  const base = `/v1/jobs/${job.id}/preview.png`;
  return job.state === "running" ? `${base}?p=${Math.round((job.progress || 0) * 1000)}` : base;
}

function progressBar(fraction) {
  const bar = el("div", { className: "bar" });
  const box = el("div", { className: "progress", role: "progressbar", "aria-valuemin": "0", "aria-valuemax": "100" }, bar,
                 el("span", { className: "pct" }));
  setProgress(box, fraction);
  return box;
}
function setProgress(box, fraction) {
  const pct = Math.round(Math.max(0, Math.min(1, fraction || 0)) * 100);
  box.dataset.value = String(fraction || 0);
  box.setAttribute("aria-valuenow", String(pct));
  box.querySelector(".bar").style.width = `${pct}%`;
  box.querySelector(".pct").textContent = `${pct}%`;
}

// ---- actions ----

async function cancelJob(id) {
  try {
    await api("DELETE", `/v1/jobs/${id}`);
    clearError();
  } catch (e) {
    showError(e);
  }
  refresh();
}

async function setPriority(id, priority) {
  try {
    await api("PATCH", `/v1/jobs/${id}`, { priority: Math.max(-100, Math.min(100, priority)) });
    clearError();
  } catch (e) {
    showError(e);
  }
  refresh();
}

// ---- the job list ----

// The newest jobs, newest first.
async function fetchJobs() {
  return (await api("GET", "/v1/jobs?limit=100")).jobs;
}

// A preview the server cannot give yet (409 before the first pass) is
// left blank instead of showing a broken image.
function thumbnail() {
  const img = el("img", { className: "thumb", alt: "", hidden: true });
  img.addEventListener("load", () => img.classList.remove("broken"));
  img.addEventListener("error", () => img.classList.add("broken"));
  return img;
}

// Ids are long random strings; their start tells jobs apart in a list.
function shortId(id) {
  return id.length > 14 ? `${id.slice(0, 12)}…` : id;
}

function newRow(job) {
  const id = job.id;
  const up = el("button", { type: "button", className: "prio-up", title: `priority +${PRIORITY_STEP}` }, "▲");
  const down = el("button", { type: "button", className: "prio-down", title: `priority −${PRIORITY_STEP}` }, "▼");
  up.addEventListener("click", () => setPriority(id, (Number(up.dataset.priority) || 0) + PRIORITY_STEP));
  down.addEventListener("click", () => setPriority(id, (Number(down.dataset.priority) || 0) - PRIORITY_STEP));
  const cancel = el("button", { type: "button", className: "cancel" }, "Cancel");
  cancel.addEventListener("click", () => cancelJob(id));
  return el("tr", { dataset: { jobId: id } },
    el("td", { className: "id" }, el("a", { href: `#/jobs/${id}`, title: id }, shortId(id))),
    el("td", { className: "scene" }),
    el("td", { className: "size" }),
    el("td", { className: "spp" }),
    el("td", { className: "priority" }, el("span", { className: "value" }), up, down),
    el("td", { className: "state" }),
    el("td", {}, progressBar(0)),
    el("td", { className: "time" }),
    el("td", { className: "preview" }, thumbnail()),
    el("td", { className: "actions" }, cancel));
}

// Updates a row in place (no flicker, buttons keep focus); an image is
// asked for again only when its URL changes.
function updateRow(tr, job) {
  tr.dataset.state = job.state;
  tr.querySelector(".scene").textContent = job.scene || "";
  tr.querySelector(".size").textContent = jobSize(job);
  tr.querySelector(".spp").textContent = jobSpp(job);
  const queued = job.state === "queued";
  const prio = tr.querySelector(".priority");
  prio.querySelector(".value").textContent = job.priority;
  for (const b of prio.querySelectorAll("button")) {
    b.hidden = !queued;
    b.dataset.priority = String(job.priority);
  }
  const state = tr.querySelector(".state");
  state.textContent = job.state;
  state.title = job.error ? job.error.message : "";
  setProgress(tr.querySelector(".progress"), job.progress);
  tr.querySelector(".time").textContent = jobTime(job);
  const img = tr.querySelector("img.thumb");
  if (hasPreview(job)) {
    const url = previewUrl(job);
    if (img.getAttribute("src") !== url) img.src = url;
    img.hidden = false;
  } else {
    img.hidden = true;
  }
  tr.querySelector("button.cancel").hidden = FINAL.has(job.state);
}

function renderList(jobs) {
  const tbody = $("#jobs tbody");
  const rows = new Map([...tbody.children].map((tr) => [tr.dataset.jobId, tr]));
  let before = tbody.firstChild;
  for (const job of jobs) {
    let tr = rows.get(job.id);
    if (!tr) tr = newRow(job);
    rows.delete(job.id);
    updateRow(tr, job);
    if (tr !== before) tbody.insertBefore(tr, before);
    before = tr.nextSibling;
  }
  for (const tr of rows.values()) tr.remove();
  $("#jobs-empty").hidden = jobs.length > 0;
}

// ---- the job page ----

let shownJobId = null;
let events = null;

function summaryRows(job) {
  const rows = [
    ["State", job.state],
    ["Scene", job.scene],
    ["Size", jobSize(job)],
    ["Samples per pixel", jobSpp(job)],
    ["Priority", job.priority],
    ["Batch", job.batch],
    ["Attempts", `${job.attempts} of ${job.max_attempts}`],
    ["Created", unixTime(job.created_at)],
    ["Started", unixTime(job.started_at)],
    ["Finished", unixTime(job.finished_at)],
    ["Queued", seconds(job.queued_seconds)],
    ["Running", seconds(job.running_seconds)],
    ["Error", job.error ? `${job.error.code}: ${job.error.message}` : undefined],
  ];
  return rows.filter(([, v]) => v !== undefined && v !== null && v !== "");
}

function headlineRows(stats) {
  const rows = [
    ["Render time", seconds(stats.render_seconds)],
    ["Samples per pixel", stats.samples_per_pixel],
    ["Mrays/s", stats.mrays_per_second?.toFixed(2)],
    ["Rays", stats.rays?.total?.toLocaleString()],
    ["Threads", stats.threads_used],
    ["Accel", stats.accel && `${stats.accel} (${stats.accel_isa}), TLAS ${stats.tlas}`],
    ["Variant", stats.variant],
    ["Stop reason", stats.stop_reason],
    ["Warnings", stats.warnings?.length ? stats.warnings.join("\n") : undefined],
  ];
  return rows.filter(([, v]) => v !== undefined && v !== null && v !== "");
}

function fillDl(dl, rows) {
  dl.replaceChildren(...rows.flatMap(([k, v]) => [el("dt", {}, k), el("dd", {}, String(v))]));
}

function renderJob(job) {
  if (job.id !== shownJobId) return;
  $("#job-view").dataset.state = job.state;
  $("#job-title").textContent = `Job ${job.id}`;
  const summary = $("#job-summary");
  fillDl(summary, summaryRows(job));
  const prog = progressBar(job.progress);
  summary.append(el("dt", {}, "Progress"), el("dd", {}, prog));
  const queued = job.state === "queued";
  // Only a queued job can be re-prioritised, only an unfinished one cancelled.
  const input = $("#job-priority");
  if (document.activeElement !== input) input.value = job.priority;
  input.parentElement.hidden = !queued;
  $("#set-priority").hidden = input.parentElement.hidden;
  $("#job-cancel").hidden = FINAL.has(job.state);

  const img = $("#job-image");
  const caption = $("#job-image-caption");
  if (job.state === "done") {
    const url = `/v1/jobs/${job.id}/image.png`;
    if (img.getAttribute("src") !== url) img.src = url;
    img.hidden = false;
    caption.textContent = "the image (8-bit sRGB PNG of the linear EXR)";
  } else if (job.state === "running") {
    const url = previewUrl(job);
    if (img.getAttribute("src") !== url) img.src = url;
    img.hidden = false;
    caption.textContent = "preview of the work done so far";
  } else {
    img.hidden = true;
    img.removeAttribute("src");
    caption.textContent = job.state === "queued" ? "no image yet: the job is queued" : "no image";
  }

  const links = $("#job-downloads");
  links.replaceChildren();
  if (job.state === "done") {
    links.append(el("a", { href: `/v1/jobs/${job.id}/image.exr`, download: `${job.id}.exr` }, "image.exr"), " ",
                 el("a", { href: `/v1/jobs/${job.id}/image.png`, download: `${job.id}.png` }, "image.png"), " ");
  }
  links.append(el("a", { href: `/v1/jobs/${job.id}`, target: "_blank" }, "status JSON"));

  fillDl($("#job-headline"), job.stats ? headlineRows(job.stats) : []);
  const stats = $("#job-stats");
  const text = job.stats ? JSON.stringify(job.stats, null, 2) : "no stats yet";
  if (stats.textContent !== text) stats.textContent = text;
  stats.dataset.ready = job.stats ? "true" : "false";
}

function closeEvents() {
  if (events) events.close();
  events = null;
}

// A running or queued job's page follows its event stream; polling takes
// over while the stream is not open (a proxy that buffers, a reconnect).
function followEvents(id) {
  closeEvents();
  if (!("EventSource" in window)) return;
  const src = new EventSource(`/v1/jobs/${id}/events`);
  const onStatus = (ev) => {
    let job;
    try {
      job = JSON.parse(ev.data);
    } catch {
      return;
    }
    renderJob(job);
    // The stream ends at a final state; EventSource would reconnect.
    if (FINAL.has(job.state)) closeEvents();
  };
  for (const name of ["state", "progress", "pass"]) src.addEventListener(name, onStatus);
  // Closed for good (not reconnecting): the next poll opens a new one.
  src.onerror = () => {
    if (src.readyState === EventSource.CLOSED && events === src) events = null;
  };
  events = src;
}

async function refreshJob(id) {
  try {
    const job = await api("GET", `/v1/jobs/${id}`);
    setServerStatus(true);
    renderJob(job);
    if (!FINAL.has(job.state) && !events) followEvents(id);
  } catch (e) {
    if (e instanceof ApiError) {
      if (id === shownJobId) {
        $("#job-view").dataset.state = "missing";
        $("#job-title").textContent = `Job ${id}`;
        showError(e);
      }
    } else {
      setServerStatus(false);
    }
  }
}

// ---- the form ----

async function loadScenes() {
  const select = $("#scene");
  try {
    const { scenes } = await api("GET", "/v1/scenes");
    const current = select.value;
    select.replaceChildren(...scenes.map((s) => el("option", { value: s.name, title: s.file }, s.name)));
    if (scenes.some((s) => s.name === current)) select.value = current;
    else if (scenes.some((s) => s.name === "cornell-bunny")) select.value = "cornell-bunny";
    select.dataset.loaded = "true";
  } catch (e) {
    showError(e instanceof ApiError ? e : { message: `cannot list scenes: ${e.message}` });
  }
}

function formBody() {
  const num = (id) => Number($(id).value);
  const config = {
    width: num("#width"),
    height: num("#height"),
    spp: [num("#spp-x"), num("#spp-y")],
  };
  if ($("#max-depth").value !== "") config.max_depth = num("#max-depth");
  if ($("#threads").value !== "") config.threads = num("#threads");
  if ($("#sampler").value !== "") config.sampler = $("#sampler").value;
  const extra = $("#config-extra").value.trim();
  if (extra) {
    let more;
    try {
      more = JSON.parse(extra);
    } catch (e) {
      throw new ApiError(0, "form", `more config is not JSON: ${e.message}`, null);
    }
    if (typeof more !== "object" || more === null || Array.isArray(more))
      throw new ApiError(0, "form", "more config must be a JSON object", null);
    Object.assign(config, more);
  }
  const body = { scene: { name: $("#scene").value }, config };
  if ($("#priority").value !== "") body.priority = num("#priority");
  return body;
}

async function onSubmit(ev) {
  ev.preventDefault();
  const button = $("#submit");
  button.disabled = true;
  try {
    const links = await api("POST", "/v1/jobs", formBody());
    clearError();
    $("#submit-form").dataset.lastJob = links.id;
    await refresh();
  } catch (e) {
    showError(e);
  } finally {
    button.disabled = false;
  }
}

// ---- routing and polling ----

function setServerStatus(up) {
  const s = $("#server-status");
  s.dataset.state = up ? "up" : "down";
  s.textContent = up ? "" : "server unreachable: retrying";
}

function route() {
  const m = location.hash.match(/^#\/jobs\/([0-9a-z]+)$/);
  const id = m ? m[1] : null;
  if (id !== shownJobId) {
    closeEvents();
    shownJobId = id;
    $("#job-image").removeAttribute("src");
    $("#job-stats").textContent = "";
    $("#job-summary").replaceChildren();
    $("#job-headline").replaceChildren();
    clearError();
  }
  $("#list-view").hidden = id !== null;
  $("#job-view").hidden = id === null;
  refresh();
}

let refreshing = false;
async function refresh() {
  if (refreshing) return;
  refreshing = true;
  try {
    if (shownJobId) {
      // An open event stream keeps the page current by itself.
      if (!(events && events.readyState === EventSource.OPEN)) await refreshJob(shownJobId);
    } else {
      renderList(await fetchJobs());
      setServerStatus(true);
    }
  } catch (e) {
    if (e instanceof ApiError) showError(e);
    else setServerStatus(false);
  } finally {
    refreshing = false;
  }
}

function start() {
  $("#error-dismiss").addEventListener("click", clearError);
  const image = $("#job-image");
  image.addEventListener("load", () => image.classList.remove("broken"));
  image.addEventListener("error", () => image.classList.add("broken"));
  $("#submit-form").addEventListener("submit", onSubmit);
  $("#set-priority").addEventListener("click", () => {
    if (shownJobId) setPriority(shownJobId, Number($("#job-priority").value));
  });
  $("#job-cancel").addEventListener("click", () => shownJobId && cancelJob(shownJobId));
  window.addEventListener("hashchange", route);
  loadScenes();
  route();
  setInterval(refresh, POLL_MS);
}

start();
