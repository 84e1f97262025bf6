// SPDX-License-Identifier: MIT
// The toolbar and the side panel (docs/DESIGNER.md "Layout"): dataset, undo/redo, presets,
// save/export/load, output node, automatic boundary, estimator and info. Each control talks
// to one endpoint of docs/SERVER.md and shows its errors beside itself.
import { getJSON, postJSON, download, withToken } from './api.js';
import { showError, clearError } from './errors.js';
import { nodeIds, curveTf } from './doc.js';

function option(value, text, selected = false) {
  const o = document.createElement('option');
  o.value = value;
  o.textContent = text;
  o.selected = selected;
  return o;
}

function byId(id) {
  return document.getElementById(id);
}

export class Panels {
  constructor(app) {
    this.app = app;
    this.presets = [];
    this.methods = null;
    this.wireToolbar();
    this.wirePresets();
    this.wireTf();
    this.wireEstimator();
    this.wireTabs();
  }

  wireToolbar() {
    const app = this.app;
    byId('dataset').addEventListener('change', async (e) => {
      const path = e.target.value;
      try {
        const state = await postJSON('/api/open', { path });
        clearError('hist-msg', true);
        app.applyState(state);
      } catch (err) {
        showError('hist-msg', `open ${path}`, err);
        this.fillDatasets(app.datasets, app.datasetPath);
      }
    });
    byId('undo').addEventListener('click', () => app.undo());
    byId('redo').addEventListener('click', () => app.redo());
    byId('save').addEventListener('click', () => this.save());
    byId('export').addEventListener('click', async () => {
      // No node: the server exports the output when it is 1D, else the 1D curve (ParaView
      // presets are 1D; docs/SERVER.md).
      try {
        await download('/api/export/paraview', 'volsig.paraview.json');
        clearError('output-msg');
      } catch (err) {
        showError('output-msg', 'export', err);
      }
    });
    byId('load').addEventListener('change', async (e) => {
      const file = e.target.files[0];
      e.target.value = '';
      if (!file) return;
      let document;
      try {
        document = JSON.parse(await file.text());
      } catch (err) {
        showError('output-msg', `load ${file.name}`, new Error(`not valid JSON: ${err.message}`));
        return;
      }
      // A saved file carries its history; the document operation takes the document alone.
      if (document && typeof document === 'object') delete document.history;
      app.edits.submit({ op: 'replace', document, label: `load ${file.name}` }, 'output-msg', `load ${file.name}`).catch(() => {});
    });
    for (const id of ['step-prev', 'step-next']) {
      byId(id).addEventListener('click', () => app.setStep(app.step + (id === 'step-next' ? 1 : -1)));
    }
    byId('step').addEventListener('change', (e) => app.setStep(Number(e.target.value)));
  }

  async save() {
    const name = (this.app.datasetPath || 'document').split('/').pop();
    try {
      await download('/api/document/file', `${name}.tf.json`);
      clearError('output-msg');
    } catch (err) {
      showError('output-msg', 'save', err);
    }
  }

  fillDatasets(datasets, current) {
    const sel = byId('dataset');
    sel.replaceChildren(...datasets.map((d) => option(d.path, `${d.path} (${d.kind})`, d.path === current)));
    if (current && !datasets.some((d) => d.path === current)) sel.append(option(current, current, true));
  }

  updateUndo({ canUndo, canRedo, undoLabel, redoLabel }) {
    const undo = byId('undo');
    const redo = byId('redo');
    undo.disabled = !canUndo;
    redo.disabled = !canRedo;
    undo.title = canUndo ? `Undo ${undoLabel || 'the last edit'} (Ctrl+Z)` : 'Nothing to undo (Ctrl+Z)';
    redo.title = canRedo ? `Redo ${redoLabel || 'the next edit'} (Ctrl+Shift+Z)` : 'Nothing to redo (Ctrl+Shift+Z)';
  }

