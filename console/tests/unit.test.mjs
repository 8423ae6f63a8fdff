// The page's pure parts, without a browser: `node --test tests/unit.test.mjs`.
import test from 'node:test';
import assert from 'node:assert/strict';
import { decodeCells } from '../src/api.js';
import { cellAt, cellProbability, gridBounds } from '../src/belief.js';
import { makeFrame } from '../src/geo.js';
import { parseVertices } from '../src/forms.js';

test('cells decode as little-endian uint16, row-major from the south-west cell', () => {
  const nx = 3;
  const ny = 2;
  const values = [0, 1, 256, 65535, 4660, 7];
  const bytes = Buffer.alloc(2 * nx * ny);
  values.forEach((v, k) => bytes.writeUInt16LE(v, 2 * k));
  assert.deepEqual([...decodeCells(bytes.toString('base64'), nx, ny)], values);
  assert.throws(() => decodeCells(bytes.toString('base64'), nx, ny + 1), /expected 18/);
  const grid = { x_min: -100, y_min: 50, cell_size: 10, nx, ny };
  const belief = { grid, max: 0.5, values: decodeCells(bytes.toString('base64'), nx, ny) };
  // Cell (0, 1) is the west cell of the north row: value 65535, p = max.
  assert.deepEqual(cellAt(grid, -95, 65), { i: 0, j: 1 });
  assert.equal(cellProbability(belief, 0, 1), 0.5);
  assert.equal(cellAt(grid, -101, 65), null);
  assert.ok(Number.isNaN(cellProbability(belief, 3, 0)));
  assert.deepEqual(gridBounds(grid), [[50, -100], [70, -70]]);
});

test('the local frame labels positions on the Earth and back', () => {
  const frame = makeFrame({ latitude: 61, longitude: 4 });
  assert.deepEqual(frame.toLatLon(0, 0), { latitude: 61, longitude: 4 });
  for (const [x, y] of [[5000, 0], [0, -8000], [-9500, 12000], [10500, -8000]]) {
    const { latitude, longitude } = frame.toLatLon(x, y);
    const [x2, y2] = frame.toXY(latitude, longitude);
    assert.ok(Math.abs(x2 - x) < 1e-6 && Math.abs(y2 - y) < 1e-6, `(${x}, ${y}) -> (${x2}, ${y2})`);
  }
  // One minute of latitude north of 61°N is 1857 m on WGS84 (the meridian's radius there).
  const [, y] = frame.toXY(61 + 1 / 60, 4);
  assert.ok(Math.abs(y - 1857.15) < 0.5, `y ${y}`);
  assert.equal(makeFrame(null), null);
});

test('typed vertices read as [x, y] pairs', () => {
  assert.deepEqual(parseVertices('0, 0\n100 0; 100,100\n\n'), [[0, 0], [100, 0], [100, 100]]);
  assert.throws(() => parseVertices('0, 0\n1'), /vertex 2/);
});
