// What a trial was and what it gave, as one flat record: the trials table, its JSON and CSV
// export and the per-trial CSV header all use these fields, so they always agree.
//
// Reads: a trial result or summary (GET /api/v1/trials[/{id}]): outcome fields and `request`
//   {pose, push {kind?, heading_deg, force_N, duration_s, release_on_trigger, speed_mps?,
//   stroke_m?}, controller {support_action, inertia_shaping, target_heading_deg}, objects, profile}.
// Writes: nothing (pure functions).

import { fmt, headingDistanceDeg } from './frames.js';

const num = (v) => (Number.isFinite(v) ? v : null);

// The chosen strategy and what it resolved to (auto picks an action when it triggers).
export function strategyText(r) {
  const chosen = r.request?.controller?.support_action ?? r.support_action ?? null;
  const used = r.support_action_used ?? null;
  let s = chosen ?? used ?? 'none';
  if (chosen && used && chosen !== used) s = `${chosen} → ${used}`;
  // Shaping asked for, or chosen by auto itself (shaping_used).
  return r.inertia_shaping || r.shaping_used ? `${s} + shaping` : s;
}

// One flat record of a trial; every value a number, string, boolean or null.
export function trialRecord(r) {
  const q = r.request ?? {};
  const p = q.push ?? {};
  const c = q.controller ?? {};
  const target = num(c.target_heading_deg);
  const fall = num(r.fall_heading_deg);
  const kind = p.kind ?? (p.heading_deg !== undefined ? 'force' : null);
  return {
    id: r.id ?? null,
    source: r.source ?? null,
    pose: q.pose ?? null,
    profile: q.profile?.profile ?? q.profile?.name ?? (typeof q.profile === 'string' ? q.profile : null),
    push_kind: kind,
    push_heading_deg: num(p.heading_deg),
    push_force_N: num(p.force_N),
    push_speed_mps: num(p.speed_mps),
    push_stroke_m: num(p.stroke_m),
    push_duration_s: num(p.duration_s),
    push_release_on_trigger: p.release_on_trigger ?? null,
    support_action: c.support_action ?? null,
    support_action_used: r.support_action_used ?? null,
    inertia_shaping: r.inertia_shaping ?? c.inertia_shaping ?? null,
    shaping_used: r.shaping_used ?? null,
    target_heading_deg: target,
    fell: r.fell ?? null,
    fall_heading_deg: fall,
    error_to_target_deg: target !== null && fall !== null ? Math.round(headingDistanceDeg(fall, target) * 10) / 10 : null,
    predicted_heading_deg: num(r.predicted_heading_deg),
    default_heading_deg: num(r.default_heading_deg),
    time_to_fall_s: num(r.time_to_fall_s),
    predicted_time_to_fall_s: num(r.predicted_time_to_fall_s),
    objects: (q.objects ?? []).map((o) => o.name).join(' '),
    objects_hit: (r.objects_hit ?? []).join(' '),
  };
}

export const kRecordFields = Object.keys(trialRecord({}));

// What a trial hit and where: "vase at (0.35, 0.00) m, t = 1.74 s" from the full result's
// object_hit events (docs/api.md), else the names of objects_hit (a summary has no events);
// "none" when it hit nothing.
export function hitText(r) {
  const names = r.objects_hit ?? [];
  if (!names.length) return 'none';
  const events = (r.events ?? []).filter((e) => e.event === 'object_hit' && e.detail);
  if (!events.length) return names.join(', ');
  return events.map((e) => (Number.isFinite(e.t) ? `${e.detail}, t = ${e.t.toFixed(2)} s` : e.detail)).join('; ');
}

// Short push description: "10.2 N × 5 s → 0°, release" / "rod 0.10 m/s, 0.20 m → 90°" (the
// actuator's rod: its speed and stroke; the status panel names it the same).
export function pushText(rec) {
  if (rec.push_kind === null) return '—';
  const h = `→ ${fmt(rec.push_heading_deg, 0)}°`;
  const what = rec.push_kind === 'actuator'
    ? `rod ${fmt(rec.push_speed_mps, 2, 'm/s')}, ${fmt(rec.push_stroke_m, 2, 'm')}`
    : `${fmt(rec.push_force_N, 1, 'N')} × ${Number.isFinite(rec.push_duration_s) ? `${+rec.push_duration_s.toFixed(2)} s` : '—'}`;
  return `${what} ${h}${rec.push_release_on_trigger ? ', release' : ''}`;
}

