// The live snapshots: a short buffer of recent `state` messages and the pose drawn between two of
// them (interpolated, a little behind real time, never blended across a reset).
//
// Reads: snapshots (time_s, bodies, com). Writes: nothing. Parameters: LiveStreamConfig below.

import { interpolateBodies } from './trials.js';

export const LiveStreamConfig = {
  maxInterpolationDelay_ms: 120,
  snapshotBufferSize: 12,
};

export class LiveStream {
  constructor(config = LiveStreamConfig) {
    this.config_ = { ...LiveStreamConfig, ...config };
    this.buffer_ = [];   // [{at_ms, s}]
    this.interval_ms = 33;
    this.latest = null;
  }

  clear() {
    this.buffer_ = [];
  }

  add(s, now_ms) {
    const prev = this.buffer_[this.buffer_.length - 1];
    if (prev) this.interval_ms = 0.9 * this.interval_ms + 0.1 * Math.min(500, now_ms - prev.at_ms);
    // A reset (time went back): drop the snapshots before it, nothing blends across.
    if (prev && Number.isFinite(s.time_s) && s.time_s < prev.s.time_s) this.buffer_ = [];
    this.buffer_.push({ at_ms: now_ms, s });
    if (this.buffer_.length > this.config_.snapshotBufferSize) this.buffer_.shift();
    this.latest = s;
  }

  // The snapshot to draw at now_ms (interpolated between two), or null.
  at(now_ms) {
    const buf = this.buffer_;
    if (!buf.length) return null;
    const delay = Math.min(this.config_.maxInterpolationDelay_ms, 1.2 * this.interval_ms);
    const t = now_ms - delay;
    let i = buf.length - 1;
    while (i > 0 && buf[i - 1].at_ms > t) i--;
    if (i === 0 || buf[i].at_ms <= t) return buf[Math.max(0, i)].s;
    const a = buf[i - 1], b = buf[i];
    const f = Math.max(0, Math.min(1, (t - a.at_ms) / Math.max(1, b.at_ms - a.at_ms)));
    const s = { ...b.s, bodies: interpolateBodies(a.s.bodies, b.s.bodies, f) };
    if (Array.isArray(a.s.com) && Array.isArray(b.s.com)) s.com = a.s.com.map((v, k) => v + (b.s.com[k] - v) * f);
    return s;
  }
}
