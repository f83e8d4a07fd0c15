// Connection to the safefall server: HTTP helpers and one WebSocket with automatic reconnect.
//
// Reads: the server's WebSocket messages (`hello`, `state`, `event`, `reply`, docs/api.md).
// Writes: WebSocket requests `{"id", "op", ...}`; each returns a Promise of the reply's `result`
//   (rejected with an Error carrying the API error's `code`, `message`, `field`).
// Parameters: ConnectionConfig below (backoff, request timeout, stream rate).
//
// Emits (via on(name, fn)): 'open' (hello message + newServer: the hello's server_id differs from
// the last one, i.e. a new server process, not just a new connection), 'close', 'state'
// (snapshot), 'event' (event message), 'status' ({connected, attempt, nextRetry_s}).

export const ConnectionConfig = {
  initialBackoff_s: 0.25,
  maxBackoff_s: 3.0,
  requestTimeout_s: 10.0,
  streamRate_hz: 30,
};

export class ApiError extends Error {
  constructor(error) {
    super(`${error?.code ?? 'error'}: ${error?.message ?? 'request failed'}`);
    this.code = error?.code;
    this.field = error?.field;
    this.apiMessage = error?.message;
  }
}

// GET/PUT/POST JSON over HTTP; throws ApiError on an API error body, Error on network failure.
export async function httpJson(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  const text = await response.text();
  let json = null;
  try {
    json = text ? JSON.parse(text) : null;
  } catch {
    throw new Error(`${method} ${path}: HTTP ${response.status}, not JSON`);
  }
  if (!response.ok) throw new ApiError(json?.error ?? { code: `http_${response.status}`, message: text });
  return json;
}

export class Connection {
  constructor(config = ConnectionConfig) {
    this.config_ = { ...ConnectionConfig, ...config };
    this.ws_ = null;
    this.nextId_ = 1;
    this.pending_ = new Map();  // id → {resolve, reject, timer}
    this.handlers_ = new Map();
    this.attempt_ = 0;
    this.connected = false;
    this.sessionId = null;   // this connection's id (new on every connection)
    this.serverId = null;    // the server process's id (new on a restart)
    this.hello = null;
    this.retryTimer_ = null;
    this.token_ = new URLSearchParams(location.search).get('token');
  }

  on(name, fn) {
    if (!this.handlers_.has(name)) this.handlers_.set(name, []);
    this.handlers_.get(name).push(fn);
  }

  emit_(name, arg) {
    for (const fn of this.handlers_.get(name) ?? []) {
      try {
        fn(arg);
      } catch (e) {
        // A broken handler must not kill the stream; show it where users look (the page).
        console.warn(`handler for ${name} failed:`, e);
        this.emit_('handler_error', e);
      }
    }
  }

  url_() {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const query = this.token_ ? `?token=${encodeURIComponent(this.token_)}` : '';
    return `${proto}//${location.host}/api/v1/ws${query}`;
  }

  start() {
    this.connect_();
  }

  // Closes the current connection (it reconnects by itself): what a network drop does.
  drop() {
    this.ws_?.close();
  }

  connect_() {
    clearTimeout(this.retryTimer_);
    let ws;
    try {
      ws = new WebSocket(this.url_());
    } catch (e) {
      this.scheduleRetry_();
      return;
    }
    this.ws_ = ws;
    ws.onopen = () => {
      this.send_({ op: 'subscribe', rate_hz: this.config_.streamRate_hz }).catch(() => {});
    };
    ws.onmessage = (ev) => this.onMessage_(ev.data);
    ws.onclose = () => {
      if (this.ws_ !== ws) return;
      this.ws_ = null;
      const wasConnected = this.connected;
      this.connected = false;
      for (const [, p] of this.pending_) {
        clearTimeout(p.timer);
        p.reject(new Error('connection closed'));
      }
      this.pending_.clear();
      if (wasConnected) this.emit_('close');
      this.scheduleRetry_();
    };
    ws.onerror = () => {};  // onclose follows and handles it
  }

  scheduleRetry_() {
    const backoff_s = Math.min(this.config_.maxBackoff_s, this.config_.initialBackoff_s * 2 ** this.attempt_);
    this.attempt_ += 1;
    this.emit_('status', { connected: false, attempt: this.attempt_, nextRetry_s: backoff_s });
    this.retryTimer_ = setTimeout(() => this.connect_(), backoff_s * 1000);
  }

  onMessage_(data) {
    if (typeof data !== 'string') return;  // no binary frames in API v1
    let msg;
    try {
      msg = JSON.parse(data);
    } catch {
      return;
    }
    switch (msg.type) {
      case 'hello': {
        const newServer = this.serverId !== null && msg.server_id !== this.serverId;
        this.sessionId = msg.session_id ?? null;
        this.serverId = msg.server_id ?? null;
        this.hello = msg;
        this.connected = true;
        this.attempt_ = 0;
        this.emit_('status', { connected: true, attempt: 0 });
        this.emit_('open', { ...msg, newServer });
        break;
      }
      case 'state':
        this.emit_('state', msg);
        break;
      case 'event':
        this.emit_('event', msg);
        break;
      case 'reply': {
        const p = this.pending_.get(msg.id);
        if (!p) return;
        this.pending_.delete(msg.id);
        clearTimeout(p.timer);
        if (msg.ok) p.resolve(msg.result);
        else p.reject(new ApiError(msg.error));
        break;
      }
      default:
        break;
    }
  }

  send_(request, timeout_s = this.config_.requestTimeout_s) {
    return new Promise((resolve, reject) => {
      const ws = this.ws_;
      if (!ws || ws.readyState !== WebSocket.OPEN) {
        reject(new Error('not connected to the server'));
        return;
      }
      const id = this.nextId_++;
      const timer = setTimeout(() => {
        this.pending_.delete(id);
        reject(new Error(`no reply to ${request.op} within ${timeout_s} s`));
      }, timeout_s * 1000);
      this.pending_.set(id, { resolve, reject, timer });
      ws.send(JSON.stringify({ id, ...request }));
    });
  }

  // Sends one API op, e.g. request('push', {heading_deg: 0, force_N: 20, duration_s: 0.3}).
  request(op, fields = {}, timeout_s = undefined) {
    return this.send_({ op, ...fields }, timeout_s);
  }
}
