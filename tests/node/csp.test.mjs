// The page's security contract (issue 9, "The page"): web/index.html carries
// a Content-Security-Policy meta tag that allows only the page's own origin
// (plus 'wasm-unsafe-eval' for WebAssembly compilation; images may also come
// from blob: and data: URLs, which are the user's own files and canvases),
// no HTML file under web/ has inline scripts or inline event handlers, and
// no hand-written script (web/app, web/worker, web/protocol.js) uses eval,
// new Function or string timers. The generated emscripten runtime
// web/engine/wholetone.js is excluded: embind builds its invokers with
// new Function; it runs inside the worker, which the document's meta CSP
// does not govern.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import path from 'node:path';
import { root } from './support.mjs';

const web = path.join(root, 'web');
function walk(dir, out = []) {
  for (const name of readdirSync(dir)) {
    const p = path.join(dir, name);
    if (statSync(p).isDirectory()) walk(p, out);
    else out.push(p);
  }
  return out;
}
const files = walk(web).filter((p) => !p.startsWith(path.join(web, 'engine') + path.sep));

test('index.html has a CSP meta tag allowing only self (+ wasm-unsafe-eval)', () => {
  const html = readFileSync(path.join(web, 'index.html'), 'utf8');
  const m = html.match(/<meta\s+http-equiv="Content-Security-Policy"\s+content="([^"]+)"/i);
  assert.ok(m, 'no Content-Security-Policy meta tag');
  const directives = new Map(
    m[1]
      .split(';')
      .map((d) => d.trim())
      .filter(Boolean)
      .map((d) => {
        const [k, ...v] = d.split(/\s+/);
        return [k, v];
      }),
  );
  assert.deepEqual(directives.get('default-src'), ["'self'"]);
  for (const [name, sources] of directives) {
    for (const s of sources) {
      const allowed =
        s === "'self'" ||
        s === "'none'" ||
        (s === "'wasm-unsafe-eval'" && name === 'script-src') ||
        ((s === 'blob:' || s === 'data:') && name === 'img-src');
      assert.ok(allowed, `${name} allows ${s}`);
    }
  }
  assert.deepEqual(directives.get('object-src'), ["'none'"]);
  assert.doesNotMatch(m[1], /'unsafe-inline'|'unsafe-eval'|\*|https?:/);
});

test('no inline scripts or inline event handlers in any page under web/', () => {
  const pages = files.filter((p) => p.endsWith('.html'));
  assert.ok(pages.length >= 1);
  for (const p of pages) {
    const html = readFileSync(p, 'utf8');
    for (const s of html.matchAll(/<script\b([^>]*)>([\s\S]*?)<\/script>/gi)) {
      assert.match(s[1], /\ssrc=/, `${p}: inline <script>`);
      assert.equal(s[2].trim(), '', `${p}: script with a body`);
    }
    assert.doesNotMatch(html, /<[^>]+\son[a-z]+\s*=/i, `${p}: inline event handler`);
    assert.doesNotMatch(html, /javascript:/i, `${p}: javascript: URL`);
  }
});

test('no eval, new Function, string timers or inline handlers in hand-written scripts', () => {
  const scripts = files.filter((p) => p.endsWith('.js') || p.endsWith('.mjs'));
  assert.ok(scripts.some((p) => p.includes(`${path.sep}app${path.sep}`)));
  assert.ok(scripts.some((p) => p.includes(`${path.sep}worker${path.sep}`)));
  for (const p of scripts) {
    // Drop comments so documentation may mention the words.
    const src = readFileSync(p, 'utf8')
      .replace(/\/\*[\s\S]*?\*\//g, '')
      .replace(/(^|[^:])\/\/.*$/gm, '$1');
    assert.doesNotMatch(src, /\beval\s*\(/, `${p}: eval`);
    assert.doesNotMatch(src, /\bnew\s+Function\b|\bFunction\s*\(/, `${p}: new Function`);
    assert.doesNotMatch(src, /\bset(Timeout|Interval)\s*\(\s*['"`]/, `${p}: string timer`);
    assert.doesNotMatch(src, /setAttribute\(\s*['"]on/i, `${p}: inline handler attribute`);
    assert.doesNotMatch(src, /innerHTML\s*=[^;]*\son[a-z]+\s*=/i, `${p}: handler in innerHTML`);
  }
});
