// photo-store.js - the last photo in IndexedDB, so a reload reopens it
// instead of the sample, and the photo being opened, so a reload during its
// opening can offer it (issue 21: nothing lost). Two records, 'last' (the
// adopted photo: its segmentation finished) and 'opening' (a file still
// being opened, gone once it is adopted, refused or cancelled), each
// {kind: 'bytes', name, bytes} (an encoded
// file) or {kind: 'pixels', name, width, height, pixels} (RGBA, e.g. a
// downscaled photo). Saving is best effort (private windows, quotas);
// loading validates the record and throws with a message when it is
// malformed, so the page can fall back to the sample.
const DB = 'wholetone',
  STORE = 'photo',
  KEY = 'last',
  OPENING = 'opening';
const MAX_BYTES = 512 << 20;

function open() {
  return new Promise((resolve, reject) => {
    if (typeof indexedDB === 'undefined') return reject(new Error('IndexedDB is not available'));
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error || new Error('IndexedDB open failed'));
  });
}
function run(mode, fn) {
  return open().then(
    (db) =>
      new Promise((resolve, reject) => {
        const tx = db.transaction(STORE, mode);
        const req = fn(tx.objectStore(STORE));
        tx.oncomplete = () => {
          db.close();
          resolve(req.result);
        };
        tx.onerror = tx.onabort = () => {
          db.close();
          reject(tx.error || new Error('IndexedDB transaction failed'));
        };
      }),
  );
}

// Checks a stored record; returns a clean copy or throws.
export function checkPhotoRecord(r) {
  if (!r || typeof r !== 'object') throw new Error('the stored photo is not a record');
  if (typeof r.name !== 'string' || r.name.length > 1000) throw new Error('the stored photo has no name');
  if (r.kind === 'bytes') {
    if (!(r.bytes instanceof ArrayBuffer) || !r.bytes.byteLength || r.bytes.byteLength > MAX_BYTES)
      throw new Error('the stored photo has no bytes');
    return { kind: 'bytes', name: r.name, bytes: r.bytes };
  }
  if (r.kind === 'pixels') {
    const { width, height, pixels } = r;
    if (
      !Number.isInteger(width) ||
      !Number.isInteger(height) ||
      width <= 0 ||
      height <= 0 ||
      !(pixels instanceof ArrayBuffer) ||
      pixels.byteLength !== width * height * 4
    )
      throw new Error("the stored photo's pixels do not match its size");
    return { kind: 'pixels', name: r.name, width, height, pixels };
  }
  throw new Error(`the stored photo has an unknown kind '${String(r.kind).slice(0, 40)}'`);
}

// Resolves true when stored, false when the browser refused (never rejects).
export async function savePhoto(photo, key = KEY) {
  try {
    const rec =
      photo.kind === 'bytes'
        ? { kind: 'bytes', name: photo.name, bytes: photo.bytes.slice(0) }
        : {
            kind: 'pixels',
            name: photo.name,
            width: photo.width,
            height: photo.height,
            pixels: photo.pixels.slice(0),
          };
    await run('readwrite', (s) => s.put(rec, key));
    return true;
  } catch {
    return false;
  }
}
// Resolves the stored photo or null; rejects (with a message) when the
// record is malformed or the database cannot be read.
export async function loadPhoto(key = KEY) {
  const r = await run('readonly', (s) => s.get(key));
  if (r === undefined) return null;
  return checkPhotoRecord(r);
}
export async function forgetPhoto(key = KEY) {
  try {
    await run('readwrite', (s) => s.delete(key));
  } catch {
    /* nothing to forget */
  }
}
// The photo being opened: the same record under its own key.
export const saveOpening = (photo) => savePhoto(photo, OPENING);
export const loadOpening = () => loadPhoto(OPENING).catch(() => null);
export const forgetOpening = () => forgetPhoto(OPENING);
