#!/usr/bin/env node
// make-exif-fixtures.mjs - the EXIF orientation fixtures in tests/data/exif/,
// made from tests/data/small.jpg and small.png (node only, no dependencies).
//
//   node scripts/make-exif-fixtures.mjs            writes tests/data/exif/*
//   node scripts/make-exif-fixtures.mjs --check    exit 1 if a committed fixture differs
//   node scripts/make-exif-fixtures.mjs --inject N IN.jpg OUT.jpg
//                                                  any JPEG with orientation N (e.g. a
//                                                  large photo for a timing check)
//
// Every JPEG fixture is small.jpg with one APP1 "Exif\0\0" segment inserted
// right after SOI (36 bytes for a well-formed one): the compressed pixels are
// the same bytes, only the APP1 differs. The PNG has an eXIf chunk (the TIFF
// block itself, correct CRC) after IHDR. The TIFF block is IFD0 with one
// entry, Orientation (tag 0x0112, SHORT, count 1); odd orientations are
// written little-endian ("II"), even ones big-endian ("MM").
//
//   orientation-1.jpg .. orientation-8.jpg   each orientation
//   orientation-6.png                        eXIf chunk, orientation 6
//   bad-truncated.jpg      IFD0 says 1 entry but the segment ends 4 bytes into it
//   bad-offset.jpg         IFD0's offset points past the end of the block
//   bad-loop.jpg           orientation 6, IFD0 -> IFD1 -> IFD0 (a loop)
//   bad-count.jpg          IFD0 claims 65535 entries
//   bad-type.jpg           Orientation stored as LONG, not SHORT
//   bad-value-0.jpg        Orientation 0
//   bad-value-9.jpg        Orientation 9
//   bad-crc.png            orientation 6 in an eXIf chunk whose CRC is wrong
// Each bad one decodes as stored, with one warning (tests/unit/core/test_exif.cpp).
import { readFileSync, writeFileSync, mkdirSync, existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const dataDir = path.join(root, 'tests/data');
const outDir = path.join(dataDir, 'exif');

// ---- TIFF blocks ------------------------------------------------------------
function writer(little) {
  const bytes = [];
  return {
    bytes,
    u8: (...v) => bytes.push(...v),
    u16(v) {
      bytes.push(...(little ? [v & 255, v >> 8] : [v >> 8, v & 255]));
    },
    u32(v) {
      const b = [v >>> 24, (v >>> 16) & 255, (v >>> 8) & 255, v & 255];
      bytes.push(...(little ? b.reverse() : b));
    },
  };
}

// A TIFF block: header, IFD0 with `entries` ([tag, type, count, value]),
// then `next` (the next-IFD offset) and any extra bytes (more IFDs).
function tiff({ little, ifd0 = 8, count, entries, next = 0, extra = [] }) {
  const w = writer(little);
  w.u8(...(little ? [0x49, 0x49] : [0x4d, 0x4d]));
  w.u16(42);
  w.u32(ifd0);
  w.u16(count ?? entries.length);
  for (const [tag, type, n, value] of entries) {
    w.u16(tag);
    w.u16(type);
    w.u32(n);
    if (type === 3) {
      w.u16(value); // a SHORT sits in the first two value bytes
      w.u16(0);
    } else {
      w.u32(value);
    }
  }
  w.u32(next);
  w.u8(...extra);
  return Buffer.from(w.bytes);
}
const ORIENTATION = 0x0112,
  SHORT = 3,
  LONG = 4;
const orientationTiff = (v, little = v % 2 === 1) => tiff({ little, entries: [[ORIENTATION, SHORT, 1, v]] });

// ---- JPEG: an APP1 Exif segment after SOI -----------------------------------
function app1(tiffBlock) {
  const data = Buffer.concat([Buffer.from('Exif\0\0', 'latin1'), tiffBlock]);
  const len = data.length + 2;
  return Buffer.concat([Buffer.from([0xff, 0xe1, len >> 8, len & 255]), data]);
}
function withApp1(jpeg, segment) {
  if (jpeg[0] !== 0xff || jpeg[1] !== 0xd8) throw new Error('not a JPEG (no SOI)');
  return Buffer.concat([jpeg.subarray(0, 2), segment, jpeg.subarray(2)]);
}

// ---- PNG: an eXIf chunk after IHDR ------------------------------------------
const crcTable = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(buf) {
  let c = 0xffffffff;
  for (const b of buf) c = crcTable[(c ^ b) & 255] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
function chunk(type, data, badCrc = false) {
  const head = Buffer.alloc(8);
  head.writeUInt32BE(data.length, 0);
  head.write(type, 4, 'latin1');
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE((crc32(Buffer.concat([head.subarray(4), data])) ^ (badCrc ? 1 : 0)) >>> 0);
  return Buffer.concat([head, data, crc]);
}
function withExifChunk(png, tiffBlock, badCrc) {
  if (png.toString('latin1', 12, 16) !== 'IHDR') throw new Error('not a PNG (no IHDR first)');
  const afterIhdr = 8 + 8 + png.readUInt32BE(8) + 4;
  return Buffer.concat([
    png.subarray(0, afterIhdr),
    chunk('eXIf', tiffBlock, badCrc),
    png.subarray(afterIhdr),
  ]);
}

// ---- the fixtures -------------------------------------------------------------
export function fixtures() {
  const jpeg = readFileSync(path.join(dataDir, 'small.jpg'));
  const png = readFileSync(path.join(dataDir, 'small.png'));
  const out = {};
  for (let v = 1; v <= 8; v++) out[`orientation-${v}.jpg`] = withApp1(jpeg, app1(orientationTiff(v)));
  out['orientation-6.png'] = withExifChunk(png, orientationTiff(6, false), false);
  const jpg = (t) => withApp1(jpeg, app1(t));
  out['bad-truncated.jpg'] = jpg(orientationTiff(6).subarray(0, 8 + 2 + 4));
  out['bad-offset.jpg'] = jpg(tiff({ little: true, ifd0: 0x10000, entries: [[ORIENTATION, SHORT, 1, 6]] }));
  // IFD0 (at 8, 18 bytes) -> IFD1 (at 26: no entries) -> IFD0 again.
  const loopIfd1 = writer(false);
  loopIfd1.u16(0);
  loopIfd1.u32(8);
  out['bad-loop.jpg'] = jpg(
    tiff({ little: false, entries: [[ORIENTATION, SHORT, 1, 6]], next: 26, extra: loopIfd1.bytes }),
  );
  out['bad-count.jpg'] = jpg(tiff({ little: true, count: 0xffff, entries: [[ORIENTATION, SHORT, 1, 6]] }));
  out['bad-type.jpg'] = jpg(tiff({ little: false, entries: [[ORIENTATION, LONG, 1, 6]] }));
  out['bad-value-0.jpg'] = jpg(orientationTiff(0, true));
  out['bad-value-9.jpg'] = jpg(orientationTiff(9, true));
  out['bad-crc.png'] = withExifChunk(png, orientationTiff(6, false), true);
  return out;
}

function main(argv) {
  if (argv[0] === '--inject') {
    const [, n, input, output] = argv;
    const v = Number(n);
    if (!(Number.isInteger(v) && v >= 0 && v <= 65535) || !input || !output)
      throw new Error('usage: make-exif-fixtures.mjs --inject N IN.jpg OUT.jpg');
    writeFileSync(output, withApp1(readFileSync(input), app1(orientationTiff(v))));
    return 0;
  }
  const check = argv[0] === '--check';
  if (!check) mkdirSync(outDir, { recursive: true });
  let stale = 0;
  for (const [name, bytes] of Object.entries(fixtures())) {
    const file = path.join(outDir, name);
    if (check) {
      if (!existsSync(file) || !readFileSync(file).equals(bytes)) {
        console.error(`tests/data/exif/${name} is missing or out of date`);
        stale++;
      }
    } else {
      writeFileSync(file, bytes);
    }
  }
  if (check && stale) console.error('run: node scripts/make-exif-fixtures.mjs');
  return stale ? 1 : 0;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  try {
    process.exitCode = main(process.argv.slice(2));
  } catch (e) {
    console.error(`make-exif-fixtures: ${e.message}`);
    process.exitCode = 2;
  }
}
