// SPDX-License-Identifier: MIT
// The 1D TF editor (docs/DESIGNER.md "1D curve") over the value histogram: the curve TF's
// opacity points as a polyline with handles, its colour points as a strip with markers, and
// the resulting LUT. Its value axis follows the histogram view's when that shows value on x,
// so the two line up. Every change is one JSON Patch on the curve TF.
import { Frame, MARGIN, fitCanvas, drawAxes, formatNumber } from './plot.js';
import { curveTf, spaceOf, tfPatch, lookup, insertionIndex, clone, tidy } from './doc.js';
import { hexOf, rgbOf } from './colormaps.js';
import { Superseded } from './jobs.js';
import { showError, clearError } from './errors.js';

const HANDLE_R = 5;
const STRIP_H = 16; // the colour strip
const LUT_H = 8; // the result strip under it
const LOG_FLOOR = 1e-3; // the log opacity axis runs from 10⁻³ to 1
const REQUEST_DELAY_MS = 250;

export class CurveEditor {
  constructor(app) {
    this.app = app;
    this.canvas = document.getElementById('curve-canvas');
    this.logBox = document.getElementById('curve-log');
    this.fx = document.getElementById('pt-x');
    this.fa = document.getElementById('pt-opacity');
    this.fc = document.getElementById('pt-colour');
    this.pointLabel = document.getElementById('point-label');
    this.selection = null; // {list: 'opacity'|'colour', index}
    this.drag = null;
    this.hist = null;
    this.requestTimer = 0;
    this.requestedKey = '';
    new ResizeObserver(() => this.draw()).observe(this.canvas);
    this.logBox.addEventListener('change', () => this.draw());
    this.canvas.addEventListener('pointerdown', (e) => this.onDown(e));
    this.canvas.addEventListener('pointermove', (e) => this.onMove(e));
    this.canvas.addEventListener('pointerup', () => this.onUp());
    this.canvas.addEventListener('pointercancel', () => this.onUp());
    this.canvas.addEventListener('keydown', (e) => this.onKey(e));
    this.canvas.addEventListener('wheel', (e) => {
      // The wheel zooms the shared value axis through the histogram view.
      const hv = this.app.hist;
      if (hv.valueRange()) {
        e.preventDefault();
        hv.onWheel(new WheelEvent('wheel', { deltaY: e.deltaY, clientX: e.clientX, clientY: hv.canvas.getBoundingClientRect().top + 10, shiftKey: true }));
      }
    }, { passive: false });
    this.fx.addEventListener('change', () => this.typed());
    this.fa.addEventListener('change', () => this.typed());
    this.fc.addEventListener('change', () => this.typedColour());
  }

  tf() {
    return curveTf(this.app.doc);
  }

  // The value range drawn: the histogram view's, else the curve's space.
  range() {
    const shared = this.app.hist.valueRange();
    if (shared) return shared;
    const tf = this.tf();
    const space = tf && spaceOf(this.app.doc, tf.space);
    if (space) return { x0: space.axes[0].min, x1: space.axes[0].max };
    return null;
  }

  rects() {
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    const width = Math.max(10, w - MARGIN.left - MARGIN.right);
    const bottom = 22; // tick labels
    const lut = { x: MARGIN.left, y: h - bottom - LUT_H, w: width, h: LUT_H };
    const strip = { x: MARGIN.left, y: lut.y - 2 - STRIP_H, w: width, h: STRIP_H };
    const plot = { x: MARGIN.left, y: 6, w: width, h: Math.max(10, strip.y - 4 - 6) };
    return { plot, strip, lut };
  }

  frame() {
    const r = this.range();
    if (!r) return null;
    return new Frame(this.rects().plot, { x0: r.x0, x1: r.x1, y0: 0, y1: 1 });
  }

  // Opacity ↔ the plot's y in [0, 1] (linear, or log from LOG_FLOOR).
  ya(a) {
    if (!this.logBox.checked) return a;
    return a <= LOG_FLOOR ? 0 : (Math.log10(a) - Math.log10(LOG_FLOOR)) / -Math.log10(LOG_FLOOR);
  }

