// SPDX-License-Identifier: MIT
// The render view (docs/DESIGNER.md "Render view", docs/SERVER.md "Render request"): the
// server renders its own document; the page asks for preview JPEGs while anything is being
// dragged and a progressive frame (preview, then the full PNG) on release. Only frames of
// the newest request are drawn.
import { postBinary } from './api.js';
import { parseBinary, frameOf } from './binary.js';
import { showError, clearError } from './errors.js';

const DEFAULT_CAMERA = { azimuth: 30, elevation: 20, zoom: 1, pan: [0, 0] };
const DEG_PER_PIXEL = 0.4;
const ZOOM_PER_PIXEL = 0.01;
const ZOOM_PER_WHEEL_PIXEL = 0.0015;
const MAX_SIDE = 1024; // the largest frame asked for, in pixels per side
// Frames while dragging trace every n-th pixel (n = 2, 4 or 8), chosen as VTK's desired
// update rate does: coarser when the last one took the server longer than the budget,
// finer when it took much less, so a drag stays near one frame per pointer event.
const DRAG_FRAME_BUDGET_MS = 20;

export class RenderView {
  constructor(app) {
    this.app = app;
    this.canvas = document.getElementById('render-canvas');
    this.shading = document.getElementById('shading');
    this.stepLength = document.getElementById('step-length');
    this.readout = document.getElementById('frame-ms');
    this.camera = structuredClone(DEFAULT_CAMERA);
    this.latest = 0; // id of the newest render asked for
    this.sentAt = new Map(); // id → time of the input that caused it
    this.drawnFull = new Set();
    this.frames = 0;
    this.bitmap = null;
    this.drag = null;
    this.pendingQuality = null;
    this.inputTime = performance.now();
    this.dragSubsample = 4;
    app.socket.on('binary:frame', (parsed) => this.onFrame(frameOf(parsed)));
    this.shading.addEventListener('change', () => this.request('progressive'));
    this.stepLength.addEventListener('change', () => this.request('progressive'));
    new ResizeObserver(() => {
      this.paint();
      this.request('progressive');
    }).observe(this.canvas);
    const c = this.canvas;
    c.addEventListener('contextmenu', (e) => e.preventDefault());
    c.addEventListener('pointerdown', (e) => this.onDown(e));
    c.addEventListener('pointermove', (e) => this.onMove(e));
    c.addEventListener('pointerup', () => this.onUp());
    c.addEventListener('pointercancel', () => this.onUp());
    c.addEventListener('dblclick', () => {
      this.camera.pan = [0, 0];
      this.markInput();
      this.request('progressive');
    });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.markInput();
      this.camera.zoom = Math.min(50, Math.max(0.05, this.camera.zoom * Math.exp(-e.deltaY * ZOOM_PER_WHEEL_PIXEL)));
      this.request('preview');
      clearTimeout(this.wheelTimer);
      this.wheelTimer = setTimeout(() => this.request('progressive'), 200);
    }, { passive: false });
  }

  get dragging() {
    return this.drag !== null;
  }

  resetCamera() {
    this.camera = structuredClone(DEFAULT_CAMERA);
    this.markInput();
    this.request('progressive');
  }

  markInput() {
    this.inputTime = performance.now();
  }

  size() {
    const w = Math.max(16, Math.min(MAX_SIDE, Math.round(this.canvas.clientWidth)));
    const h = Math.max(16, Math.min(MAX_SIDE, Math.round(this.canvas.clientHeight)));
    return { w, h };
  }

  body(quality) {
    const { w, h } = this.size();
    const step = Number(this.stepLength.value);
    const body = {
      camera: { ...this.camera, pan: [...this.camera.pan], width: w, height: h, orthographic: false },
      quality,
      shading: this.shading.checked,
      node: '',
      step: this.app.step,
    };
    if (Number.isFinite(step) && step > 0) body.step_length = step;
    if (quality === 'preview') body.preview_subsample = this.dragSubsample;
    return body;
  }

  // Asks for a frame; several asks within one animation frame become one request (the
  // best quality asked wins).
  request(quality) {
    if (!this.app.started) return;
    const rank = { preview: 0, progressive: 1 };
    if (this.pendingQuality === null || rank[quality] > rank[this.pendingQuality]) this.pendingQuality = quality;
    if (this.rafPending) return;
    this.rafPending = true;
    requestAnimationFrame(() => {
      this.rafPending = false;
      const q = this.pendingQuality;
      this.pendingQuality = null;
      this.send(q);
    });
  }

  // The render a drag's edit carries (docs/SERVER.md "WebSocket"): the server renders
  // the edited document at once, without the round trip through the change push.
  dragFrame() {
    const id = this.app.socket.claimId();
    this.latest = id;
    this.sentAt.set(id, this.inputTime);
    return { ...this.body('preview'), id };
  }

  send(quality) {
    const body = this.body(quality);
    const at = this.inputTime;
    if (this.app.socket.open) {
      try {
        const id = this.app.socket.send({ type: 'render', ...body });
        this.latest = id;
        this.sentAt.set(id, at);
        return;
      } catch {
        // Closed between the check and the send: HTTP below.
      }
    }
    // Without the WebSocket: one full frame over HTTP (progressive is WebSocket only).
    body.quality = quality === 'preview' ? 'preview' : 'full';
    const id = `http-${performance.now()}`;
    this.latest = id;
    this.sentAt.set(id, at);
    postBinary('/api/render', body).then(
      ({ response, bytes }) => {
        let header;
        let blob;
        const headerText = response.headers.get('X-Volsig-Frame');
        const type = response.headers.get('Content-Type') || 'image/png';
        if (headerText) {
          header = JSON.parse(headerText);
          blob = new Blob([bytes], { type });
        } else {
          const f = frameOf(parseBinary(bytes));
          header = f;
          blob = f.blob;
        }
        this.onFrame({ ...header, id, blob });
      },
      (e) => showError('render-msg', 'render', e),
    );
  }

  fail(msg) {
    if (msg.id !== this.latest && !this.sentAt.has(msg.id)) return false;
    showError('render-msg', 'render', msg);
    return true;
  }

  async onFrame(frame) {
    if (frame.quality === 'preview' && Number.isFinite(frame.ms) && (this.dragging || this.app.edits.dragging)) {
      if (frame.ms > DRAG_FRAME_BUDGET_MS && this.dragSubsample < 8) this.dragSubsample *= 2;
      else if (frame.ms < DRAG_FRAME_BUDGET_MS / 4 && this.dragSubsample > 2) this.dragSubsample /= 2;
    }
    if (frame.id !== this.latest) return; // an older request's frame: a newer one is coming
    if (frame.quality === 'preview' && this.drawnFull.has(frame.id)) return;
    let bitmap;
    try {
      bitmap = await createImageBitmap(frame.blob);
    } catch (e) {
      showError('render-msg', 'render', new Error(`cannot decode the ${frame.format} frame: ${e.message}`));
      return;
    }
    if (frame.id !== this.latest) return;
    if (this.bitmap) this.bitmap.close();
    this.bitmap = bitmap;
    this.paint();
    clearError('render-msg');
    if (frame.quality === 'full') this.drawnFull.add(frame.id);
    this.frames += 1;
    const c = this.canvas;
    c.dataset.revision = String(frame.revision);
    c.dataset.quality = frame.quality;
    c.dataset.frames = String(this.frames);
    const since = this.sentAt.get(frame.id);
    const total = since === undefined ? NaN : performance.now() - since;
    this.readout.textContent = `${Number.isFinite(total) ? total.toFixed(0) : '–'} ms (server ${Number(frame.ms).toFixed(1)} ms, ${frame.quality} ${frame.width}×${frame.height})`;
    if (frame.quality === 'full') {
      for (const id of this.sentAt.keys()) if (id !== frame.id) this.sentAt.delete(id);
      this.app.fullFrameDrawn();
    }
  }

  paint() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr));
    const h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    }
    const ctx = c.getContext('2d');
    ctx.fillStyle = '#000000';
    ctx.fillRect(0, 0, w, h);
    if (!this.bitmap) return;
    // Frames are asked at the canvas's aspect; a stale one (after a resize) is letterboxed.
    const s = Math.min(w / this.bitmap.width, h / this.bitmap.height);
    const dw = this.bitmap.width * s;
    const dh = this.bitmap.height * s;
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(this.bitmap, (w - dw) / 2, (h - dh) / 2, dw, dh);
  }

  onDown(e) {
    this.canvas.focus();
    let mode = null;
    if (e.button === 0) mode = e.shiftKey ? 'pan' : 'orbit';
    else if (e.button === 1) mode = 'pan';
    else if (e.button === 2) mode = 'zoom';
    if (!mode) return;
    e.preventDefault();
    this.canvas.setPointerCapture(e.pointerId);
    this.drag = { mode, x: e.clientX, y: e.clientY, camera: structuredClone(this.camera), moved: false };
    this.canvas.style.cursor = 'grabbing';
  }

  onMove(e) {
    const d = this.drag;
    if (!d) return;
    const dx = e.clientX - d.x;
    const dy = e.clientY - d.y;
    if (!d.moved && Math.abs(dx) + Math.abs(dy) < 2) return;
    d.moved = true;
    this.markInput();
    const c = structuredClone(d.camera);
    if (d.mode === 'orbit') {
      c.azimuth = (((d.camera.azimuth - dx * DEG_PER_PIXEL) % 360) + 540) % 360 - 180;
      c.elevation = Math.max(-89, Math.min(89, d.camera.elevation + dy * DEG_PER_PIXEL));
    } else if (d.mode === 'zoom') {
      c.zoom = Math.min(50, Math.max(0.05, d.camera.zoom * Math.exp(-dy * ZOOM_PER_PIXEL)));
    } else {
      // pan is in bounding-sphere radii, divided by the zoom on the server (x right, y up);
      // dragging right moves the picture right, so the look-at point moves left.
      const half = Math.max(1, this.canvas.clientHeight / 2);
      c.pan = [d.camera.pan[0] - dx / half, d.camera.pan[1] + dy / half];
    }
    this.camera = c;
    this.request('preview');
  }

  onUp() {
    const d = this.drag;
    if (!d) return;
    this.drag = null;
    this.canvas.style.cursor = '';
    if (d.moved) this.request('progressive');
  }
}
