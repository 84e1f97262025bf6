// SPDX-License-Identifier: MIT
// The tab's one WebSocket (/api/ws, docs/SERVER.md): numbered requests, the server's pushes
// and binary answers, and reconnection when it drops (the drop is shown, never silent).
import { token, ApiError } from './api.js';
import { parseBinary } from './binary.js';

const RETRY_MIN_MS = 500;
const RETRY_MAX_MS = 8000;

export class Socket {
  constructor() {
    this.ws = null;
    this.nextId = 1;
    this.pending = new Map(); // id → {resolve, reject} for edits awaiting their ack
    this.handlers = new Map(); // message type → [fn]
    this.retryMs = RETRY_MIN_MS;
    this.open = false;
  }

  on(type, fn) {
    if (!this.handlers.has(type)) this.handlers.set(type, []);
    this.handlers.get(type).push(fn);
  }

  emit(type, ...args) {
    for (const fn of this.handlers.get(type) || []) fn(...args);
  }

  connect() {
    const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const url = `${scheme}//${location.host}/api/ws?token=${encodeURIComponent(token)}`;
    const ws = new WebSocket(url);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      this.open = true;
      this.retryMs = RETRY_MIN_MS;
      this.emit('open');
    };
    ws.onmessage = (event) => this.receive(event.data);
    ws.onclose = (event) => {
      const wasOpen = this.open;
      this.open = false;
      // Requests in flight will never be answered on this connection.
      for (const [, p] of this.pending) p.reject(new ApiError('the connection to the server dropped'));
      this.pending.clear();
      this.emit('close', { code: event.code, reason: event.reason, wasOpen });
      setTimeout(() => this.connect(), this.retryMs);
      this.retryMs = Math.min(RETRY_MAX_MS, this.retryMs * 2);
    };
  }

  receive(data) {
    if (typeof data !== 'string') {
      let parsed;
      try {
        parsed = parseBinary(data);
      } catch (e) {
        this.emit('error', { error: `unreadable binary message: ${e.message}`, field: '' });
        return;
      }
      this.emit(`binary:${parsed.header.type}`, parsed);
      return;
    }
    let msg;
    try {
      msg = JSON.parse(data);
    } catch {
      this.emit('error', { error: 'unreadable message from the server', field: '' });
      return;
    }
    const waiting = msg.id !== undefined ? this.pending.get(msg.id) : undefined;
    if (msg.type === 'ack' && waiting) {
      this.pending.delete(msg.id);
      waiting.resolve(msg);
      return;
    }
    if (msg.type === 'error' && waiting) {
      this.pending.delete(msg.id);
      waiting.reject(new ApiError(msg.error, msg.field));
      return;
    }
    this.emit(msg.type, msg);
  }

  // An id for a message that travels inside another (a drag edit's render).
  claimId() {
    return this.nextId++;
  }

  // Sends a message and returns its id.
  send(message) {
    const id = this.nextId++;
    if (!this.open) throw new ApiError('not connected to the server');
    this.ws.send(JSON.stringify({ ...message, id }));
    return id;
  }

  // Sends a message as it is, its id included (a `cancel` names the histogram's id).
  sendRaw(message) {
    if (!this.open) throw new ApiError('not connected to the server');
    this.ws.send(JSON.stringify(message));
  }

  // Sends a message answered by an ack (edits): resolves with the ack, rejects with the
  // server's error for it.
  call(message) {
    return new Promise((resolve, reject) => {
      let id;
      try {
        id = this.send(message);
      } catch (e) {
        reject(e);
        return;
      }
      this.pending.set(id, { resolve, reject });
    });
  }
}