  ay(y) {
    const c = Math.min(1, Math.max(0, y));
    if (!this.logBox.checked) return c;
    return c <= 0 ? 0 : 10 ** (Math.log10(LOG_FLOOR) * (1 - c));
  }

  // The value histogram behind the curve, over the range on screen.
  requestHistogram() {
    clearTimeout(this.requestTimer);
    this.requestTimer = setTimeout(() => {
      const r = this.range();
      if (!r) return;
      const bins = Math.max(16, Math.min(1024, Math.round(this.rects().plot.w / 2)));
      const body = { quantities: ['value'], bins: [bins], ranges: [[r.x0, r.x1]], step: this.app.step };
      const key = JSON.stringify(body);
      if (key === this.requestedKey && this.hist) return;
      this.requestedKey = key;
      this.app.jobs.histogram('curve', body, 'value histogram').then(
        (hist) => {
          clearError('curve-msg');
          this.hist = hist;
          this.draw();
        },
        (e) => {
          this.requestedKey = '';
          if (!(e instanceof Superseded)) showError('curve-msg', 'value histogram', e);
        },
      );
    }, REQUEST_DELAY_MS);
  }

  invalidateHistogram() {
    this.requestedKey = '';
    this.requestHistogram();
  }

  draw() {
    const { ctx, w, h } = fitCanvas(this.canvas);
    ctx.fillStyle = '#0e1013';
    ctx.fillRect(0, 0, w, h);
    const f = this.frame();
    const tf = this.tf();
    this.canvas.dataset.points = String(tf ? tf.opacity.length : 0);
    if (!f) return;
    const { strip, lut } = this.rects();
    ctx.save();
    ctx.beginPath();
    ctx.rect(f.rect.x, f.rect.y, f.rect.w, f.rect.h + STRIP_H + LUT_H + 8);
    ctx.clip();
    this.drawHistogram(ctx, f);
    if (tf) {
      this.drawFill(ctx, f, tf);
      this.drawStrips(ctx, f, tf, strip, lut);
      this.drawPolyline(ctx, f, tf);
    } else {
      ctx.fillStyle = '#8a909c';
      ctx.font = '13px system-ui, sans-serif';
      ctx.fillText('the document has no 1D curve TF over value', f.rect.x + 8, f.rect.y + 20);
    }
    ctx.restore();
    const yTicks = this.logBox.checked
      ? [0.001, 0.01, 0.1, 1].map((a) => ({ v: this.ya(a), label: formatNumber(a) }))
      : [0, 0.5, 1].map((a) => ({ v: a, label: formatNumber(a) }));
    drawAxes(ctx, f, { xName: '', yName: 'opacity', yTicks, xTicks: false });
    this.drawXTicks(ctx, f, lut);
  }