  // --- presets -----------------------------------------------------------------------
  wirePresets() {
    const button = byId('presets');
    const menu = byId('presets-menu');
    const close = () => {
      menu.hidden = true;
      button.setAttribute('aria-expanded', 'false');
    };
    button.addEventListener('click', () => {
      const open = menu.hidden;
      menu.hidden = !open;
      button.setAttribute('aria-expanded', String(open));
      if (open) menu.querySelector('button')?.focus();
    });
    menu.addEventListener('keydown', (e) => {
      if (e.key === 'Escape') {
        e.stopPropagation();
        close();
        button.focus();
      }
    });
    document.addEventListener('pointerdown', (e) => {
      if (!menu.hidden && !menu.contains(e.target) && e.target !== button) close();
    });
    byId('preset-save-form').addEventListener('submit', async (e) => {
      e.preventDefault();
      const name = byId('preset-name').value.trim();
      if (!name) return;
      try {
        await postJSON('/api/presets', { name });
        clearError('presets-msg');
        byId('preset-name').value = '';
        await this.loadPresets();
      } catch (err) {
        showError('presets-msg', `save preset ${name}`, err);
      }
    });
    this.closePresets = close;
  }

  async loadPresets() {
    try {
      this.presets = await getJSON('/api/presets');
      clearError('presets-msg');
    } catch (err) {
      showError('presets-msg', 'presets', err);
      return;
    }
    const list = byId('presets-list');
    list.replaceChildren();
    const groups = [['colour', 'Colour maps'], ['opacity', 'Opacity presets'], ['saved', 'Saved']];
    for (const [kind, title] of groups) {
      const items = this.presets.filter((p) => p.kind === kind);
      if (!items.length) continue;
      const h = document.createElement('h3');
      h.textContent = title;
      list.append(h);
      for (const p of items) {
        const b = document.createElement('button');
        b.type = 'button';
        b.className = 'preset-item';
        b.setAttribute('role', 'menuitem');
        b.dataset.name = p.name;
        b.title = p.description || p.name;
        const img = document.createElement('img');
        img.alt = '';
        img.src = withToken(`/api/presets/thumbnail?name=${encodeURIComponent(p.name)}`);
        const span = document.createElement('span');
        span.textContent = p.name;
        b.append(img, span);
        b.addEventListener('click', () => {
          this.closePresets();
          this.applyPreset(p);
        });
        list.append(b);
      }
    }
    const cm = byId('curve-colormap');
    const ab = byId('ab-colour');
    const colourMaps = this.presets.filter((p) => p.kind === 'colour');
    cm.replaceChildren(option('', 'apply…'), ...colourMaps.concat(this.presets.filter((p) => p.kind === 'opacity')).map((p) => option(p.name, p.name)));
    const keep = ab.value || 'cool-warm';
    ab.replaceChildren(...colourMaps.map((p) => option(p.name, p.name, p.name === keep)));
  }

  applyPreset(p) {
    const op = { op: 'preset', name: p.name, label: `preset ${p.name}` };
    if (p.kind !== 'saved') {
      const tf = curveTf(this.app.doc);
      if (!tf) {
        showError('presets-msg', `preset ${p.name}`, new Error('the document has no 1D curve TF to apply it to'));
        return;
      }
      op.tf = tf.id;
    }
    this.app.edits.submit(op, 'presets-msg', `preset ${p.name}`).catch(() => {});
  }

