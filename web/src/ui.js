// Shared page helpers of the panels: element lookup, toasts (the page's only error channel:
// nothing needs the developer console) and one API op with its error shown as a toast.
//
// Reads: nothing. Writes: #toasts. Parameters: UiConfig below.

export const UiConfig = {
  toastTime_s: 5,
  maxToasts: 4,
};

export const $ = (id) => document.getElementById(id);

export class Ui {
  constructor(conn, config = UiConfig) {
    this.config_ = { ...UiConfig, ...config };
    this.conn = conn;
    this.errors = [];   // error toasts shown (read by the browser tests)
    this.notes = [];    // info toasts shown
  }

  toast(message, kind = 'error') {
    const d = document.createElement('div');
    d.className = `toast ${kind === 'info' ? 'info' : ''}`;
    d.textContent = message;
    $('toasts').appendChild(d);
    while ($('toasts').children.length > this.config_.maxToasts) $('toasts').firstChild.remove();
    setTimeout(() => d.remove(), this.config_.toastTime_s * 1000);
    (kind === 'info' ? this.notes : this.errors).push(message);
  }

  // Sends one op; shows okMessage (text or fn(result)) or the error; resolves with the result or null.
  async op(name, fields, okMessage, timeout_s) {
    try {
      const r = await this.conn.request(name, fields, timeout_s);
      if (okMessage) this.toast(typeof okMessage === 'function' ? okMessage(r) : okMessage, 'info');
      return r;
    } catch (e) {
      this.toast(`${name}: ${e.apiMessage ?? e.message}`);
      return null;
    }
  }
}
