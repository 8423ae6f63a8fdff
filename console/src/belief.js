// The probability map: the belief's cells decoded, painted into an image and looked up under
// the pointer.
import { decodeCells } from './api.js';
import { VIRIDIS } from './colormap.js';

/** Cells below this share of the largest cell fade out, so the sea stays visible beneath. */
const FADE = 0.02;
const OPACITY = 0.82;

/** Decodes a `belief` event or /api/belief answer into {step, time, grid, max, values, ...}. */
export function readBelief(data) {
  const { nx, ny } = data.grid;
  return { ...data, values: decodeCells(data.cells, nx, ny), cells: undefined };
}

/** The probability of cell (i east, j north); NaN off the grid. */
export function cellProbability(belief, i, j) {
  const { nx, ny } = belief.grid;
  if (i < 0 || j < 0 || i >= nx || j >= ny) return NaN;
  return (belief.values[j * nx + i] / 65535) * belief.max;
}

/** The cell under a local-frame position [m], or null off the grid. */
export function cellAt(grid, x, y) {
  const i = Math.floor((x - grid.x_min) / grid.cell_size);
  const j = Math.floor((y - grid.y_min) / grid.cell_size);
  if (i < 0 || j < 0 || i >= grid.nx || j >= grid.ny) return null;
  return { i, j };
}

/** The grid's bounds as Leaflet LatLngBounds in CRS.Simple (lat = y north, lng = x east). */
export function gridBounds(grid) {
  return [
    [grid.y_min, grid.x_min],
    [grid.y_min + grid.ny * grid.cell_size, grid.x_min + grid.nx * grid.cell_size],
  ];
}

/**
 * Paints the cells one pixel each into `canvas` (reused between maps) and returns it. Row 0 of
 * the cells is the south edge, so it becomes the canvas's bottom row.
 */
export function paintBelief(belief, canvas) {
  const { nx, ny } = belief.grid;
  if (canvas.width !== nx) canvas.width = nx;
  if (canvas.height !== ny) canvas.height = ny;
  const ctx = canvas.getContext('2d');
  const image = ctx.createImageData(nx, ny);
  const px = image.data;
  const v = belief.values;
  for (let j = 0; j < ny; j += 1) {
    const row = (ny - 1 - j) * nx; // flip: north up
    for (let i = 0; i < nx; i += 1) {
      const t = v[j * nx + i] / 65535;
      const o = (row + i) * 4;
      if (t <= 0) {
        px[o + 3] = 0;
        continue;
      }
      const [r, g, b] = VIRIDIS[Math.min(255, Math.round(t * 255))];
      px[o] = r;
      px[o + 1] = g;
      px[o + 2] = b;
      px[o + 3] = Math.round(255 * OPACITY * Math.min(1, t / FADE));
    }
  }
  ctx.putImageData(image, 0, 0);
  return canvas;
}
