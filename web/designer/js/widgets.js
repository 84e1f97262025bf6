// SPDX-License-Identifier: MIT
// 2D widgets over a 2D histogram (docs/DESIGNER.md "Widgets"; geometry of tf/model.hpp,
// docs/TF_FORMAT.md): rectangle and ellipse are centre ± half, a gaussian's half is its
// standard deviations (drawn out to 2σ), the triangle's apex sits at (centre[0], 0) and it
// opens to ±half[0] at y = half[1]. Widgets live in data units, so they stay put when the
// bins or the zoom change. Every change is one JSON Patch on the widget TF.
import { tfPatch, widgetTf, spaceOf, clone, tidy } from './doc.js';
import { hexOf, rgbOf } from './colormaps.js';

const HANDLE_PX = 5;
const GAUSSIAN_DRAWN_SIGMAS = 2;
const SOFTNESS_PER_PIXEL = 1 / 150;
const MIN_DRAW_PX = 3;
const NEW_OPACITY = 0.6;
const PALETTE = ['#ff8c1a', '#3fb6ff', '#7be05a', '#ff5fa2', '#ffd93f', '#b48cff'];

function extentOf(w) {
  return w.shape === 'gaussian' ? GAUSSIAN_DRAWN_SIGMAS : 1;
}

// Handles as [sx, sy] directions; a handle moves the half-widths of the axes it names.
function handlesOf(w) {
  const [cx, cy] = w.centre;
  const [hx, hy] = w.half;
  if (w.shape === 'triangle') {
    return [
      { sx: -1, sy: 1, x: cx - hx, y: hy },
      { sx: 1, sy: 1, x: cx + hx, y: hy },
      { sx: 0, sy: 1, x: cx, y: hy },
    ];
  }
  const k = extentOf(w);
  const out = [];
  for (const sx of [-1, 0, 1]) {
    for (const sy of [-1, 0, 1]) {
      if (sx || sy) out.push({ sx, sy, x: cx + sx * k * hx, y: cy + sy * k * hy });
    }
  }
  return out;
}

function contains(w, x, y) {
  const [cx, cy] = w.centre;
  const [hx, hy] = w.half;
  if (w.shape === 'triangle') return y >= 0 && y <= hy && Math.abs(x - cx) <= (hx * y) / hy;
  const k = extentOf(w);
  const u = (x - cx) / (k * hx);
  const v = (y - cy) / (k * hy);
  if (w.shape === 'rectangle') return Math.abs(u) <= 1 && Math.abs(v) <= 1;
  return u * u + v * v <= 1;
}

// The outline at normalised radius s (1: the edge) as a canvas path.
function tracePath(ctx, frame, w, s) {
  const [cx, cy] = w.centre;
  const [hx, hy] = w.half;
  ctx.beginPath();
  if (w.shape === 'triangle') {
    ctx.moveTo(frame.px(cx), frame.py(0));
    ctx.lineTo(frame.px(cx - s * hx), frame.py(hy));
    ctx.lineTo(frame.px(cx + s * hx), frame.py(hy));
    ctx.closePath();
  } else if (w.shape === 'rectangle') {
    const x0 = frame.px(cx - s * hx);
    const x1 = frame.px(cx + s * hx);
    const y0 = frame.py(cy + s * hy);
    const y1 = frame.py(cy - s * hy);
    ctx.rect(x0, y0, x1 - x0, y1 - y0);
  } else {
    const rx = Math.abs(frame.px(cx + s * hx) - frame.px(cx));
    const ry = Math.abs(frame.py(cy + s * hy) - frame.py(cy));
    ctx.ellipse(frame.px(cx), frame.py(cy), Math.max(0.5, rx), Math.max(0.5, ry), 0, 0, 2 * Math.PI);
  }
}

function lighter(colour) {
  return hexOf(...colour.map((c) => 0.45 + 0.55 * c));
}

export class WidgetLayer {
  constructor(app, view) {
    this.app = app;
    this.view = view;
    this.selected = -1;
    this.drag = null;
    this.colour = document.getElementById('w-colour');
    this.opacity = document.getElementById('w-opacity');
    this.softness = document.getElementById('w-softness');
    this.opacityOut = document.getElementById('w-opacity-out');
    this.softnessOut = document.getElementById('w-softness-out');
    this.label = document.getElementById('widget-label');
    this.colour.addEventListener('change', () => this.setMember('colour', rgbOf(this.colour.value), 'widget colour'));
    for (const [input, member, out] of [[this.opacity, 'opacity', this.opacityOut], [this.softness, 'softness', this.softnessOut]]) {
      // A slider drag is one undo step: coalesced edits while it moves, released on change.
      input.addEventListener('input', () => {
        out.textContent = Number(input.value).toFixed(2);
        this.sliderEdit(member, Number(input.value));
      });
      input.addEventListener('change', () => this.app.edits.endDrag());
    }
  }

