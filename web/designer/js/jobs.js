// SPDX-License-Identifier: MIT
// Histogram requests (docs/SERVER.md "Histogram request") computed in the background with
// progress and cancellation. Each caller has a slot; a newer request in a slot cancels the
// older one, whose answer is then ignored. The old histogram stays on screen meanwhile.
import { postBinary, ApiError } from './api.js';
import { parseBinary, histogramOf } from './binary.js';

export class Superseded extends Error {}

export class Jobs {
  constructor(app) {
    this.app = app;
    this.slots = new Map(); // slot → {id, resolve, reject, label, fraction}
    this.progress = document.getElementById('progress');
    this.label = document.getElementById('job-label');
    this.cancelButton = document.getElementById('cancel');
    this.estimator = null; // the estimator's own progress, when the server reports it
    // Ids we cancelled: the job may have ended meanwhile, and the server's "no histogram
    // with this id" for the cancel is then expected, not an error to show.
    this.cancelled = new Set();
    this.cancelButton.addEventListener('click', () => this.cancelAll());
    const { socket } = app;
    socket.on('binary:histogram', (parsed) => this.answer(parsed));
    socket.on('progress', (msg) => this.onProgress(msg));
    socket.on('cancelled', (msg) => {
      this.cancelled.delete(msg.id);
      this.finish(msg.id, null, new Superseded('cancelled'));
    });
    socket.on('close', () => {
      for (const [slot, job] of this.slots) {
        this.slots.delete(slot);
        job.reject(new ApiError('the connection dropped during the histogram; it is asked again on reconnect'));
      }
      this.estimator = null;
      this.update();
    });
  }

  busy() {
    return this.slots.size > 0;
  }

  histogram(slot, request, label) {
    const old = this.slots.get(slot);
    if (old) {
      this.slots.delete(slot);
      if (old.id !== null) this.trySend({ type: 'cancel', id: old.id });
      old.reject(new Superseded('superseded'));
    }
    return new Promise((resolve, reject) => {
      const job = { id: null, resolve, reject, label, fraction: 0, stage: 'queued' };
      this.slots.set(slot, job);
      this.update();
      if (this.app.socket.open) {
        try {
          job.id = this.app.socket.send({ type: 'histogram', ...request });
          return;
        } catch {
          // Fell closed between the check and the send: HTTP below.
        }
      }
      postBinary('/api/histogram', request).then(
        ({ bytes }) => {
          if (this.slots.get(slot) !== job) return;
          this.slots.delete(slot);
          this.update();
          resolve(histogramOf(parseBinary(bytes)));
        },
        (e) => {
          if (this.slots.get(slot) !== job) return;
          this.slots.delete(slot);
          this.update();
          reject(e);
        },
      );
    });
  }

  slotOf(id) {
    for (const [slot, job] of this.slots) if (job.id === id) return slot;
    return null;
  }

  answer(parsed) {
    let hist;
    try {
      hist = histogramOf(parsed);
    } catch (e) {
      this.finish(parsed.header.id, null, new ApiError(e.message));
      return;
    }
    this.app.panels?.showFits(parsed.header);
    this.finish(parsed.header.id, hist, null);
  }

  // An `error` message for one of our ids; true when it was ours.
  fail(msg) {
    if (this.cancelled.delete(msg.id)) return true;
    if (this.slotOf(msg.id) === null) return false;
    this.finish(msg.id, null, new ApiError(msg.error, msg.field));
    return true;
  }

  finish(id, hist, error) {
    const slot = this.slotOf(id);
    if (slot === null) return;
    const job = this.slots.get(slot);
    this.slots.delete(slot);
    this.update();
    if (error) job.reject(error);
    else job.resolve(hist);
  }

  onProgress(msg) {
    if (msg.id === 'estimator') {
      this.estimator = msg.fraction >= 1 ? null : msg;
      this.update();
      return;
    }
    const slot = this.slotOf(msg.id);
    if (slot === null) return;
    const job = this.slots.get(slot);
    job.fraction = msg.fraction;
    job.stage = msg.stage;
    this.update();
  }

  trySend(msg) {
    if (msg.type === 'cancel') {
      this.cancelled.add(msg.id);
      if (this.cancelled.size > 256) this.cancelled.delete(this.cancelled.values().next().value);
    }
    try {
      this.app.socket.sendRaw(msg);
    } catch {
      // Not connected: nothing is running on the server for this tab any more.
    }
  }

  cancelAll() {
    for (const [slot, job] of this.slots) {
      if (job.id !== null) this.trySend({ type: 'cancel', id: job.id });
      else {
        this.slots.delete(slot);
        job.reject(new Superseded('cancelled'));
      }
    }
    this.update();
  }

  update() {
    const jobs = [...this.slots.values()];
    const running = jobs.length > 0;
    const shown = running || this.estimator;
    this.progress.hidden = !shown;
    this.cancelButton.disabled = !running;
    if (!shown) {
      this.label.textContent = '';
      this.progress.value = 0;
      return;
    }
    if (running) {
      const f = jobs.reduce((s, j) => s + (j.fraction || 0), 0) / jobs.length;
      this.progress.value = f;
      this.label.textContent = `${jobs.map((j) => j.label).join(', ')}: ${jobs[0].stage}`;
    } else {
      this.progress.value = this.estimator.fraction || 0;
      this.label.textContent = `estimator: ${this.estimator.stage}`;
    }
  }
}
