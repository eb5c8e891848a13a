// big-photo.mjs - phone-sized test photos (12-40 MP JPEGs with an EXIF
// Orientation tag) made on demand, for the Playwright tests and the web
// benchmark. Nothing large is committed: Chromium upscales one of the CC0
// sample photos (web/samples) on a canvas, adds a little deterministic
// grain so the JPEG is not unnaturally smooth, encodes it as JPEG, and we
// insert an APP1 Exif segment carrying the orientation after the SOI.
//
// The stored pixels are `width` x `height`; with orientation 5-8 the photo
// is *displayed* height x width (EXIF: rotated a quarter turn).
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');

// A minimal big-endian TIFF block: IFD0 with one entry, Orientation (0x0112,
// SHORT, count 1), and no next IFD.
export function exifApp1(orientation) {
  const tiff = Buffer.from([
    0x4d,
    0x4d,
    0x00,
    0x2a,
    0x00,
    0x00,
    0x00,
    0x08, // "MM", 42, IFD0 at 8
    0x00,
    0x01, // one entry
    0x01,
    0x12,
    0x00,
    0x03,
    0x00,
    0x00,
    0x00,
    0x01, // tag 0x0112, SHORT, count 1
    0x00,
    orientation,
    0x00,
    0x00, // value (left-justified)
    0x00,
    0x00,
    0x00,
    0x00, // no next IFD
  ]);
  const body = Buffer.concat([Buffer.from('Exif\0\0', 'latin1'), tiff]);
  const len = body.length + 2;
  return Buffer.concat([Buffer.from([0xff, 0xe1, len >> 8, len & 0xff]), body]);
}

// Inserts the Exif APP1 right after the JPEG's SOI marker.
export function withOrientation(jpeg, orientation) {
  if (jpeg[0] !== 0xff || jpeg[1] !== 0xd8) throw new Error('not a JPEG');
  return Buffer.concat([jpeg.subarray(0, 2), exifApp1(orientation), jpeg.subarray(2)]);
}

// The JPEG bytes of a width x height photo from `page` (a Playwright page
// on any origin), cached under build/photos/.
export async function bigJpeg(page, { width, height, orientation = 1, sample = 'coffee.png' }) {
  const dir = path.join(root, 'build/photos');
  const file = path.join(dir, `${path.parse(sample).name}-${width}x${height}-o${orientation}.jpg`);
  if (existsSync(file)) return { file, bytes: readFileSync(file) };
  const png = readFileSync(path.join(root, 'web/samples', sample)).toString('base64');
  const b64 = await page.evaluate(
    async ({ png, width, height }) => {
      // Not fetch(data:...): the studio's CSP (connect-src 'self') refuses it.
      const blob = new Blob([Uint8Array.from(atob(png), (c) => c.charCodeAt(0))], { type: 'image/png' });
      const bmp = await createImageBitmap(blob);
      const c = new OffscreenCanvas(width, height);
      const ctx = c.getContext('2d');
      ctx.imageSmoothingQuality = 'high';
      ctx.drawImage(bmp, 0, 0, width, height);
      // Grain: a fixed xorshift pattern, +-6 levels, in 64-row bands.
      let s = 0x9e3779b9;
      for (let y0 = 0; y0 < height; y0 += 64) {
        const h = Math.min(64, height - y0);
        const d = ctx.getImageData(0, y0, width, h);
        for (let i = 0; i < d.data.length; i += 4) {
          s ^= s << 13;
          s ^= s >>> 17;
          s ^= s << 5;
          const n = ((s >>> 0) % 13) - 6;
          d.data[i] += n;
          d.data[i + 1] += n;
          d.data[i + 2] += n;
        }
        ctx.putImageData(d, 0, y0);
      }
      const out = await c.convertToBlob({ type: 'image/jpeg', quality: 0.9 });
      const bytes = new Uint8Array(await out.arrayBuffer());
      let bin = '';
      for (let i = 0; i < bytes.length; i += 0x8000)
        bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
      return btoa(bin);
    },
    { png, width, height },
  );
  let bytes = Buffer.from(b64, 'base64');
  if (orientation !== 1) bytes = withOrientation(bytes, orientation);
  mkdirSync(dir, { recursive: true });
  writeFileSync(file, bytes);
  return { file, bytes };
}
