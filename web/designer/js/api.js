// SPDX-License-Identifier: MIT
// HTTP access to the designer's server (docs/SERVER.md): the token, JSON requests and
// downloads. Every error body is {"error", "field"}; it becomes an ApiError so the caller
// can show it beside the control that caused it.

const TOKEN_KEY = 'volsig-token';

// The page is opened as /?token=T. The token is kept in sessionStorage so a reload without
// the query (or a link that drops it) still authenticates this tab.
export function readToken() {
  const fromQuery = new URLSearchParams(location.search).get('token');
  if (fromQuery) {
    sessionStorage.setItem(TOKEN_KEY, fromQuery);
    return fromQuery;
  }
  return sessionStorage.getItem(TOKEN_KEY) || '';
}

export const token = readToken();

export class ApiError extends Error {
  constructor(message, field = '', status = 0) {
    super(message);
    this.field = field || '';
    this.status = status;
  }
  describe() {
    return this.field ? `${this.field}: ${this.message}` : this.message;
  }
}

function headers(extra = {}) {
  const h = { ...extra };
  if (token) h.Authorization = `Bearer ${token}`;
  return h;
}

async function errorOf(response) {
  let body = null;
  try {
    body = await response.json();
  } catch {
    // Not JSON (a proxy's page, a truncated answer): the status line is all there is.
  }
  if (body && typeof body.error === 'string') return new ApiError(body.error, body.field, response.status);
  return new ApiError(`HTTP ${response.status} ${response.statusText}`, '', response.status);
}

export async function request(method, path, body) {
  const init = { method, headers: headers() };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (e) {
    throw new ApiError(`cannot reach the server (${e.message})`);
  }
  if (!response.ok) throw await errorOf(response);
  return response;
}

export async function getJSON(path) {
  return (await request('GET', path)).json();
}

export async function postJSON(path, body) {
  return (await request('POST', path, body)).json();
}

export async function postBinary(path, body) {
  const response = await request('POST', path, body);
  return { response, bytes: await response.arrayBuffer() };
}

// Downloads through fetch so the bearer token goes along, then saves the blob under the
// name the server's Content-Disposition gives (or `fallback`).
export async function download(path, fallback) {
  const response = await request('GET', path);
  const blob = await response.blob();
  const disposition = response.headers.get('Content-Disposition') || '';
  const match = /filename\*?=(?:UTF-8'')?"?([^";]+)"?/i.exec(disposition);
  const name = match ? decodeURIComponent(match[1]) : fallback;
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
  return name;
}

// For <img> sources, which cannot carry a header: the token goes in the query.
export function withToken(path) {
  const sep = path.includes('?') ? '&' : '?';
  return token ? `${path}${sep}token=${encodeURIComponent(token)}` : path;
}
