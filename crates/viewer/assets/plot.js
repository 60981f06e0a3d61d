"use strict";
// The time-series plot: one column against time on a 2D canvas, with a cursor at the playback
// time. Non-finite samples (null in the data) leave gaps.
const PLOT_LINE = "#4fc3f7", PLOT_CURSOR = "#ff5252";

function finiteRange(ys) {
  let lo = Infinity, hi = -Infinity;
  for (const y of ys) if (y !== null && Number.isFinite(y)) { lo = Math.min(lo, y); hi = Math.max(hi, y); }
  if (lo > hi) return null;
  if (lo === hi) { lo -= 0.5 * Math.abs(lo) || 1; hi += 0.5 * Math.abs(hi) || 1; }
  return [lo, hi];
}

function formatNumber(v) {
  return Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : v.toPrecision(4);
}

function drawPlot(canvas, times, ys, label, t) {
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
  canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
  const g = canvas.getContext("2d"), W = canvas.width, H = canvas.height;
  const L = 64 * dpr, R = 10 * dpr, T = 22 * dpr, B = 26 * dpr;
  g.fillStyle = "#0d1016";
  g.fillRect(0, 0, W, H);
  g.font = `${11 * dpr}px system-ui, sans-serif`;
  g.fillStyle = "#b8c0cc";
  g.fillText(label, L, 14 * dpr);
  const range = finiteRange(ys);
  if (range === null || times.length === 0) {
    g.fillText("no finite values", L, H / 2);
    return;
  }
  const t0 = times[0], t1 = times[times.length - 1] > t0 ? times[times.length - 1] : t0 + 1;
  const px = tt => L + (W - L - R) * (tt - t0) / (t1 - t0);
  const py = y => H - B - (H - T - B) * (y - range[0]) / (range[1] - range[0]);
  g.strokeStyle = "#3b4252";
  g.lineWidth = dpr;
  g.strokeRect(L, T, W - L - R, H - T - B);
  g.fillStyle = "#8f98a8";
  g.fillText(formatNumber(range[1]), 4 * dpr, T + 8 * dpr);
  g.fillText(formatNumber(range[0]), 4 * dpr, H - B);
  g.fillText(`${formatNumber(t0)} s`, L, H - 8 * dpr);
  g.fillText(`${formatNumber(t1)} s`, W - R - 60 * dpr, H - 8 * dpr);
  g.strokeStyle = PLOT_LINE;
  g.lineWidth = 1.5 * dpr;
  g.beginPath();
  let pen = false;
  for (let i = 0; i < times.length; i++) {
    const y = ys[i];
    if (y === null || !Number.isFinite(y)) { pen = false; continue; }
    if (pen) g.lineTo(px(times[i]), py(y)); else g.moveTo(px(times[i]), py(y));
    pen = true;
  }
  g.stroke();
  g.strokeStyle = PLOT_CURSOR;
  g.beginPath();
  g.moveTo(px(t), T);
  g.lineTo(px(t), H - B);
  g.stroke();
}
