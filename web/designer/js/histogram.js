// SPDX-License-Identifier: MIT
// The histogram view (docs/DESIGNER.md "Histogram view"): the server sends counts, the page
// draws them, so log/linear and the colour map switch without a request. x is the value
// axis, y upward the second quantity; the view range is in data units, so a zoom redraws
// the old counts in place at once and a finer histogram of the new range follows.
import { COLORMAPS, cssOf } from './colormaps.js';
import { Frame, MARGIN, AXIS_NAMES, fitCanvas, drawAxes, formatNumber } from './plot.js';
import { Superseded } from './jobs.js';
import { showError, clearError } from './errors.js';
import { WidgetLayer } from './widgets.js';

const KINDS = {
  value: ['value'],
  'value-gradmag': ['value', 'gradmag'],
  'value-d2': ['value', 'd2'],
  'value-cov': ['value', 'cov'],
  cov: ['cov'],
  'value-time': ['value', 'time'],
};
const SERIES_KINDS = new Set(['value-cov', 'cov', 'value-time']);
const ZOOM_PER_WHEEL_PIXEL = 0.0015;
const REQUEST_DELAY_MS = 250; // a zoom or pan settles this long before a finer histogram is asked
const BACKGROUND = '#0e1013';

export class HistogramView {
  constructor(app) {
    this.app = app;
    this.canvas = document.getElementById('histogram-canvas');
    this.kindSelect = document.getElementById('hist-kind');
    this.logBox = document.getElementById('hist-log');
    this.binsInput = document.getElementById('hist-bins');
    this.mapSelect = document.getElementById('hist-colormap');
    this.percentileSelect = document.getElementById('hist-percentile');
    this.status = document.getElementById('status');
    this.hist = null; // the last histogram received: header members plus counts
    this.view = null; // {x0, x1, y0, y1} in data units (y unused for 1D kinds)
    this.userRange = false; // the view was zoomed or panned since the last reset
    this.image = null; // cached off-screen picture of a 2D histogram
    this.imageKey = '';
    this.pan = null;
    this.requestTimer = 0;
    this.widgets = new WidgetLayer(app, this);

    this.kindSelect.addEventListener('change', () => this.reset());
    this.binsInput.addEventListener('change', () => this.requestNow());
    this.percentileSelect.addEventListener('change', () => this.reset());
    this.logBox.addEventListener('change', () => this.draw());
    this.mapSelect.addEventListener('change', () => this.draw());
    new ResizeObserver(() => this.draw()).observe(this.canvas);
    this.canvas.addEventListener('wheel', (e) => this.onWheel(e), { passive: false });
    this.canvas.addEventListener('pointerdown', (e) => this.onDown(e));
    this.canvas.addEventListener('pointermove', (e) => this.onMove(e));
    this.canvas.addEventListener('pointerup', (e) => this.onUp(e));
    this.canvas.addEventListener('pointercancel', (e) => this.onUp(e));
    this.canvas.addEventListener('pointerleave', () => { this.status.textContent = ''; });
    this.canvas.addEventListener('dblclick', (e) => this.onDoubleClick(e));
    this.canvas.addEventListener('keydown', (e) => this.widgets.onKey(e));
  }

  get kind() {
    return this.kindSelect.value;
  }

  get quantities() {
    return KINDS[this.kind];
  }

  get is2D() {
    return this.quantities.length === 2;
  }

  // The series kinds exist only for data with more than one time step.
  setSeries(isSeries) {
    for (const o of this.kindSelect.options) if (SERIES_KINDS.has(o.value)) o.disabled = !isSeries;
    if (!isSeries && SERIES_KINDS.has(this.kind)) this.kindSelect.value = 'value-gradmag';
  }

  bins() {
    const b = Math.max(8, Math.min(1024, Math.round(Number(this.binsInput.value) || 256)));
    if (!this.is2D) return [b];
    if (this.quantities[1] === 'time') return [b, Math.max(1, Math.min(1024, this.app.timeSteps()))];
    return [b, Math.max(8, Math.round(b / 2))];
  }

  percentile() {
    const p = Number(this.percentileSelect.value);
    if (!p) return null; // "auto" or "exact"
    const axis = this.quantities.length - 1;
    if (this.quantities[axis] === 'value' || this.quantities[axis] === 'time') return null;
    const out = this.quantities.map(() => null);
    out[axis] = [0, p];
    return out;
  }