const kPoseShort = { stand: 'stand', single_support_left: 'left foot', single_support_right: 'right foot' };

// Table columns: header, tooltip, cell text of a record.
export const kTableColumns = [
  { key: 'id', head: '# src', title: 'Trial id and source (live: a push of the live robot; api: a headless trial)', text: (r) => `${r.id ?? ''} ${r.source ?? ''}` },
  { key: 'push', head: 'push', title: 'Push: kind, force × duration (or actuator speed, stroke), heading pushed toward, released on trigger', text: pushText },
  { key: 'pose', head: 'pose', title: 'Start pose', text: (r) => kPoseShort[r.pose] ?? r.pose ?? '—' },
  { key: 'profile', head: 'profile', title: 'Robot profile (ideal, or the NAO hardware limits of the paper\'s Table I)', text: (r) => (r.profile === 'nao_hardware' ? 'NAO hw' : r.profile ?? '—') },
  { key: 'strategy', head: 'strategy', title: 'Support action chosen → the action it resolved to (auto picks one), + inertia shaping', text: (r) => strategyText({ ...r, request: { controller: { support_action: r.support_action } } }) },
  { key: 'target', head: 'target°', title: 'Target fall heading (—: none)', text: (r) => fmt(r.target_heading_deg, 0) },
  { key: 'fall', head: 'fall°', title: 'Measured fall heading, degrees ("stood": the robot did not fall)', text: (r) => (r.fell === false ? 'stood' : fmt(r.fall_heading_deg, 1)) },
  { key: 'err', head: 'err°', title: 'Measured fall heading minus the target, absolute, degrees', text: (r) => fmt(r.error_to_target_deg, 1) },
  { key: 'pred', head: 'pred°', title: 'Predicted fall heading, degrees', text: (r) => fmt(r.predicted_heading_deg, 1) },
  { key: 't_fall', head: 't_fall', title: 'Time to fall, seconds: measured / predicted', text: (r) => `${fmt(r.time_to_fall_s, 2)}${r.predicted_time_to_fall_s !== null ? ` / ${fmt(r.predicted_time_to_fall_s, 2)}` : ''}` },
  { key: 'hit', head: 'hit', title: 'Objects hit (of the objects in the scene)', text: (r) => r.objects_hit || (r.objects ? 'none' : '—') },
];

// A table cell's text as the parts a line must not break inside: a number and its unit
// ("0.10 m/s,"), an arrow, ×, / or + with what follows ("→ 0°,", "× 5 s", "/ 0.71",
// "→ lift_left", "+ shaping"), a word with the number after it ("rod 0.10 m/s,"). parts.join(' ')
// is the text again.
export function cellParts(text) {
  const parts = [];
  let glue = false;  // the next word belongs to the current part
  for (const word of String(text).split(' ')) {
    const last = parts[parts.length - 1];
    const unit = /^(m\/s|m|s|N|°)[,;]?$/.test(word) && /\d$/.test(last ?? '');
    const afterWord = /^[-−]?\d/.test(word) && /^[A-Za-z_]+$/.test(last ?? '');
    if (parts.length && (glue || unit || afterWord)) parts[parts.length - 1] += ` ${word}`;
    else parts.push(word);
    glue = ['→', '×', '/', '+'].includes(word);
  }
  return parts;
}

function csvCell(v) {
  if (v === null || v === undefined) return '';
  const t = String(v);
  return /[",\n]/.test(t) ? `"${t.replaceAll('"', '""')}"` : t;
}

// CSV of records: a header row of kRecordFields, one row per record.
export function recordsToCsv(records) {
  const lines = [kRecordFields.join(',')];
  for (const r of records) lines.push(kRecordFields.map((k) => csvCell(r[k])).join(','));
  return lines.join('\n') + '\n';
}

export { csvCell };