  drawXTicks(ctx, f, lut) {
    ctx.save();
    ctx.fillStyle = '#b8bec9';
    ctx.font = '13px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const n = Math.max(2, Math.floor(f.rect.w / 80));
    const step = (f.range.x1 - f.range.x0) / n;
    const mag = 10 ** Math.floor(Math.log10(step));
    const nice = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step);
    for (let v = Math.ceil(f.range.x0 / nice) * nice; v <= f.range.x1; v += nice) {
      ctx.fillText(formatNumber(Math.abs(v) < nice * 1e-9 ? 0 : v), f.px(v), lut.y + lut.h + 3);
    }
    ctx.restore();
  }

  drawHistogram(ctx, f) {
    const hist = this.hist;
    if (!hist) return;
    const [ax] = hist.axes;
    const max = Math.max(1, hist.max_count || 1);
    const width = (ax.max - ax.min) / ax.bins;
    ctx.fillStyle = 'rgba(150, 158, 172, 0.35)';
    const base = f.py(0);
    for (let i = 0; i < ax.bins; ++i) {
      const c = hist.counts[i];
      if (c <= 0) continue;
      const t = Math.log1p(c) / Math.log1p(max); // log counts: the curve's backdrop shows structure
      const xa = f.px(ax.min + i * width);
      const xb = f.px(ax.min + (i + 1) * width);
      const top = f.py(t);
      ctx.fillRect(xa, top, Math.max(1, xb - xa), base - top);
    }
  }

  colourAt(tf, x) {
    return lookup(tf.colour, x, 3);
  }

  // The area under the opacity curve, in the TF's colours.
  drawFill(ctx, f, tf) {
    const g = ctx.createLinearGradient(f.rect.x, 0, f.rect.x + f.rect.w, 0);
    const n = 32;
    for (let i = 0; i <= n; ++i) {
      const x = f.range.x0 + ((f.range.x1 - f.range.x0) * i) / n;
      const [r, gg, b] = this.colourAt(tf, x);
      g.addColorStop(i / n, `rgba(${Math.round(r * 255)}, ${Math.round(gg * 255)}, ${Math.round(b * 255)}, 0.35)`);
    }
    ctx.fillStyle = g;
    ctx.beginPath();
    this.tracePolyline(ctx, f, tf);
    ctx.lineTo(f.rect.x + f.rect.w, f.py(0));
    ctx.lineTo(f.rect.x, f.py(0));
    ctx.closePath();
    ctx.fill();
  }

  tracePolyline(ctx, f, tf) {
    const pts = tf.opacity;
    const left = pts.length ? pts[0][1] : 0;
    const right = pts.length ? pts[pts.length - 1][1] : 0;
    ctx.moveTo(f.rect.x, f.py(this.ya(left)));
    for (const [x, a] of pts) ctx.lineTo(f.px(x), f.py(this.ya(a)));
    ctx.lineTo(f.rect.x + f.rect.w, f.py(this.ya(right)));
  }

  drawPolyline(ctx, f, tf) {
    ctx.strokeStyle = '#f2f4f8';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    this.tracePolyline(ctx, f, tf);
    ctx.stroke();
    tf.opacity.forEach(([x, a], i) => {
      const sel = this.selection?.list === 'opacity' && this.selection.index === i;
      ctx.beginPath();
      ctx.arc(f.px(x), f.py(this.ya(a)), sel ? HANDLE_R + 1.5 : HANDLE_R, 0, 2 * Math.PI);
      ctx.fillStyle = sel ? '#ffd24a' : '#ffffff';
      ctx.fill();
      ctx.strokeStyle = '#101216';
      ctx.lineWidth = 1.5;
      ctx.stroke();
    });
  }

  drawStrips(ctx, f, tf, strip, lut) {
    const n = Math.max(2, Math.round(strip.w));
    for (let i = 0; i < n; ++i) {
      const x = f.dx(strip.x + i + 0.5);
      const [r, g, b] = this.colourAt(tf, x);
      ctx.fillStyle = hexOf(r, g, b);
      ctx.fillRect(strip.x + i, strip.y, 1, strip.h);
      const [a] = lookup(tf.opacity, x, 1);
      ctx.fillStyle = hexOf(r * a, g * a, b * a);
      ctx.fillRect(strip.x + i, lut.y, 1, lut.h);
    }
    tf.colour.forEach(([x, r, g, b], i) => {
      const sel = this.selection?.list === 'colour' && this.selection.index === i;
      const px = f.px(x);
      ctx.beginPath();
      ctx.moveTo(px, strip.y + strip.h * 0.35);
      ctx.lineTo(px - 5, strip.y + strip.h + 1);
      ctx.lineTo(px + 5, strip.y + strip.h + 1);
      ctx.closePath();
      ctx.fillStyle = hexOf(r, g, b);
      ctx.fill();
      ctx.strokeStyle = sel ? '#ffd24a' : '#ffffff';
      ctx.lineWidth = sel ? 2 : 1;
      ctx.stroke();
    });
  }

  pos(e) {
    const r = this.canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }

  hitOpacity(f, tf, p) {
    for (let i = tf.opacity.length - 1; i >= 0; --i) {
      const [x, a] = tf.opacity[i];
      if (Math.hypot(f.px(x) - p.x, f.py(this.ya(a)) - p.y) <= HANDLE_R + 3) return i;
    }
    return -1;
  }

  hitColour(f, tf, p) {
    for (let i = tf.colour.length - 1; i >= 0; --i) if (Math.abs(f.px(tf.colour[i][0]) - p.x) <= 6) return i;
    return -1;
  }

  onDown(e) {
    const f = this.frame();
    const tf = this.tf();
    if (!f || !tf || e.button !== 0) return;
    this.canvas.focus();
    const p = this.pos(e);
    const { strip, lut } = this.rects();
    const inStrip = p.y >= strip.y - 2 && p.y <= lut.y + lut.h && p.x >= strip.x - 6 && p.x <= strip.x + strip.w + 6;
    const doc = this.app.doc;
    const x = tidy(Math.min(f.range.x1, Math.max(f.range.x0, f.dx(p.x))), f.sx);
    let list;
    let index;
    let added = false;
    if (inStrip) {
      list = 'colour';
      index = this.hitColour(f, tf, p);
      if (index < 0) {
        index = insertionIndex(tf.colour, x);
        const rgb = this.colourAt(tf, x).map((c) => tidy(c, 1));
        tf.colour.splice(index, 0, [x, ...rgb]);
        added = true;
      }
    } else if (f.inside(p.x, p.y) || this.hitOpacity(f, tf, p) >= 0) {
      list = 'opacity';
      index = this.hitOpacity(f, tf, p);
      if (index < 0) {
        index = insertionIndex(tf.opacity, x);
        tf.opacity.splice(index, 0, [x, tidy(this.ay(f.dy(p.y)), 0.01)]);
        added = true;
      }
    } else {
      return;
    }
    this.canvas.setPointerCapture(e.pointerId);
    this.selection = { list, index };
    this.drag = { list, index, start: p, orig: clone(tf[list][index]), tfId: tf.id, added, moved: false, f };
    const edits = this.app.edits;
    edits.beginDrag(added ? `add ${list} point` : `move ${list} point`, 'curve-msg');
    if (added) {
      edits.dragPatch(tfPatch(doc, tf.id, [{ op: 'add', path: `/${list}/${index}`, value: tf[list][index] }]));
      this.app.localEdit();
    }
    this.syncFields();
    this.draw();
  }

  onMove(e) {
    const d = this.drag;
    if (!d) return;
    const tf = this.tf();
    if (!tf || tf.id !== d.tfId) return;
    const p = this.pos(e);
    const f = d.f;
    let dx = p.x - d.start.x;
    let dy = p.y - d.start.y;
    if (!d.moved && Math.abs(dx) + Math.abs(dy) < 2) return;
    d.moved = true;
    if (e.shiftKey) {
      if (Math.abs(dx) >= Math.abs(dy)) dy = 0;
      else dx = 0;
    }
    const pts = tf[d.list];
    // x stays between the neighbours (equal x allowed: a step), so the list stays sorted
    // and the point keeps its index.
    const lo = d.index > 0 ? pts[d.index - 1][0] : -Infinity;
    const hi = d.index + 1 < pts.length ? pts[d.index + 1][0] : Infinity;
    const x = tidy(Math.min(hi, Math.max(lo, f.dx(f.px(d.orig[0]) + dx))), f.sx);
    const pt = [...d.orig];
    pt[0] = x;
    if (d.list === 'opacity') pt[1] = tidy(this.ay(this.ya(d.orig[1]) - dy / f.rect.h), 0.001);
    pts[d.index] = pt;
    this.app.edits.dragPatch(tfPatch(this.app.doc, tf.id, [{ op: 'replace', path: `/${d.list}/${d.index}`, value: pt }]));
    this.app.localEdit();
    this.syncFields();
  }

  onUp() {
    if (!this.drag) return;
    this.drag = null;
    this.app.edits.endDrag();
  }

  cancelDrag() {
    const d = this.drag;
    if (!d) return false;
    this.drag = null;
    const tf = this.tf();
    const edits = this.app.edits;
    if (tf && tf.id === d.tfId) {
      if (d.added) {
        tf[d.list].splice(d.index, 1);
        edits.dragPatch(tfPatch(this.app.doc, tf.id, [{ op: 'remove', path: `/${d.list}/${d.index}` }]));
        this.selection = null;
      } else if (d.moved) {
        tf[d.list][d.index] = d.orig;
        edits.dragPatch(tfPatch(this.app.doc, tf.id, [{ op: 'replace', path: `/${d.list}/${d.index}`, value: d.orig }]));
      }
    }
    edits.endDrag();
    this.app.localEdit();
    this.syncFields();
    return true;
  }

  onKey(e) {
    if (e.key !== 'Delete' && e.key !== 'Backspace') return;
    const tf = this.tf();
    const s = this.selection;
    if (!tf || !s || !tf[s.list][s.index]) return;
    e.preventDefault();
    this.selection = null;
    this.app.edits.patch(tfPatch(this.app.doc, tf.id, [{ op: 'remove', path: `/${s.list}/${s.index}` }]), `remove ${s.list} point`, 'curve-msg');
    this.syncFields();
  }

  documentChanged() {
    const tf = this.tf();
    if (this.selection && (!tf || !tf[this.selection.list][this.selection.index])) this.selection = null;
    this.syncFields();
    this.draw();
  }

  syncFields() {
    const tf = this.tf();
    const s = this.selection;
    const pt = tf && s ? tf[s.list][s.index] : null;
    this.fx.disabled = !pt;
    this.fa.disabled = !pt || s.list !== 'opacity';
    this.fc.disabled = !pt;
    if (!pt) {
      this.pointLabel.textContent = tf ? 'no point selected' : 'no curve TF';
      return;
    }
    this.pointLabel.textContent = `${s.list} point ${s.index + 1} of ${tf[s.list].length}`;
    if (document.activeElement !== this.fx) this.fx.value = String(pt[0]);
    if (s.list === 'opacity') {
      if (document.activeElement !== this.fa) this.fa.value = String(pt[1]);
      this.fc.value = hexOf(...this.colourAt(tf, pt[0]));
    } else {
      this.fa.value = '';
      this.fc.value = hexOf(pt[1], pt[2], pt[3]);
    }
  }

  // A typed x or opacity: the whole list is replaced, sorted, as one edit.
  typed() {
    const tf = this.tf();
    const s = this.selection;
    if (!tf || !s || !tf[s.list][s.index]) return;
    const x = Number(this.fx.value);
    const pts = clone(tf[s.list]);
    const pt = [...pts[s.index]];
    if (Number.isFinite(x)) pt[0] = x;
    if (s.list === 'opacity' && this.fa.value !== '') pt[1] = Number(this.fa.value);
    pts.splice(s.index, 1);
    const at = insertionIndex(pts, pt[0]);
    pts.splice(at, 0, pt);
    this.selection = { list: s.list, index: at };
    this.app.edits.patch(tfPatch(this.app.doc, tf.id, [{ op: 'replace', path: `/${s.list}`, value: pts }]), `set ${s.list} point`, 'curve-msg');
  }

  // A typed colour: a colour point's own colour; for an opacity point, the colour point at
  // its x (replaced when one is there, else added).
  typedColour() {
    const tf = this.tf();
    const s = this.selection;
    if (!tf || !s || !tf[s.list][s.index]) return;
    const rgb = rgbOf(this.fc.value);
    const x = tf[s.list][s.index][0];
    let patch;
    if (s.list === 'colour') {
      patch = [{ op: 'replace', path: `/colour/${s.index}`, value: [x, ...rgb] }];
    } else {
      const at = tf.colour.findIndex((c) => c[0] === x);
      patch = at >= 0
        ? [{ op: 'replace', path: `/colour/${at}`, value: [x, ...rgb] }]
        : [{ op: 'add', path: `/colour/${insertionIndex(tf.colour, x)}`, value: [x, ...rgb] }];
    }
    this.app.edits.patch(tfPatch(this.app.doc, tf.id, patch), 'set colour', 'curve-msg');
  }
}
