// SPDX-License-Identifier: MIT
// Document operations (docs/SERVER.md "Document operations"): one-shot edits, and drags.
// A drag sends its edits with one label; the first goes without "merge" and the rest with
// "merge": true, so the server joins them into one undo step. At most one edit
// of a drag is in flight: a newer one replaces the one waiting (each carries absolute
// values, so skipping intermediate ones loses nothing).
import { postJSON } from './api.js';
import { showError, clearError } from './errors.js';

const WS_EDIT_LIMIT = 900 * 1024; // bytes of JSON, under the server's 1 MiB message cap

export class Edits {
  constructor(app) {
    this.app = app;
    this.drag = null;
  }

  transport(op) {
    const { socket } = this.app;
    // WebSocket messages are capped at 1 MiB (docs/SERVER.md "Sizes"); a large document
    // (a loaded file with sampled TFs) goes over HTTP, which takes 8 MiB.
    const small = op.op !== 'replace' || JSON.stringify(op).length < WS_EDIT_LIMIT;
    if (socket.open && small) return socket.call({ type: 'edit', ...op });
    // Without the WebSocket the HTTP answer carries the document; no change push comes.
    return postJSON('/api/document', op).then((state) => {
      this.app.applyDocumentState(state, op.label || op.op);
      return { revision: state.revision };
    });
  }

  // One operation; errors are shown in `where` (a .msg id) and rethrown.
  async submit(op, where, context) {
    this.app.render.markInput();
    try {
      const ack = await this.transport(op);
      clearError(where, true);
      return ack;
    } catch (e) {
      showError(where, context || op.label || op.op, e);
      throw e;
    }
  }

  // A patch from a control: submit without an unhandled rejection.
  patch(patch, label, where) {
    this.submit({ op: 'patch', patch, label }, where, label).catch(() => {});
  }

  get dragging() {
    return this.drag !== null;
  }

  beginDrag(label, where) {
    this.drag = { label, where, first: true, inflight: false, pending: null, ended: false, failed: false };
    this.app.dragStarted();
  }

  // The newest patch of the drag; sent when the previous one is answered.
  dragPatch(patch) {
    const d = this.drag;
    if (!d || d.failed) return;
    d.pending = patch;
    this.pump(d);
  }

  endDrag() {
    const d = this.drag;
    if (!d) return;
    d.ended = true;
    this.settle(d);
  }

  pump(d) {
    if (d.inflight || !d.pending) return;
    const patch = d.pending;
    d.pending = null;
    d.inflight = true;
    const op = { op: 'patch', patch, label: d.label };
    if (!d.first) op.merge = true;
    if (this.app.socket.open) op.render = this.app.render.dragFrame();
    d.first = false;
    this.transport(op).then(
      () => clearError(d.where, true),
      (e) => {
        d.failed = true;
        d.pending = null;
        showError(d.where, d.label, e);
      },
    ).finally(() => {
      d.inflight = false;
      this.pump(d);
      this.settle(d);
    });
  }

  // A drag is over once released and nothing of it is waiting or in flight; the local copy
  // then gives way to the server's document.
  settle(d) {
    if (!d.ended || d.inflight || d.pending) return;
    if (this.drag === d) this.drag = null;
    this.app.dragFinished();
  }
}
