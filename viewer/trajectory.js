// Reading a wbik trajectory file (format "wbik-trajectory", docs/viewer.md): checks the parts the
// viewer relies on and answers "which sample is at time t". No three.js here, so that node can
// load it too.

export const FORMAT = 'wbik-trajectory';
export const SUPPORTED_VERSION = 1;

export class TrajectoryError extends Error {}

function fail(message) {
  throw new TrajectoryError(message);
}

function isNumberArray(value, length) {
  return Array.isArray(value) && value.length === length &&
      value.every((v) => v === null || typeof v === 'number');
}

/// Checks a parsed trajectory file and returns it; throws TrajectoryError saying what is wrong.
export function checkTrajectoryFile(file) {
  if (file === null || typeof file !== 'object') fail('not a JSON object');
  if (file.format !== FORMAT) fail(`not a ${FORMAT} file (format: ${JSON.stringify(file.format)})`);
  if (!Number.isInteger(file.version)) fail('the file has no integer "version"');
  if (file.version > SUPPORTED_VERSION)
    fail(`version ${file.version} is newer than this viewer reads (${SUPPORTED_VERSION})`);
  const model = file.model;
  if (!model || (typeof model.urdf !== 'string' && typeof model.urdf_path !== 'string'))
    fail('"model" needs "urdf" (the URDF text) or "urdf_path"');
  const coordinates = file.coordinates;
  if (!coordinates || !Array.isArray(coordinates.names)) fail('"coordinates.names" is missing');
  const nq = coordinates.names.length;
  for (const key of ['lower', 'upper'])
    if (!isNumberArray(coordinates[key], nq)) fail(`"coordinates.${key}" needs ${nq} numbers`);
  if (!Array.isArray(file.trajectories) || file.trajectories.length === 0)
    fail('"trajectories" is empty');
  file.trajectories.forEach((trajectory, k) => {
    const where = `trajectory ${k} ("${trajectory.name}")`;
    if (!Array.isArray(trajectory.samples) || trajectory.samples.length === 0)
      fail(`${where} has no samples`);
    for (const key of ['frames', 'costs', 'boxes', 'cones'])
      if (!Array.isArray(trajectory[key])) trajectory[key] = [];
    let previous = -Infinity;
    trajectory.samples.forEach((s, i) => {
      if (typeof s.t !== 'number' || !(s.t >= previous))
        fail(`${where}, sample ${i}: "t" must be a number, not decreasing`);
      if (!isNumberArray(s.q, nq)) fail(`${where}, sample ${i}: "q" needs ${nq} numbers`);
      previous = s.t;
    });
  });
  return file;
}

/// Index of the last sample at or before t (the first one for t before the start).
export function sampleIndexAt(samples, t) {
  let lo = 0;
  let hi = samples.length - 1;
  if (!(t >= samples[0].t)) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (samples[mid].t <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/// The position of q within [lower, upper] as a fraction, and whether it is within `near` (a
/// fraction of the range) of a limit. Unbounded coordinates (null limits) have no fraction.
export function limitState(q, lower, upper, near) {
  if (lower === null || upper === null || !(upper > lower)) return {fraction: null, near: false};
  const fraction = (q - lower) / (upper - lower);
  return {fraction, near: fraction <= near || fraction >= 1 - near};
}
