// SPDX-License-Identifier: MIT
// Reading the volsig-tf document (docs/TF_FORMAT.md) and building the JSON Patches that edit
// it. Paths follow the arrays' current order, so each patch starts with a "test" of the
// node's id: an edit built on a copy that another tab has since reordered fails instead of
// changing the wrong node.

export function spaceOf(doc, id) {
  return (doc?.spaces || []).find((s) => s.id === id) || null;
}

export function quantitiesOf(space) {
  return space ? space.axes.map((a) => a.quantity).join('-') : '';
}

export function tfIndex(doc, id) {
  return (doc?.tfs || []).findIndex((t) => t.id === id);
}

// The 1D curve the editor works on: the TF `curve` (docs/SERVER.md's default document),
// else the first curve over a 1D value space.
export function curveTf(doc) {
  const tfs = doc?.tfs || [];
  const byId = tfs.find((t) => t.id === 'curve' && t.kind === 'curve');
  if (byId) return byId;
  return tfs.find((t) => t.kind === 'curve' && quantitiesOf(spaceOf(doc, t.space)) === 'value') || null;
}

// The widget TF drawn over a 2D histogram of `quantities` ("value-gradmag"): the default
// document's `widgets` / `widgets-d2`, else the first widget TF over a space of those axes.
const DEFAULT_WIDGET_TF = { 'value-gradmag': 'widgets', 'value-d2': 'widgets-d2' };

export function widgetTf(doc, quantities) {
  const tfs = (doc?.tfs || []).filter((t) => t.kind === 'widgets'
    && quantitiesOf(spaceOf(doc, t.space)) === quantities);
  return tfs.find((t) => t.id === DEFAULT_WIDGET_TF[quantities]) || tfs[0] || null;
}

// The ids `output` may name: TFs, ensembles and the timeline when there is one.
export function nodeIds(doc) {
  const ids = [...(doc?.tfs || []).map((t) => t.id), ...(doc?.ensembles || []).map((e) => e.id)];
  if (doc?.timeline) ids.push('timeline');
  return ids;
}

function guard(doc, tfId) {
  const i = tfIndex(doc, tfId);
  if (i < 0) throw new Error(`the document has no TF '${tfId}'`);
  return { i, test: { op: 'test', path: `/tfs/${i}/id`, value: tfId } };
}

// One operation `op` on member `member` of TF `tfId` (a path below /tfs/i).
export function tfPatch(doc, tfId, ops) {
  const { i, test } = guard(doc, tfId);
  return [test, ...ops.map((o) => ({ ...o, path: `/tfs/${i}${o.path}` }))];
}

// Piecewise-linear lookup of a curve's list ([x, ...channels]) at x, constant beyond the
// ends, as docs/TF_FORMAT.md defines a curve.
export function lookup(points, x, channels) {
  if (!points.length) return new Array(channels).fill(0);
  if (x <= points[0][0]) return points[0].slice(1, 1 + channels);
  const last = points[points.length - 1];
  if (x >= last[0]) return last.slice(1, 1 + channels);
  let k = 0;
  while (k + 1 < points.length && points[k + 1][0] < x) ++k;
  const a = points[k];
  const b = points[k + 1];
  const t = b[0] > a[0] ? (x - a[0]) / (b[0] - a[0]) : 1;
  const out = [];
  for (let c = 1; c <= channels; ++c) out.push(a[c] + t * (b[c] - a[c]));
  return out;
}

// Index after the points with x' ≤ x: where a new point goes so the list stays sorted
// (the rule of tf::patch::add_opacity_point).
export function insertionIndex(points, x) {
  let i = 0;
  while (i < points.length && points[i][0] <= x) ++i;
  return i;
}

export function clone(v) {
  return JSON.parse(JSON.stringify(v));
}

// Rounds a number for a document: enough digits for the value's scale, no float noise.
export function tidy(v, scale = 1) {
  const digits = Math.max(0, 4 - Math.floor(Math.log10(Math.max(Math.abs(scale), 1e-12))));
  return Number(v.toFixed(Math.min(12, digits)));
}
