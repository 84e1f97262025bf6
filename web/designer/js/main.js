// SPDX-License-Identifier: MIT
// The designer page: one App holds the tab's copy of the document and wires the views to
// the server (docs/SERVER.md). Tabs stay in step through the WebSocket's `change` pushes:
// each replaces the local document, redraws and asks for a new frame. During a drag the
// local copy runs ahead of the server and is replaced once the drag's last edit is in.
import { getJSON } from './api.js';
import { Socket } from './socket.js';
import { Jobs } from './jobs.js';
import { Edits } from './edits.js';
import { HistogramView } from './histogram.js';
import { CurveEditor } from './curve.js';
import { RenderView } from './render.js';
import { Panels } from './panels.js';
import { showError, clearError } from './errors.js';
import { clone } from './doc.js';

class App {
  constructor() {
    this.doc = null; // the local copy, edited ahead of the server during drags
    this.serverDoc = null; // the newest document the server pushed
    this.revision = 0;
    this.undoState = { canUndo: false, canRedo: false, undoLabel: '', redoLabel: '' };
    this.datasets = [];
    this.datasetPath = '';
    this.info = null;
    this.steps = null; // time steps of the dataset
    this.step = 0;
    this.tool = 'select';
    this.started = false;
    this.histReady = false;
    this.frameReady = false;
    this.socket = new Socket();
    this.jobs = new Jobs(this);
    this.edits = new Edits(this);
    this.panels = new Panels(this);
    this.hist = new HistogramView(this);
    this.curve = new CurveEditor(this);
    this.render = new RenderView(this);
    this.connection = document.getElementById('connection');
    this.wireSocket();
    this.wireKeys();
    this.wireTools();
  }

  async start() {
    this.socket.connect();
    await this.panels.loadMethods();
    try {
      const state = await getJSON('/api/state');
      clearError('hist-msg');
      await this.applyState(state);
    } catch (e) {
      showError('hist-msg', 'loading the state', e);
    }
    this.panels.loadPresets();
  }

  // A whole state (GET /api/state, POST /api/open): dataset, document, estimator, info.
  async applyState(state) {
    this.datasets = state.datasets || this.datasets;
    if (typeof state.dataset === 'string') this.datasetPath = state.dataset;
    if (typeof state.steps === 'number') this.steps = state.steps;
    this.panels.fillDatasets(this.datasets, this.datasetPath);
    this.info = state.info ? this.panels.showInfo(state.info) : await this.panels.loadInfo();
    const isMesh = this.isMesh();
    this.panels.fillMethodChoices(isMesh);
    this.panels.fillEstimator(state.estimator);
    const steps = this.timeSteps();
    document.getElementById('step-group').hidden = steps <= 1;
    document.getElementById('step').max = String(Math.max(0, steps - 1));
    if (this.step >= steps) this.step = 0;
    this.hist.setSeries(steps > 1);
    this.applyDocumentState(state, 'state');
    this.started = true;
    this.hist.reset();
    this.curve.invalidateHistogram();
    this.render.request('progressive');
  }

  isMesh() {
    const kind = String(this.info?.kind || '');
    return kind !== '' && kind !== 'structured' && kind !== 'grid' && kind !== 'image';
  }

  timeSteps() {
    return Math.max(1, Number(this.steps ?? this.info?.time_steps) || 1);
  }

  // {document, revision, can_undo, can_redo, undo_label, redo_label} from HTTP or a push.
  applyDocumentState(s) {
    if (s.document) this.serverDoc = s.document;
    if (typeof s.revision === 'number') this.revision = s.revision;
    this.undoState = {
      canUndo: !!s.can_undo,
      canRedo: !!s.can_redo,
      undoLabel: s.undo_label || '',
      redoLabel: s.redo_label || '',
    };
    this.panels.updateUndo(this.undoState);
    document.getElementById('revision').textContent = `revision ${this.revision}`;
    if (!this.edits.dragging && this.serverDoc) this.adoptServerDoc();
  }

  adoptServerDoc() {
    this.doc = clone(this.serverDoc);
    this.documentChanged();
  }

  documentChanged() {
    this.panels.documentChanged(this.doc);
    this.hist.widgets.documentChanged();
    this.hist.draw();
    this.curve.documentChanged();
  }

  // A drag changed the local copy: redraw now; the frame follows the server's change.
  localEdit() {
    this.render.markInput();
    this.hist.draw();
    this.curve.draw();
    this.hist.widgets.syncFields();
  }

  dragStarted() {}

  dragFinished() {
    if (this.edits.dragging) return;
    if (this.serverDoc) this.adoptServerDoc();
    this.render.request('progressive');
  }

