// SPDX-License-Identifier: MIT
// Bundles the viewer (src/main.js + three.js) into one script for the page: node build.mjs OUTFILE.
// CMake runs it at build time (cmake/FlingViewer.cmake) and embeds OUTFILE in the fling binary.
import { build } from 'esbuild';
import { fileURLToPath } from 'node:url';

const outfile = process.argv[2];
if (!outfile) {
  console.error('usage: node build.mjs OUTFILE');
  process.exit(2);
}
await build({
  entryPoints: [fileURLToPath(new URL('src/main.js', import.meta.url))],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  loader: { '.css': 'text' },
  legalComments: 'eof',  // three.js's MIT notice stays in the page
  logLevel: 'warning',
  outfile,
});