  // The TF under the current 2D histogram and its index, or null.
  tf() {
    return widgetTf(this.app.doc, this.view.quantities.join('-'));
  }

  widgets() {
    return this.tf()?.widgets || [];
  }

  current() {
    return this.widgets()[this.selected] || null;
  }

  select(i) {
    this.selected = i === null ? -1 : i;
    this.syncFields();
    this.view.draw();
  }

  // After a document change: keep the selection if it still names a widget.
  documentChanged() {
    if (this.selected >= this.widgets().length) this.selected = -1;
    this.syncFields();
  }

  syncFields() {
    const w = this.current();
    const tf = this.tf();
    for (const el of [this.colour, this.opacity, this.softness]) el.disabled = !w;
    if (!w) {
      this.label.textContent = tf ? `no widget selected (${tf.id})` : 'no widget TF over this histogram';
      return;
    }
    this.label.textContent = `${tf.id} #${this.selected}: ${w.shape}`;
    this.colour.value = hexOf(...w.colour);
    this.opacity.value = String(w.opacity);
    this.opacityOut.textContent = Number(w.opacity).toFixed(2);
    const soft = w.softness ?? 0.5;
    this.softness.value = String(soft);
    this.softnessOut.textContent = soft.toFixed(2);
    this.softness.disabled = w.shape === 'gaussian';
  }

  draw(ctx, frame) {
    const list = this.widgets();
    ctx.save();
    list.forEach((w, i) => {
      const [r, g, b] = w.colour;
      ctx.fillStyle = `rgba(${Math.round(r * 255)}, ${Math.round(g * 255)}, ${Math.round(b * 255)}, ${0.12 + 0.3 * w.opacity})`;
      const s = w.shape === 'gaussian' ? GAUSSIAN_DRAWN_SIGMAS : 1;
      tracePath(ctx, frame, w, s);
      ctx.fill();
      ctx.lineWidth = i === this.selected ? 2 : 1.5;
      ctx.strokeStyle = lighter(w.colour);
      ctx.setLineDash([]);
      ctx.stroke();
      // The inner contour: where the soft edge starts (1σ for a gaussian).
      const inner = w.shape === 'gaussian' ? 1 : 1 - (w.softness ?? 0.5);
      if (inner > 0.02 && inner < 0.98) {
        ctx.lineWidth = 1;
        ctx.setLineDash([3, 3]);
        tracePath(ctx, frame, w, inner);
        ctx.stroke();
        ctx.setLineDash([]);
      }
      if (i === this.selected) {
        ctx.fillStyle = '#ffffff';
        ctx.strokeStyle = '#101216';
        for (const h of handlesOf(w)) {
          const x = frame.px(h.x);
          const y = frame.py(h.y);
          ctx.fillRect(x - HANDLE_PX, y - HANDLE_PX, 2 * HANDLE_PX, 2 * HANDLE_PX);
          ctx.strokeRect(x - HANDLE_PX, y - HANDLE_PX, 2 * HANDLE_PX, 2 * HANDLE_PX);
        }
      }
    });
    if (this.drag?.mode === 'draw' && this.drag.preview) {
      ctx.strokeStyle = '#ffffff';
      ctx.setLineDash([4, 3]);
      tracePath(ctx, frame, this.drag.preview, this.drag.preview.shape === 'gaussian' ? GAUSSIAN_DRAWN_SIGMAS : 1);
      ctx.stroke();
    }
    ctx.restore();
  }

  // The widget index under p (topmost first), or -1.
  hit(p) {
    const f = this.view.frame();
    if (!f) return -1;
    const list = this.widgets();
    for (let i = list.length - 1; i >= 0; --i) if (contains(list[i], f.dx(p.x), f.dy(p.y))) return i;
    return -1;
  }

  handleAt(p, f) {
    const w = this.current();
    if (!w) return null;
    return handlesOf(w).find((h) => Math.abs(f.px(h.x) - p.x) <= HANDLE_PX + 2 && Math.abs(f.py(h.y) - p.y) <= HANDLE_PX + 2) || null;
  }