  requestBody() {
    const q = this.quantities;
    const body = { quantities: q, bins: this.bins(), step: this.app.step, all_steps: q.includes('time') };
    if (this.userRange && this.view) {
      body.ranges = this.is2D ? [[this.view.x0, this.view.x1], [this.view.y0, this.view.y1]] : [[this.view.x0, this.view.x1]];
    } else {
      const p = this.percentile();
      if (p) body.percentile = p;
      else if (this.percentileSelect.value === 'exact') body.exact = q.map((name) => name !== 'value' && name !== 'time');
    }
    return body;
  }

  reset() {
    this.userRange = false;
    this.requestNow();
  }

  scheduleRequest() {
    clearTimeout(this.requestTimer);
    this.requestTimer = setTimeout(() => this.requestNow(), REQUEST_DELAY_MS);
  }

  requestNow() {
    clearTimeout(this.requestTimer);
    const body = this.requestBody();
    const auto = !this.userRange;
    const kind = this.kind;
    this.app.jobs.histogram('main', body, `${kind} histogram`).then(
      (hist) => {
        clearError('hist-msg');
        if (kind !== this.kind) return;
        this.hist = { ...hist, kind };
        this.image = null;
        if (auto && !this.userRange) {
          this.view = this.rangeOf(hist);
          this.app.histogramViewChanged();
        }
        this.draw();
        this.app.histogramDrawn();
      },
      (e) => {
        if (!(e instanceof Superseded)) showError('hist-msg', `${kind} histogram`, e);
      },
    );
  }

  rangeOf(hist) {
    const [a, b] = hist.axes;
    return { x0: a.min, x1: a.max, y0: b ? b.min : 0, y1: b ? b.max : 1 };
  }

  // The value range on screen, when x is the value axis (the curve editor follows it).
  valueRange() {
    if (!this.view || this.quantities[0] !== 'value') return null;
    return { x0: this.view.x0, x1: this.view.x1 };
  }

  // Plot rectangle in CSS pixels.
  plotRect() {
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    return { x: MARGIN.left, y: MARGIN.top, w: Math.max(10, w - MARGIN.left - MARGIN.right), h: Math.max(10, h - MARGIN.top - MARGIN.bottom) };
  }

  // The 1D y axis: counts, or log10(1 + count).
  countAxis() {
    const max = this.hist ? Math.max(1, this.hist.max_count || Math.max(...this.hist.counts)) : 1;
    const log = this.logBox.checked;
    return { log, max, top: log ? Math.log10(1 + max) * 1.05 : max * 1.05 };
  }

