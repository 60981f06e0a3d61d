"use strict";
// The controls, the signal list, the URL fragment (#t=SECONDS seeks there and pauses) and the
// start-up checks.
function fillSignals(select, columns, series) {
  columns.forEach((name, i) => {
    if (i === 0) return;
    const o = document.createElement("option");
    o.value = i;
    o.textContent = name;
    select.appendChild(o);
  });
  // The first column that changes is a more telling default than a constant one.
  const varies = columns.findIndex((_, i) => i > 0 && finiteRange(series[i]) !== null &&
    new Set(series[i]).size > 1);
  select.value = varies > 0 ? varies : 1;
}

function wireControls(v) {
  const el = v.el;
  el("time").max = v.times.length - 1;
  el("time").addEventListener("input", e => { v.t = v.times[+e.target.value]; v.render(); });
  el("play").addEventListener("click", () => v.setPlaying(!v.playing));
  el("speed").addEventListener("change", e => { v.speed = +e.target.value; });
  el("follow").addEventListener("change", e => { v.camera.follow = e.target.checked; });
  wireOrbit(v, el("gl"));
}

function wireOrbit(v, canvas) {
  let drag = null;
  canvas.addEventListener("pointerdown", e => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("pointermove", e => {
    if (!drag) return;
    v.camera.azimuth -= 0.008 * (e.clientX - drag[0]);
    v.camera.elevation = Math.min(1.55, Math.max(-0.2, v.camera.elevation + 0.008 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY];
  });
  canvas.addEventListener("wheel", e => {
    e.preventDefault();
    v.camera.distance *= Math.exp(0.001 * e.deltaY);
  }, { passive: false });
}

// The time asked for in the URL fragment, e.g. viewer.html#t=0.5, or null.
function fragmentTime() {
  const m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(window.location.hash);
  return m && Number.isFinite(+m[1]) ? +m[1] : null;
}

function start() {
  let data;
  try {
    data = JSON.parse(document.getElementById("run-data").textContent);
  } catch (e) {
    return fail("the embedded run data cannot be read: " + e.message);
  }
  if (!data.times_s || data.times_s.length === 0) return fail("the run has no samples to show");
  document.getElementById("name").textContent = data.name || "roverdyn run";
  document.getElementById("frames").textContent = data.times_s.length === data.samples
    ? `${data.samples} samples` : `${data.times_s.length} of ${data.samples} samples shown (evenly thinned)`;
  const v = new Viewer(data);
  fillSignals(v.el("signal"), data.columns, data.series);
  v.el("signal").addEventListener("change", () => v.render());
  wireControls(v);
  const seek = fragmentTime();
  if (seek !== null) v.t = Math.min(Math.max(seek, v.times[0]), v.times[v.times.length - 1]);
  v.setPlaying(seek === null);
  const f = v.render();
  setStatus(v.gl ? `ok frame ${f} t=${v.t}` : "error: WebGL2 unavailable");
  requestAnimationFrame(ms => v.tick(ms));
}

try { start(); } catch (e) { fail("the viewer failed: " + e.message); }