  // Pointer down on the histogram: true when a widget gesture starts.
  onDown(e, p, f) {
    const tf = this.tf();
    if (!tf) return false;
    const handle = this.handleAt(p, f);
    const start = { x: f.dx(p.x), y: f.dy(p.y) };
    if (handle) {
      this.begin({ mode: e.altKey ? 'soft' : 'resize', handle, start, p, f }, 'resize widget');
      return true;
    }
    // A drawing tool draws even over other widgets: the user chose it for that.
    const tool = this.app.tool;
    if (tool !== 'select') {
      this.drag = { mode: 'draw', shape: tool, start, p, f, tfId: tf.id, added: false, preview: null };
      return true;
    }
    const i = this.hit(p);
    if (i >= 0) {
      this.select(i);
      this.begin({ mode: e.altKey ? 'soft' : 'move', start, p, f }, e.altKey ? 'widget softness' : 'move widget');
      return true;
    }
    return false;
  }

  begin(d, label) {
    const tf = this.tf();
    this.drag = { ...d, tfId: tf.id, index: this.selected, orig: clone(this.current()) };
    this.label0 = label;
  }

  onMove(e, p) {
    const d = this.drag;
    if (!d) return false;
    const f = d.f;
    const x = f.dx(p.x);
    const y = f.dy(p.y);
    if (d.mode === 'draw') {
      if (!d.added && Math.abs(p.x - d.p.x) < MIN_DRAW_PX && Math.abs(p.y - d.p.y) < MIN_DRAW_PX) return true;
      const w = this.drawn(d, x, y);
      d.preview = w;
      this.placeNew(d, w);
      return true;
    }
    let w = clone(d.orig);
    if (d.mode === 'move') {
      w.centre[0] = tidy(d.orig.centre[0] + (x - d.start.x), f.sx);
      if (w.shape !== 'triangle') w.centre[1] = tidy(d.orig.centre[1] + (y - d.start.y), f.sy);
    } else if (d.mode === 'soft') {
      if (w.shape === 'gaussian') return true;
      w.softness = tidy(Math.min(1, Math.max(0, (d.orig.softness ?? 0.5) + (p.x - d.p.x) * SOFTNESS_PER_PIXEL)), 0.01);
    } else {
      w = this.resized(d, x, y);
    }
    this.replace(d, w);
    return true;
  }

  resized(d, x, y) {
    const w = clone(d.orig);
    const { sx, sy } = d.handle;
    const f = d.f;
    if (w.shape === 'triangle') {
      if (sx) w.half[0] = tidy(Math.max(f.sx, Math.abs(x - w.centre[0])), f.sx);
      if (sy) w.half[1] = tidy(Math.max(f.sy, y), f.sy);
      return w;
    }
    const k = extentOf(w);
    if (sx) w.half[0] = tidy(Math.max(f.sx, Math.abs(x - w.centre[0]) / k), f.sx);
    if (sy) w.half[1] = tidy(Math.max(f.sy, Math.abs(y - w.centre[1]) / k), f.sy);
    return w;
  }

  // The widget a draw gesture from d.start to (x, y) describes.
  drawn(d, x, y) {
    const f = d.f;
    const x0 = Math.min(d.start.x, x);
    const x1 = Math.max(d.start.x, x);
    const y0 = Math.min(d.start.y, y);
    const y1 = Math.max(d.start.y, y);
    const colour = rgbOf(PALETTE[this.widgets().length % PALETTE.length]);
    const w = { shape: d.shape, centre: [0, 0], half: [0, 0], colour, opacity: NEW_OPACITY, softness: 0.5 };
    if (d.shape === 'triangle') {
      w.centre = [tidy((x0 + x1) / 2, f.sx), 0];
      w.half = [tidy(Math.max(f.sx, (x1 - x0) / 2), f.sx), tidy(Math.max(f.sy, y1), f.sy)];
    } else {
      const k = extentOf(w);
      w.centre = [tidy((x0 + x1) / 2, f.sx), tidy((y0 + y1) / 2, f.sy)];
      w.half = [tidy(Math.max(f.sx, (x1 - x0) / (2 * k)), f.sx), tidy(Math.max(f.sy, (y1 - y0) / (2 * k)), f.sy)];
    }
    if (w.shape === 'gaussian') delete w.softness;
    return w;
  }

