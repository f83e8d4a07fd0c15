// Frame and heading conventions of the viewer (docs/architecture.md *Conventions*), in one place.
//
// World frame: x forward (the robot's initial facing), y left, z up; metres.
// three.js is y-up: the scene holds one root group rotated −90° about x, so everything added to
// the root is given in world coordinates (see WorldRoot in scene3d.js).
// API headings: 0° = robot forward (+x), +90° = robot's right (−y), clockwise seen from above.
// Internally directions are world azimuths (counter-clockwise from +x, radians).

export const kDegPerRad = 180 / Math.PI;

// Wraps an angle in degrees to (−180, 180].
export function wrapDeg(angle_deg) {
  let a = ((angle_deg % 360) + 360) % 360;  // [0, 360)
  return a > 180 ? a - 360 : a;
}

export function azimuthRadFromHeadingDeg(heading_deg) {
  return -heading_deg / kDegPerRad;
}

export function headingDegFromAzimuthRad(azimuth_rad) {
  return wrapDeg(-azimuth_rad * kDegPerRad);
}

// Unit world (x, y) vector of an API heading.
export function directionFromHeadingDeg(heading_deg) {
  const a = azimuthRadFromHeadingDeg(heading_deg);
  return [Math.cos(a), Math.sin(a)];
}

// API heading of a horizontal world vector; null for a zero vector.
export function headingDegFromVector(dx, dy) {
  if (dx === 0 && dy === 0) return null;
  return headingDegFromAzimuthRad(Math.atan2(dy, dx));
}

// Smallest absolute difference between two headings, degrees in [0, 180].
export function headingDistanceDeg(a_deg, b_deg) {
  return Math.abs(wrapDeg(a_deg - b_deg));
}

// A short human name of a heading ("forward", "right", …) for status text.
export function headingName(heading_deg) {
  const names = ['forward', 'forward-right', 'right', 'back-right', 'backward', 'back-left', 'left', 'forward-left'];
  const i = Math.round((((heading_deg % 360) + 360) % 360) / 45) % 8;
  return names[i];
}

// Formats a number with a unit, or an em dash for null/undefined/NaN.
// toFixed without "-0.0".
function fixed(value, digits) {
  const t = value.toFixed(digits);
  return /^-0\.?0*$/.test(t) ? t.slice(1) : t;
}

export function fmt(value, digits, unit) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '—';
  return unit ? `${fixed(value, digits)} ${unit}` : fixed(value, digits);
}

export function fmtHeading(heading_deg) {
  if (heading_deg === null || heading_deg === undefined || !Number.isFinite(heading_deg)) return '—';
  return `${fixed(heading_deg, 1)}° (${headingName(heading_deg)})`;
}
