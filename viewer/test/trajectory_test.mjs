#!/usr/bin/env node
// The viewer's file reading (viewer/trajectory.js) in node: the checks of a trajectory file, the
// sample at a time (against a linear search) and the joint-limit state.

import assert from 'node:assert/strict';

import {checkTrajectoryFile, limitState, sampleIndexAt, TrajectoryError} from '../trajectory.js';

function validFile() {
  return {
    format: 'wbik-trajectory',
    version: 1,
    model: {name: 'arm', urdf: '<robot name="arm"/>'},
    coordinates: {names: ['a', 'b'], lower: [-1, null], upper: [1, null]},
    trajectories: [{name: 'one', samples: [{t: 0, q: [0, 0]}, {t: 0.5, q: [0.1, 2]}]}],
  };
}

let failures = 0;
function test(name, body) {
  try {
    body();
    console.log(`ok   ${name}`);
  } catch (e) {
    ++failures;
    console.log(`FAIL ${name}\n${e.stack}`);
  }
}

test('a valid file passes and gets empty channel lists', () => {
  const file = checkTrajectoryFile(validFile());
  assert.deepEqual(file.trajectories[0].boxes, []);
  assert.deepEqual(file.trajectories[0].frames, []);
});

test('each defect is reported with what is wrong', () => {
  const cases = [
    [(f) => { f.format = 'other'; }, /not a wbik-trajectory file/],
    [(f) => { f.version = 2; }, /version 2 is newer/],
    [(f) => { delete f.version; }, /integer "version"/],
    [(f) => { f.model = {}; }, /"urdf"/],
    [(f) => { f.coordinates.lower = [0]; }, /coordinates.lower" needs 2 numbers/],
    [(f) => { f.trajectories = []; }, /"trajectories" is empty/],
    [(f) => { f.trajectories[0].samples = []; }, /trajectory 0 \("one"\) has no samples/],
    [(f) => { f.trajectories[0].samples[1].t = -1; }, /sample 1: "t" must be a number, not decreasing/],
    [(f) => { f.trajectories[0].samples[0].q = [0]; }, /sample 0: "q" needs 2 numbers/],
  ];
  for (const [spoil, message] of cases) {
    const file = validFile();
    spoil(file);
    assert.throws(() => checkTrajectoryFile(file), (e) => e instanceof TrajectoryError && message.test(e.message));
  }
  assert.throws(() => checkTrajectoryFile(null), TrajectoryError);
});

test('sampleIndexAt is the last sample at or before t', () => {
  const times = [0, 0.02, 0.02, 0.05, 0.1, 0.3, 0.31, 1.0];
  const samples = times.map((t) => ({t}));
  const linear = (t) => {
    let index = 0;
    samples.forEach((s, i) => { if (s.t <= t) index = i; });
    return index;
  };
  for (let t = -0.1; t <= 1.2; t += 0.0013) assert.equal(sampleIndexAt(samples, t), linear(t), `t = ${t}`);
  for (const t of times) assert.equal(sampleIndexAt(samples, t), linear(t), `t = ${t}`);
  assert.equal(sampleIndexAt([{t: 3}], 5), 0);
  assert.equal(sampleIndexAt(samples, NaN), 0);
});

test('limitState marks the outer 5 % of the range, and nothing for unbounded joints', () => {
  assert.deepEqual(limitState(0, -1, 1, 0.05), {fraction: 0.5, near: false});
  assert.equal(limitState(-0.88, -1, 1, 0.05).near, false);
  assert.equal(limitState(-0.92, -1, 1, 0.05).near, true);
  assert.equal(limitState(0.95, -1, 1, 0.05).near, true);
  assert.equal(limitState(1.2, -1, 1, 0.05).near, true);  // beyond the limit
  assert.deepEqual(limitState(3, null, null, 0.05), {fraction: null, near: false});
  assert.deepEqual(limitState(3, 1, 1, 0.05), {fraction: null, near: false});
});

if (failures) {
  console.error(`trajectory_test: ${failures} failure(s)`);
  process.exit(1);
}
console.log('trajectory_test: all checks passed');
