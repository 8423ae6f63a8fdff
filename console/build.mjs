// Bundles the search console into one folder that `castaway serve` serves as it is:
//   node console/build.mjs OUTDIR   ->  OUTDIR/index.html, app.js, app.css, images/*.png
// Reads only src/ and node_modules/ (installed beforehand by `npm ci`): no network.
import { build } from 'esbuild';
import { copyFile, mkdir } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const outArg = process.argv[2];
if (!outArg) {
  console.error('usage: node build.mjs OUTDIR');
  process.exit(2);
}
const outdir = path.resolve(process.cwd(), outArg);

try {
  await mkdir(outdir, { recursive: true });
  await build({
    absWorkingDir: here,
    entryPoints: { app: path.join(here, 'src', 'main.js') },
    bundle: true,
    format: 'esm',
    target: ['es2020'],
    minify: true,
    outdir,
    // Leaflet's stylesheet points at its control icons: copy them beside the bundle.
    loader: { '.png': 'file', '.svg': 'file' },
    assetNames: 'images/[name]-[hash]',
    legalComments: 'eof',
    logLevel: 'warning',
  });
  await copyFile(path.join(here, 'src', 'index.html'), path.join(outdir, 'index.html'));
  console.log(`console built in ${outdir}`);
} catch (err) {
  console.error(err?.message ?? err);
  process.exit(1);
}