  wireSocket() {
    const s = this.socket;
    s.on('open', () => {
      this.connection.textContent = 'connected';
      this.connection.classList.remove('down');
      clearError('connection');
    });
    s.on('hello', async (msg) => {
      const first = !this.helloSeen;
      this.helloSeen = true;
      if (!this.started) return; // start() asks for everything once the state is in
      // After a reconnect the document may have moved on: read it again, then redo the
      // requests that the drop lost.
      if (msg.revision !== this.revision || msg.dataset !== this.datasetPath) {
        try {
          const state = await getJSON('/api/state');
          await this.applyState(state);
          return;
        } catch (e) {
          showError('hist-msg', 'loading the state', e);
        }
      }
      if (first) return;
      this.hist.requestNow();
      this.curve.invalidateHistogram();
      this.render.request('progressive');
    });
    s.on('close', ({ code, wasOpen }) => {
      this.connection.textContent = 'disconnected: reconnecting…';
      this.connection.classList.add('down');
      if (wasOpen) showError('connection', 'connection', new Error(`the WebSocket closed (code ${code}); reconnecting`));
    });
    s.on('change', (msg) => this.onChange(msg));
    s.on('error', (msg) => {
      if (this.jobs.fail(msg)) return;
      if (this.render.fail(msg)) return;
      showError(null, 'server', msg);
    });
  }

  onChange(msg) {
    this.applyDocumentState(msg);
    // A large document (a sampled 2D TF) is left out of the push: read it once.
    if (!msg.document && msg.kind !== 'dataset') this.fetchDocument(msg.revision);
    if (msg.kind === 'dataset') {
      getJSON('/api/state').then((state) => this.applyState(state), (e) => showError('hist-msg', 'loading the state', e));
      return;
    }
    if (msg.kind === 'estimator') this.estimatorChanged();
    // This tab's drag edits carry their own renders (Edits.pump): a request here would
    // only supersede them.
    if (this.edits.dragging && this.socket.open) return;
    this.render.request(this.edits.dragging || this.render.dragging ? 'preview' : 'progressive');
  }

  async fetchDocument(revision) {
    try {
      const state = await getJSON('/api/document');
      clearError('hist-msg');
      if (state.revision >= revision && state.revision >= this.revision) this.applyDocumentState(state);
    } catch (e) {
      showError('hist-msg', 'reading the document', e);
    }
  }

  estimatorChanged() {
    this.hist.requestNow();
    this.curve.invalidateHistogram();
    this.render.request('progressive');
  }

  histogramViewChanged() {
    this.curve.draw();
    this.curve.requestHistogram();
  }

  histogramDrawn() {
    this.histReady = true;
  }

  fullFrameDrawn() {
    this.frameReady = true;
  }

  get ready() {
    return this.histReady && this.frameReady;
  }

  setStep(step) {
    const s = Math.max(0, Math.min(this.timeSteps() - 1, Math.round(step) || 0));
    this.step = s;
    document.getElementById('step').value = String(s);
    this.hist.requestNow();
    this.curve.invalidateHistogram();
    this.render.request('progressive');
  }

  undo() {
    if (this.undoState.canUndo) this.edits.submit({ op: 'undo' }, null, 'undo').catch(() => {});
  }

  redo() {
    if (this.undoState.canRedo) this.edits.submit({ op: 'redo' }, null, 'redo').catch(() => {});
  }

  setTool(tool) {
    this.tool = tool;
    for (const b of document.querySelectorAll('.tool')) b.setAttribute('aria-pressed', String(b.id === `tool-${tool}`));
  }

  wireTools() {
    for (const b of document.querySelectorAll('.tool')) {
      b.addEventListener('click', () => this.setTool(b.id.replace('tool-', '')));
    }
  }

  wireKeys() {
    document.addEventListener('keydown', (e) => {
      const t = e.target;
      const typing = t instanceof HTMLInputElement && !['checkbox', 'range', 'color', 'file'].includes(t.type);
      const mod = e.ctrlKey || e.metaKey;
      const key = e.key.toLowerCase();
      if (mod && key === 's') {
        e.preventDefault();
        this.panels.save();
        return;
      }
      if (mod && !typing && ((key === 'z' && e.shiftKey) || key === 'y')) {
        e.preventDefault();
        this.redo();
        return;
      }
      if (mod && !typing && key === 'z') {
        e.preventDefault();
        this.undo();
        return;
      }
      if (e.key === 'Escape') {
        if (this.hist.cancelDrag() || this.curve.cancelDrag()) return;
        if (this.jobs.busy()) this.jobs.cancelAll();
        return;
      }
      if (!mod && !typing && key === 'r' && !(t instanceof HTMLSelectElement)) this.render.resetCamera();
    });
  }
}

const app = new App();
window.volsigDesigner = {
  get revision() {
    return app.revision;
  },
  get document() {
    return app.doc;
  },
  get ready() {
    return app.ready;
  },
  app,
};
app.start();