  // A draw gesture: the first move adds the widget (the drag's first, uncoalesced edit), the
  // rest replace it, so the whole gesture is one undo step.
  placeNew(d, w) {
    const doc = this.app.doc;
    const tfi = doc.tfs.findIndex((t) => t.id === d.tfId);
    if (tfi < 0) return;
    const list = doc.tfs[tfi].widgets;
    const edits = this.app.edits;
    if (!d.added) {
      d.added = true;
      d.index = list.length;
      edits.beginDrag(`add ${w.shape}`, 'widget-msg');
      edits.dragPatch(tfPatch(doc, d.tfId, [{ op: 'add', path: '/widgets/-', value: w }]));
      list.push(w);
      this.selected = d.index;
    } else {
      list[d.index] = w;
      edits.dragPatch(tfPatch(doc, d.tfId, [{ op: 'replace', path: `/widgets/${d.index}`, value: w }]));
    }
    this.app.localEdit();
  }

  // A move, resize or softness drag: local copy first, then the coalesced edit.
  replace(d, w) {
    const doc = this.app.doc;
    const tfi = doc.tfs.findIndex((t) => t.id === d.tfId);
    if (tfi < 0 || !doc.tfs[tfi].widgets[d.index]) return;
    const edits = this.app.edits;
    if (!d.begun) {
      d.begun = true;
      edits.beginDrag(this.label0, 'widget-msg');
    }
    doc.tfs[tfi].widgets[d.index] = w;
    edits.dragPatch(tfPatch(doc, d.tfId, [{ op: 'replace', path: `/widgets/${d.index}`, value: w }]));
    this.app.localEdit();
  }

  onUp() {
    const d = this.drag;
    if (!d) return false;
    this.drag = null;
    if (d.mode === 'draw' && d.added) this.app.setTool('select');
    if (d.begun || d.added) this.app.edits.endDrag();
    this.syncFields();
    this.view.draw();
    return true;
  }

  // Escape during a drag: the widget goes back to where it was (removed, if it was being drawn).
  cancel() {
    const d = this.drag;
    if (!d) return false;
    this.drag = null;
    const doc = this.app.doc;
    const edits = this.app.edits;
    if (d.mode === 'draw' && d.added) {
      edits.dragPatch(tfPatch(doc, d.tfId, [{ op: 'remove', path: `/widgets/${d.index}` }]));
      this.selected = -1;
    } else if (d.begun) {
      edits.dragPatch(tfPatch(doc, d.tfId, [{ op: 'replace', path: `/widgets/${d.index}`, value: d.orig }]));
    }
    if (d.begun || d.added) edits.endDrag();
    this.syncFields();
    this.view.draw();
    return true;
  }

  setMember(member, value, label) {
    const w = this.current();
    const tf = this.tf();
    if (!w || !tf) return;
    this.app.edits.patch(tfPatch(this.app.doc, tf.id, [{ op: 'replace', path: `/widgets/${this.selected}/${member}`, value }]), label, 'widget-msg');
  }

  sliderEdit(member, value) {
    const w = this.current();
    const tf = this.tf();
    if (!w || !tf) return;
    const edits = this.app.edits;
    if (!edits.dragging) edits.beginDrag(`widget ${member}`, 'widget-msg');
    w[member] = value;
    edits.dragPatch(tfPatch(this.app.doc, tf.id, [{ op: 'replace', path: `/widgets/${this.selected}/${member}`, value }]));
    this.app.localEdit();
  }

  // Keys on the histogram canvas: Delete/Backspace removes, arrows nudge one bin of the
  // widget TF's space (Shift: ten).
  onKey(e) {
    const w = this.current();
    const tf = this.tf();
    if (!w || !tf || !this.view.is2D) return;
    if (e.key === 'Delete' || e.key === 'Backspace') {
      e.preventDefault();
      const i = this.selected;
      this.selected = -1;
      this.app.edits.patch(tfPatch(this.app.doc, tf.id, [{ op: 'remove', path: `/widgets/${i}` }]), 'remove widget', 'widget-msg');
      this.syncFields();
      return;
    }
    const dirs = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    const dir = dirs[e.key];
    if (!dir) return;
    e.preventDefault();
    const axes = spaceOf(this.app.doc, tf.space).axes;
    const step = e.shiftKey ? 10 : 1;
    const centre = [...w.centre];
    for (let a = 0; a < 2; ++a) {
      if (!dir[a] || (a === 1 && w.shape === 'triangle')) continue;
      const bin = (axes[a].max - axes[a].min) / axes[a].bins;
      centre[a] = tidy(centre[a] + dir[a] * step * bin, bin);
    }
    w.centre = centre;
    this.app.localEdit();
    this.app.edits.patch(tfPatch(this.app.doc, tf.id, [{ op: 'replace', path: `/widgets/${this.selected}/centre`, value: centre }]), 'nudge widget', 'widget-msg');
  }
}
