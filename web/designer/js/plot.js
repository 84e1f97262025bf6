// SPDX-License-Identifier: MIT
// A plot area on a canvas: data ↔ pixel mapping (x to the right, y upward), nice ticks and
// axis labels. Shared by the histogram view and the curve editor so their value axes line
// up when they show the same range.

export const MARGIN = { left: 62, right: 12, top: 8, bottom: 34 };

export const AXIS_NAMES = {
  value: 'value',
  gradmag: '|∇f|',
  d2: "f''",
  cov: 'CoV',
  time: 'time',
  count: 'count',
  opacity: 'opacity',
};

// Sizes the canvas's backing store to its CSS box times the device pixel ratio; returns the
// CSS size and leaves the context scaled to CSS pixels.
export function fitCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, canvas.clientWidth);
  const h = Math.max(1, canvas.clientHeight);
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h };
}

export class Frame {
  // rect: {x, y, w, h} in CSS pixels; range: {x0, x1, y0, y1} in data units.
  constructor(rect, range) {
    this.rect = rect;
    this.range = range;
  }
  px(x) {
    const { x0, x1 } = this.range;
    return this.rect.x + ((x - x0) / (x1 - x0)) * this.rect.w;
  }
  py(y) {
    const { y0, y1 } = this.range;
    return this.rect.y + this.rect.h - ((y - y0) / (y1 - y0)) * this.rect.h;
  }
  dx(px) {
    const { x0, x1 } = this.range;
    return x0 + ((px - this.rect.x) / this.rect.w) * (x1 - x0);
  }
  dy(py) {
    const { y0, y1 } = this.range;
    return y0 + ((this.rect.y + this.rect.h - py) / this.rect.h) * (y1 - y0);
  }
  // Data units per CSS pixel along each axis.
  get sx() {
    return (this.range.x1 - this.range.x0) / this.rect.w;
  }
  get sy() {
    return (this.range.y1 - this.range.y0) / this.rect.h;
  }
  inside(px, py) {
    const r = this.rect;
    return px >= r.x && px <= r.x + r.w && py >= r.y && py <= r.y + r.h;
  }
}

// Round-number ticks in [lo, hi], about `count` of them.
export function ticks(lo, hi, count) {
  const span = hi - lo;
  if (!(span > 0) || !Number.isFinite(span)) return [];
  const raw = span / Math.max(1, count);
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw) || 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

export function formatNumber(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(1).replace('e+', 'e');
  if (a >= 100) return v.toFixed(0);
  if (a >= 10) return v.toFixed(1).replace(/\.0$/, '');
  if (a >= 1) return v.toFixed(2).replace(/\.?0+$/, '');
  return v.toPrecision(2).replace(/\.?0+$/, '');
}

// Axis lines, ticks and labels of `frame`; yTicks may be given (a log axis) as
// [{v, label}], else linear ticks of the y range.
export function drawAxes(ctx, frame, { xName, yName, yTicks, xTicks = true }) {
  const { rect } = frame;
  ctx.save();
  ctx.strokeStyle = '#596070';
  ctx.fillStyle = '#b8bec9';
  ctx.lineWidth = 1;
  ctx.font = '13px system-ui, sans-serif';
  ctx.beginPath();
  ctx.moveTo(rect.x - 0.5, rect.y);
  ctx.lineTo(rect.x - 0.5, rect.y + rect.h + 0.5);
  ctx.lineTo(rect.x + rect.w, rect.y + rect.h + 0.5);
  ctx.stroke();
  if (xTicks) {
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const v of ticks(frame.range.x0, frame.range.x1, Math.max(2, Math.floor(rect.w / 80)))) {
      const x = Math.round(frame.px(v)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(x, rect.y + rect.h);
      ctx.lineTo(x, rect.y + rect.h + 4);
      ctx.stroke();
      ctx.fillText(formatNumber(v), x, rect.y + rect.h + 5);
    }
    if (xName) {
      ctx.textAlign = 'right';
      ctx.fillText(xName, rect.x + rect.w, rect.y + rect.h + 18);
    }
  }
  const ys = yTicks || ticks(frame.range.y0, frame.range.y1, Math.max(2, Math.floor(rect.h / 40)))
    .map((v) => ({ v, label: formatNumber(v) }));
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const { v, label } of ys) {
    const y = Math.round(frame.py(v)) + 0.5;
    if (y < rect.y - 1 || y > rect.y + rect.h + 1) continue;
    ctx.beginPath();
    ctx.moveTo(rect.x - 4, y);
    ctx.lineTo(rect.x, y);
    ctx.stroke();
    ctx.fillText(label, rect.x - 6, y);
  }
  if (yName) {
    ctx.save();
    ctx.translate(13, rect.y + rect.h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(yName, 0, 0);
    ctx.restore();
  }
  ctx.restore();
}