  frame() {
    if (!this.view) return null;
    const rect = this.plotRect();
    if (this.is2D) return new Frame(rect, this.view);
    return new Frame(rect, { x0: this.view.x0, x1: this.view.x1, y0: 0, y1: this.countAxis().top });
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, w, h);
    const frame = this.frame();
    if (!frame || !this.hist || this.hist.kind !== this.kind) {
      // A new kind: nothing of the old one lines up with its axes.
      ctx.fillStyle = '#8a909c';
      ctx.font = '13px system-ui, sans-serif';
      ctx.fillText(`computing the ${this.kind} histogram…`, MARGIN.left + 8, MARGIN.top + 20);
      return;
    }
    const lut = COLORMAPS[this.mapSelect.value] || COLORMAPS.viridis;
    ctx.save();
    ctx.beginPath();
    ctx.rect(frame.rect.x, frame.rect.y, frame.rect.w, frame.rect.h);
    ctx.clip();
    if (this.hist.axes.length === 2) this.draw2D(ctx, frame, lut);
    else this.draw1D(ctx, frame, lut);
    if (this.is2D) this.widgets.draw(ctx, frame);
    ctx.restore();
    if (this.hist.axes.length === 2) this.drawEdgeRows(ctx, frame, lut);
    const names = this.quantities.map((q) => AXIS_NAMES[q]);
    if (this.is2D) {
      drawAxes(ctx, frame, { xName: names[0], yName: names[1] });
    } else {
      drawAxes(ctx, frame, { xName: names[0], yName: this.logBox.checked ? 'count (log)' : 'count', yTicks: this.countTicks() });
    }
    this.canvas.dataset.kind = this.hist.kind;
    this.canvas.dataset.samples = String(this.hist.samples);
    const sum = (row) => (row ? row.reduce((a, b) => a + b, 0) : 0);
    this.canvas.dataset.overflow = String(sum(this.hist.overflow));
  }

  // The samples above the y axis (the server's overflow row, per x bin) as a strip just
  // above the plot, on the plot's colour scale: a cut tail stays in sight.
  drawEdgeRows(ctx, frame, lut) {
    const row = this.hist.overflow;
    if (!row) return;
    const [ax] = this.hist.axes;
    const max = Math.max(1, this.hist.max_count || 1);
    const log = this.logBox.checked;
    const width = (ax.max - ax.min) / ax.bins;
    const top = frame.rect.y - MARGIN.top + 1;
    const height = MARGIN.top - 3;
    for (let i = 0; i < ax.bins; ++i) {
      const c = row[i];
      if (c <= 0) continue;
      const t = Math.min(1, log ? Math.log1p(c) / Math.log1p(max) : c / max);
      const xa = Math.max(frame.rect.x, frame.px(ax.min + i * width));
      const xb = Math.min(frame.rect.x + frame.rect.w, frame.px(ax.min + (i + 1) * width));
      if (xb <= xa) continue;
      ctx.fillStyle = cssOf(lut, t);
      ctx.fillRect(xa, top, Math.max(1, xb - xa), height);
    }
  }

  countTicks() {
    const { log, max } = this.countAxis();
    if (!log) return null;
    const out = [{ v: 0, label: '0' }];
    for (let p = 0; 10 ** p <= max * 1.05; ++p) out.push({ v: Math.log10(1 + 10 ** p), label: formatNumber(10 ** p) });
    return out;
  }

  pictureOf(lut) {
    const key = `${this.mapSelect.value}|${this.logBox.checked}`;
    if (this.image && this.imageKey === key) return this.image;
    const [ax, ay] = this.hist.axes;
    const { counts } = this.hist;
    const max = Math.max(1, this.hist.max_count || 1);
    const log = this.logBox.checked;
    const norm = log ? 1 / Math.log1p(max) : 1 / max;
    const off = document.createElement('canvas');
    off.width = ax.bins;
    off.height = ay.bins;
    const octx = off.getContext('2d');
    const img = octx.createImageData(ax.bins, ay.bins);
    const px = img.data;
    for (let j = 0; j < ay.bins; ++j) {
      const row = ay.bins - 1 - j; // bin 0 of y at the bottom
      for (let i = 0; i < ax.bins; ++i) {
        const c = counts[j * ax.bins + i];
        if (c <= 0) continue;
        const t = log ? Math.log1p(c) * norm : c * norm;
        const k = 3 * Math.max(0, Math.min(255, Math.floor(t * 255.999)));
        const o = 4 * (row * ax.bins + i);
        px[o] = lut[k];
        px[o + 1] = lut[k + 1];
        px[o + 2] = lut[k + 2];
        px[o + 3] = 255;
      }
    }
    octx.putImageData(img, 0, 0);
    this.image = off;
    this.imageKey = key;
    return off;
  }

  draw2D(ctx, frame, lut) {
    const [ax, ay] = this.hist.axes;
    const img = this.pictureOf(lut);
    const x0 = frame.px(ax.min);
    const x1 = frame.px(ax.max);
    const y0 = frame.py(ay.max);
    const y1 = frame.py(ay.min);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(img, x0, y0, x1 - x0, y1 - y0);
  }

  draw1D(ctx, frame, lut) {
    const [ax] = this.hist.axes;
    const { counts } = this.hist;
    const { log, max } = this.countAxis();
    const width = (ax.max - ax.min) / ax.bins;
    const base = frame.py(0);
    for (let i = 0; i < ax.bins; ++i) {
      const c = counts[i];
      if (c <= 0) continue;
      const v = log ? Math.log10(1 + c) : c;
      const t = log ? Math.log1p(c) / Math.log1p(max) : c / max;
      const xa = frame.px(ax.min + i * width);
      const xb = frame.px(ax.min + (i + 1) * width);
      ctx.fillStyle = cssOf(lut, 0.25 + 0.75 * t);
      const top = frame.py(v);
      ctx.fillRect(xa, top, Math.max(1, xb - xa), base - top);
    }
  }

  // Pointer position in CSS pixels of the canvas.
  pos(e) {
    const r = this.canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }

  countAt(x, y) {
    const hist = this.hist;
    if (!hist) return null;
    const idx = [];
    const coords = this.is2D ? [x, y] : [x];
    for (let a = 0; a < hist.axes.length; ++a) {
      const ax = hist.axes[a];
      const i = Math.floor(((coords[a] - ax.min) / (ax.max - ax.min)) * ax.bins);
      if (i < 0 || i >= ax.bins) return null;
      idx.push(i);
    }
    return hist.counts[idx.length === 2 ? idx[1] * hist.axes[0].bins + idx[0] : idx[0]];
  }

  showStatus(p) {
    const f = this.frame();
    if (!f || !f.inside(p.x, p.y)) {
      this.status.textContent = '';
      return;
    }
    const x = f.dx(p.x);
    const parts = [`${AXIS_NAMES[this.quantities[0]]} ${formatNumber(x)}`];
    let y = 0;
    if (this.is2D) {
      y = f.dy(p.y);
      parts.push(`${AXIS_NAMES[this.quantities[1]]} ${formatNumber(y)}`);
    }
    const c = this.countAt(x, y);
    parts.push(`count ${c === null ? '–' : c.toLocaleString('en-US')}`);
    this.status.textContent = parts.join('   ');
  }

  onWheel(e) {
    const f = this.frame();
    if (!f) return;
    e.preventDefault();
    const p = this.pos(e);
    const factor = Math.exp(e.deltaY * ZOOM_PER_WHEEL_PIXEL);
    const cx = f.dx(p.x);
    const v = { ...this.view };
    v.x0 = cx - (cx - v.x0) * factor;
    v.x1 = cx + (v.x1 - cx) * factor;
    if (this.is2D && !e.shiftKey) {
      const cy = f.dy(p.y);
      v.y0 = cy - (cy - v.y0) * factor;
      v.y1 = cy + (v.y1 - cy) * factor;
    }
    this.setView(v);
  }

  setView(v) {
    if (!(v.x1 > v.x0) || !(v.y1 > v.y0)) return;
    this.view = v;
    this.userRange = true;
    this.draw();
    this.app.histogramViewChanged();
    this.scheduleRequest();
  }

  onDown(e) {
    const f = this.frame();
    if (!f) return;
    this.canvas.focus();
    const p = this.pos(e);
    if (this.is2D && e.button === 0 && this.widgets.onDown(e, p, f)) {
      this.canvas.setPointerCapture(e.pointerId);
      return;
    }
    if (e.button !== 0 && e.button !== 1) return;
    this.pan = { start: p, view: { ...this.view }, sx: f.sx, sy: f.sy, moved: false };
    this.canvas.setPointerCapture(e.pointerId);
  }

  onMove(e) {
    const p = this.pos(e);
    this.showStatus(p);
    if (this.widgets.onMove(e, p)) return;
    if (!this.pan) return;
    const dx = p.x - this.pan.start.x;
    const dy = p.y - this.pan.start.y;
    if (Math.abs(dx) + Math.abs(dy) > 2) this.pan.moved = true;
    if (!this.pan.moved) return;
    const v0 = this.pan.view;
    const v = { ...v0, x0: v0.x0 - dx * this.pan.sx, x1: v0.x1 - dx * this.pan.sx };
    if (this.is2D) {
      v.y0 = v0.y0 + dy * this.pan.sy;
      v.y1 = v0.y1 + dy * this.pan.sy;
    }
    this.setView(v);
  }

  onUp(e) {
    if (this.widgets.onUp(e)) return;
    if (this.pan && !this.pan.moved && this.is2D) this.widgets.select(null);
    this.pan = null;
  }

  onDoubleClick(e) {
    const p = this.pos(e);
    if (this.is2D && this.widgets.hit(p) >= 0) return;
    this.reset();
  }

  // Escape: a pan or widget drag in progress is abandoned; true when there was one.
  cancelDrag() {
    if (this.widgets.cancel()) return true;
    if (this.pan) {
      this.pan = null;
      return true;
    }
    return false;
  }
}
