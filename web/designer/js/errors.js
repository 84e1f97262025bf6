// SPDX-License-Identifier: MIT
// Errors are never silent (docs/DESIGNER.md "Feedback"): each is written beside the control
// that caused it (a .msg element) and into the #error bar, with the field path the server
// named. A later success of the same source clears both.

let barOwner = null;

function describe(err) {
  if (err && typeof err.describe === 'function') return err.describe();
  if (err && typeof err.error === 'string') return err.field ? `${err.field}: ${err.error}` : err.error;
  return String(err?.message || err);
}

// `where`: the id of a .msg element near the cause; `context`: what was being done.
export function showError(where, context, err) {
  const text = `${context}: ${describe(err)}`;
  const near = where && document.getElementById(where);
  if (near) near.textContent = text;
  document.getElementById('error').textContent = text;
  barOwner = where || null;
  console.warn(`[volsig] ${text}`);
}

// A success of `where`: its message goes; so does the bar's when `where` put it there, or
// when `userAction` is set (a later operation the user asked for succeeded).
export function clearError(where, userAction = false) {
  const near = where && document.getElementById(where);
  if (near) near.textContent = '';
  if (barOwner === where || userAction) {
    document.getElementById('error').textContent = '';
    barOwner = null;
  }
}

export function clearAllErrors() {
  document.getElementById('error').textContent = '';
  for (const m of document.querySelectorAll('.msg')) m.textContent = '';
  barOwner = null;
}