  // --- TFs & ensembles -----------------------------------------------------------------
  wireTf() {
    byId('output-node').addEventListener('change', (e) => {
      this.app.edits.submit({ op: 'output', node: e.target.value }, 'output-msg', 'output').catch(() => {});
    });
    byId('curve-colormap').addEventListener('change', (e) => {
      const name = e.target.value;
      e.target.value = '';
      const p = this.presets.find((q) => q.name === name);
      if (p) this.applyPreset(p);
    });
    byId('auto-boundary').addEventListener('click', () => {
      const op = {
        op: 'auto-boundary',
        emphasis: byId('ab-emphasis').value.trim(),
        dims: Number(byId('ab-dims').value),
        min_gradient: Number(byId('ab-min-gradient').value),
      };
      const colour = byId('ab-colour').value;
      if (colour) op.colour = colour;
      const button = byId('auto-boundary');
      button.disabled = true;
      this.app.edits.submit(op, 'ab-msg', 'auto boundary').catch(() => {}).finally(() => { button.disabled = false; });
    });
    byId('auto-arcs').addEventListener('click', () => {
      const button = byId('auto-arcs');
      button.disabled = true;
      this.app.edits.submit({ op: 'auto-arcs' }, 'arcs-msg', 'find arcs').catch(() => {}).finally(() => { button.disabled = false; });
    });
    byId('simplify').addEventListener('click', async () => {
      const button = byId('simplify');
      const path = byId('simplify-path').value.trim();
      const result = byId('simplify-result');
      button.disabled = true;
      result.textContent = 'simplifying…';
      try {
        const r = await postJSON('/api/simplify', { target: Number(byId('simplify-target').value), path });
        clearError('simplify-msg');
        // The list offers the new mesh before the result says it is done.
        this.app.datasets = await getJSON('/api/datasets');
        this.fillDatasets(this.app.datasets, this.app.datasetPath);
        result.textContent = `${r.path}: ${r.tets_before} → ${r.tets_after} tets in ${r.seconds.toFixed(1)} s; ` +
          `histogram L1 ${r.l1.toFixed(3)}, EMD ${r.emd.toFixed(4)}; arc samples ${r.feature_samples_before} → ` +
          `${r.feature_samples_after}; f error rms ${r.f_error_rms.toPrecision(3)}`;
      } catch (err) {
        result.textContent = '';
        showError('simplify-msg', 'simplify', err);
      } finally {
        button.disabled = false;
      }
    });
  }

  documentChanged(doc) {
    const sel = byId('output-node');
    const ids = nodeIds(doc);
    sel.replaceChildren(...ids.map((id) => option(id, id, id === doc.output)));
  }

  // --- estimator -----------------------------------------------------------------------
  wireEstimator() {
    byId('est-form').addEventListener('submit', async (e) => {
      e.preventDefault();
      const body = {
        gradient: byId('est-gradient').value || null,
        second: byId('est-second').value || undefined,
        neighbourhood: byId('est-neighbourhood').value,
        k: Number(byId('est-k').value),
        smooth: Number(byId('est-smooth').value),
        outlier: byId('est-outlier').value === '' ? null : Number(byId('est-outlier').value),
      };
      const button = byId('est-apply');
      button.disabled = true;
      this.app.render.markInput();
      try {
        const answer = await postJSON('/api/estimator', body);
        clearError('est-msg', true);
        this.fillEstimator(answer.estimator);
        this.app.estimatorChanged();
      } catch (err) {
        showError('est-msg', 'estimator', err);
      } finally {
        button.disabled = false;
      }
    });
  }

  async loadMethods() {
    try {
      this.methods = await getJSON('/api/methods');
    } catch (err) {
      showError('est-msg', 'methods', err);
    }
  }

  entries(category) {
    const c = (this.methods?.categories || []).find((x) => x.id === category);
    return c ? c.entries : [];
  }

  // Choices for the dataset's kind: grid estimators on grids, mesh ones on meshes.
  fillMethodChoices(isMesh) {
    const fits = (e) => !e.applies_to || e.applies_to === 'all' || e.applies_to === (isMesh ? 'meshes' : 'grids');
    const grad = byId('est-gradient');
    // null asks for the dataset's default estimator (prewitt on grids, knn-wls on meshes).
    grad.replaceChildren(option('', 'default'), ...this.entries('gradient').filter(fits).map((e) => option(e.name, e.name)));
    const second = byId('est-second');
    second.replaceChildren(...this.entries('second-derivative').filter(fits).map((e) => option(e.name, e.name)));
    const nb = byId('est-neighbourhood');
    nb.replaceChildren(...this.entries('neighbourhood').map((e) => option(e.name, e.name)));
    // k and the neighbourhood shape only mesh estimators; they stay editable (the server
    // keeps them for a mesh opened later) and say so.
    const note = isMesh ? '' : ' (used by mesh estimators only)';
    nb.title = `neighbours of a mesh sample${note}`;
    byId('est-k').title = `neighbours per sample${note}`;
  }

