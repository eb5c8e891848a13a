// png.mjs - minimal PNG reading and writing for the tests and dev scripts:
// decodePng reads the non-interlaced PNGs the engine, Chromium's screenshots
// and rsvg-convert write (8-bit grey, grey+alpha, RGB, RGBA, and the
// engine's 1-bit grey black-and-white results, widened to 0/255; filters
// 0-4); encodeGreyPng writes small label maps (feature PNGs).
import { deflateSync, crc32, inflateSync } from 'node:zlib';

// -> {width, height, channels, data: Uint8Array (rows of width x channels
// bytes)}; rgba(png) widens any of them to RGBA.
export function decodePng(buf) {
  let off = 8,
    width = 0,
    height = 0,
    type = -1,
    depth = 8;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off),
      kind = buf.toString('ascii', off + 4, off + 8);
    const d = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      width = d.readUInt32BE(0);
      height = d.readUInt32BE(4);
      depth = d[8];
      type = d[9];
      if (!(depth === 8 || (depth === 1 && type === 0)) || d[12] !== 0)
        throw new Error('decodePng: only 8-bit (or 1-bit grey), non-interlaced PNGs');
    }
    if (kind === 'IDAT') idat.push(d);
    off += 12 + len;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[type];
  if (!channels) throw new Error(`decodePng: colour type ${type} is not supported`);
  // Filters work on bytes, with bpp = 1 for sub-byte depths.
  const bpp = depth === 8 ? channels : 1;
  const raw = inflateSync(Buffer.concat(idat)),
    stride = depth === 8 ? width * channels : Math.ceil(width / 8),
    data = new Uint8Array(stride * height);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    for (let x = 0; x < stride; ++x) {
      const r = raw[y * (stride + 1) + 1 + x];
      const a = x >= bpp ? data[y * stride + x - bpp] : 0,
        b = y ? data[(y - 1) * stride + x] : 0,
        c = x >= bpp && y ? data[(y - 1) * stride + x - bpp] : 0;
      const p = a + b - c,
        pa = Math.abs(p - a),
        pb = Math.abs(p - b),
        pc = Math.abs(p - c);
      data[y * stride + x] =
        (r + [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][f]) & 255;
    }
  }
  if (depth === 1) {
    const grey = new Uint8Array(width * height);
    for (let y = 0; y < height; ++y)
      for (let x = 0; x < width; ++x)
        grey[y * width + x] = (data[y * stride + (x >> 3)] >> (7 - (x & 7))) & 1 ? 255 : 0;
    return { width, height, channels, data: grey };
  }
  return { width, height, channels, data };
}

// The pixels as RGBA (grey -> RGB, alpha 255 where there is none).
export function rgba(png) {
  const { width, height, channels, data } = png;
  if (channels === 4) return data;
  const out = new Uint8Array(width * height * 4);
  for (let i = 0; i < width * height; ++i) {
    const s = data.subarray(i * channels, (i + 1) * channels);
    const rgb = channels >= 3 ? [s[0], s[1], s[2]] : [s[0], s[0], s[0]];
    out.set([...rgb, channels === 2 ? s[1] : 255], 4 * i);
  }
  return out;
}

function chunk(type, data) {
  const len = Buffer.alloc(4);
  len.writeUInt32BE(data.length);
  const td = Buffer.concat([Buffer.from(type, 'ascii'), data]);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(td) >>> 0);
  return Buffer.concat([len, td, crc]);
}

// grey(x, y) -> 0..255
export function encodeGreyPng(width, height, grey) {
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; // bit depth
  ihdr[9] = 0; // greyscale
  const raw = Buffer.alloc((width + 1) * height);
  for (let y = 0; y < height; ++y) for (let x = 0; x < width; ++x) raw[y * (width + 1) + 1 + x] = grey(x, y);
  return Buffer.concat([
    Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]),
    chunk('IHDR', ihdr),
    chunk('IDAT', deflateSync(raw)),
    chunk('IEND', Buffer.alloc(0)),
  ]);
}
