// Counts what a screenshot shows, for the page tests: decodes an 8-bit RGB/RGBA PNG
// (non-interlaced, as Chromium writes them) with Node's zlib and prints
//   {"width", "height", "distinct": colours, "left": pixels, "right": pixels}
// where left/right count the pixels within 12 of the skeleton's left-limb and right-limb
// colours (tools/web/skeleton_view.js), which nothing else on the pages uses.
//   node png_colours.js shot.png
'use strict';
const fs = require('fs');
const zlib = require('zlib');

const LEFT = [0, 90, 255], RIGHT = [235, 40, 0];

function fail(message) {
  process.stderr.write('png_colours.js: ' + message + '\n');
  process.exit(2);
}

const file = process.argv[2];
if (!file) fail('usage: node png_colours.js FILE.png');
const png = fs.readFileSync(file);
if (png.length < 8 || png.readUInt32BE(0) !== 0x89504e47) fail(file + ': not a PNG file');
let width = 0, height = 0, depth = 0, type = 0, interlace = 0;
const idat = [];
for (let at = 8; at + 8 <= png.length;) {
  const length = png.readUInt32BE(at), kind = png.toString('ascii', at + 4, at + 8);
  const body = png.subarray(at + 8, at + 8 + length);
  if (kind === 'IHDR') {
    width = body.readUInt32BE(0); height = body.readUInt32BE(4);
    depth = body[8]; type = body[9]; interlace = body[12];
  } else if (kind === 'IDAT') idat.push(body);
  at += 12 + length;
}
if (depth !== 8 || (type !== 2 && type !== 6) || interlace !== 0)
  fail(file + ': only 8-bit non-interlaced RGB/RGBA is read (depth ' + depth + ', colour type ' + type + ')');
const channels = type === 6 ? 4 : 3, stride = width * channels;
const raw = zlib.inflateSync(Buffer.concat(idat));
if (raw.length !== height * (stride + 1)) fail(file + ': image data has ' + raw.length + ' bytes, expected ' + height * (stride + 1));
// Undo the per-row filters (PNG specification, section 9).
const pix = Buffer.alloc(height * stride);
for (let y = 0; y < height; ++y) {
  const filter = raw[y * (stride + 1)];
  for (let x = 0; x < stride; ++x) {
    const v = raw[y * (stride + 1) + 1 + x];
    const a = x >= channels ? pix[y * stride + x - channels] : 0;
    const b = y > 0 ? pix[(y - 1) * stride + x] : 0;
    const c = x >= channels && y > 0 ? pix[(y - 1) * stride + x - channels] : 0;
    let p;
    switch (filter) {
      case 0: p = 0; break;
      case 1: p = a; break;
      case 2: p = b; break;
      case 3: p = (a + b) >> 1; break;
      case 4: {
        const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
        break;
      }
      default: fail(file + ': row ' + y + ' has unknown filter ' + filter);
    }
    pix[y * stride + x] = (v + p) & 255;
  }
}
const near = (i, c) => Math.abs(pix[i] - c[0]) <= 12 && Math.abs(pix[i + 1] - c[1]) <= 12 && Math.abs(pix[i + 2] - c[2]) <= 12;
const distinct = new Set();
let left = 0, right = 0;
for (let i = 0; i < pix.length; i += channels) {
  distinct.add((pix[i] << 16) | (pix[i + 1] << 8) | pix[i + 2]);
  if (near(i, LEFT)) ++left;
  if (near(i, RIGHT)) ++right;
}
process.stdout.write(JSON.stringify({ width, height, distinct: distinct.size, left, right }) + '\n');