  fillEstimator(est) {
    if (!est) return;
    const set = (id, v) => {
      const el = byId(id);
      if (v === undefined) return;
      if (el.tagName === 'SELECT' && v !== null && ![...el.options].some((o) => o.value === String(v))) {
        el.append(option(String(v), String(v)));
      }
      el.value = v === null ? '' : String(v);
    };
    set('est-gradient', est.gradient);
    const auto = byId('est-gradient').options[0];
    if (auto && auto.value === '') auto.textContent = est.gradient_used ? `default (${est.gradient_used})` : 'default';
    set('est-second', est.second);
    set('est-neighbourhood', est.neighbourhood);
    set('est-k', est.k);
    set('est-smooth', typeof est.smooth === 'object' && est.smooth ? est.smooth.levels : est.smooth);
    set('est-outlier', est.outlier);
  }

  // How the last histogram's mesh fits went: k-NN fits widened to the mesh's ring
  // (ill-conditioned), and fits left to the pseudo-inverse (docs/DERIVATIVES.md).
  showFits(header) {
    const el = byId('est-fits');
    if (!el) return;
    const widened = Number(header.widened) || 0;
    const degenerate = Number(header.degenerate) || 0;
    const n = (v) => v.toLocaleString('en-US');
    const parts = [];
    if (widened) parts.push(`${n(widened)} ill-conditioned k-NN fits refitted on the mesh's 1- or 2-ring`);
    if (degenerate) parts.push(`${n(degenerate)} solved by pseudo-inverse`);
    el.textContent = parts.length ? `Last histogram: ${parts.join('; ')}.` : '';
  }

  // --- info ----------------------------------------------------------------------------
  async loadInfo() {
    let info;
    try {
      info = await getJSON('/api/info');
      clearError('est-msg');
    } catch (err) {
      showError('est-msg', 'info', err);
      return null;
    }
    return this.showInfo(info);
  }

  showInfo(info) {
    const body = byId('info-table').tBodies[0];
    const text = (v) => {
      if (Array.isArray(v)) return v.length > 12 ? `${v.slice(0, 12).map(text).join(', ')}, … (${v.length})` : v.map(text).join(', ');
      if (v && typeof v === 'object') return JSON.stringify(v);
      if (typeof v === 'number') return Number.isInteger(v) ? v.toLocaleString('en-US') : String(Number(v.toPrecision(6)));
      return String(v);
    };
    body.replaceChildren(...Object.entries(info).map(([k, v]) => {
      const tr = document.createElement('tr');
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = k;
      const td = document.createElement('td');
      td.textContent = text(v);
      tr.append(th, td);
      return tr;
    }));
    return info;
  }

  wireTabs() {
    const tabs = [...document.querySelectorAll('[role="tab"]')];
    const select = (tab) => {
      for (const t of tabs) {
        const on = t === tab;
        t.setAttribute('aria-selected', String(on));
        t.tabIndex = on ? 0 : -1;
        byId(t.getAttribute('aria-controls')).hidden = !on;
      }
    };
    tabs.forEach((t, i) => {
      t.addEventListener('click', () => select(t));
      t.addEventListener('keydown', (e) => {
        const d = { ArrowRight: 1, ArrowLeft: -1 }[e.key];
        if (!d) return;
        const next = tabs[(i + d + tabs.length) % tabs.length];
        select(next);
        next.focus();
      });
    });
  }
}
