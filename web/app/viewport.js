// viewport.js - how the picture is shown: zoom (wheel, buttons, fit, 1:1),
// pan (drag with the pan tool, a held Space key or the middle button; arrow
// keys on the focused picture), the before/after split (original left of a
// draggable, keyboard-operable divider, the current result right of it) and
// the light/dark background, kept in localStorage ("wholetone-ui").
//
// Every canvas inside .canvas-wrap (the picture, the fix marks, overlays
// added later) is laid out the same way: CSS size = the picture's pixels
// (the working copy's size; an overlay with more pixels, such as the
// photo-sized feature overlay, is drawn into the same box), moved and
// scaled by one transform. getBoundingClientRect() includes that transform,
// so main.js's click-to-fix mapping stays exact at any zoom. While panning,
// pointer and click events are stopped before they reach the picture, so a
// pan never fixes or paints.
const UI_KEY = 'wholetone-ui';
const MAX_SCALE = 32;
const STEP = 1.5;

export function initViewport() {
  const $ = (id) => document.getElementById(id);
  const wrap = $('drop'),
    view = $('view');
  const original = document.createElement('canvas');
  original.id = 'split-original';
  original.setAttribute('aria-hidden', 'true');
  view.after(original);
  const divider = document.createElement('div');
  divider.id = 'split-divider';
  divider.tabIndex = 0;
  divider.hidden = true;
  divider.setAttribute('role', 'slider');
  divider.setAttribute('aria-label', 'Before/after divider: original on the left, result on the right');
  divider.setAttribute('aria-valuemin', '0');
  divider.setAttribute('aria-valuemax', '100');
  wrap.append(divider);

  const ui = loadUi();
  let scale = 1,
    tx = 0,
    ty = 0,
    fit = true;
  let panTool = false,
    spaceHeld = false,
    pointerInside = false;
  let drag = null; // {id, x, y, tx, ty, moved} while panning
  let suppressClick = false;

  // ---- layout ---------------------------------------------------------------
  const imgW = () => view.width,
    imgH = () => view.height;
  function fitScale() {
    // The wrapper's size comes from the page's layout (the picture fills the
    // space beside or above the controls), not from the picture.
    const w = wrap.clientWidth || 1,
      h = wrap.clientHeight || 1;
    return Math.min(w / imgW(), h / imgH());
  }
  function clampPan() {
    const w = wrap.clientWidth,
      h = wrap.clientHeight;
    const sw = imgW() * scale,
      sh = imgH() * scale;
    tx = sw <= w ? (w - sw) / 2 : Math.min(0, Math.max(w - sw, tx));
    ty = sh <= h ? (h - sh) / 2 : Math.min(0, Math.max(h - sh, ty));
    tx = Math.round(tx);
    ty = Math.round(ty);
  }
  function layout() {
    const f = fitScale();
    if (fit) scale = f;
    scale = Math.min(MAX_SCALE, Math.max(Math.min(f, 1), scale));
    clampPan();
    const t = `translate(${tx}px, ${ty}px) scale(${scale})`;
    for (const c of wrap.querySelectorAll(':scope > canvas')) {
      c.style.width = `${imgW()}px`;
      c.style.height = `${imgH()}px`;
      c.style.transform = t;
      c.style.imageRendering = scale > 1 ? 'pixelated' : 'auto';
    }
    $('zoom-level').textContent = `${Math.round(scale * 100)}%`;
    wrap.dataset.scale = String(scale);
    wrap.classList.toggle('pan-ready', panTool || spaceHeld);
    layoutSplit();
  }
  function zoomTo(s, cx, cy) {
    // cx, cy: the wrap point that stays put
    const x = cx ?? wrap.clientWidth / 2,
      y = cy ?? wrap.clientHeight / 2;
    const u = (x - tx) / scale,
      v = (y - ty) / scale;
    fit = false;
    scale = Math.min(MAX_SCALE, Math.max(Math.min(fitScale(), 1), s));
    tx = x - u * scale;
    ty = y - v * scale;
    layout();
  }
  function showFit() {
    fit = true;
    layout();
  }

  // ---- split --------------------------------------------------------------
  function layoutSplit() {
    const on = Boolean(ui.split);
    original.hidden = !on || !original.width;
    divider.hidden = !on;
    $('split-toggle').setAttribute('aria-pressed', String(on));
    if (!on) return;
    const w = wrap.clientWidth;
    const sx = ui.splitPos * w; // the divider on screen (wrap px)
    const cx = Math.max(0, Math.min(imgW(), (sx - tx) / scale)); // in image pixels
    original.style.clipPath = `inset(0 ${imgW() - cx}px 0 0)`;
    divider.style.left = `${sx}px`;
    divider.setAttribute('aria-valuenow', String(Math.round(ui.splitPos * 100)));
    divider.setAttribute('aria-valuetext', `${Math.round(ui.splitPos * 100)}% original`);
  }
  function setSplit(on) {
    ui.split = on;
    if (on) {
      // The split compares the original with the result: show the result.
      const r = document.querySelector('input[name=view][value=result]');
      if (r && !r.checked) {
        r.checked = true;
        r.dispatchEvent(new Event('change'));
      }
    }
    saveUi(ui);
    layout();
  }
  function setSplitPos(p) {
    ui.splitPos = Math.max(0, Math.min(1, p));
    saveUi(ui);
    layoutSplit();
  }
  const showOriginal = ({ width, height, pixels }) => {
    original.width = width;
    original.height = height;
    original
      .getContext('2d')
      .putImageData(new ImageData(new Uint8ClampedArray(pixels.slice(0)), width, height), 0, 0);
    layout();
  };
  document.addEventListener('wholetone:photo', (e) => showOriginal(e.detail));
  document.addEventListener('wholetone:restored', (e) => {
    if (e.detail?.photo) showOriginal(e.detail.photo);
  });
  for (const r of document.querySelectorAll('input[name=view]'))
    r.addEventListener('change', () => {
      if (r.value !== 'result' && ui.split) setSplit(false);
    });
  divider.addEventListener('pointerdown', (e) => {
    e.preventDefault();
    e.stopPropagation();
    divider.setPointerCapture(e.pointerId);
    divider.focus();
    const move = (ev) => {
      const r = wrap.getBoundingClientRect();
      setSplitPos((ev.clientX - r.left) / r.width);
    };
    const up = () => {
      divider.removeEventListener('pointermove', move);
      divider.removeEventListener('pointerup', up);
      divider.removeEventListener('pointercancel', up);
    };
    divider.addEventListener('pointermove', move);
    divider.addEventListener('pointerup', up);
    divider.addEventListener('pointercancel', up);
  });
  divider.addEventListener('click', (e) => e.stopPropagation());
  divider.addEventListener('keydown', (e) => {
    const step = e.shiftKey ? 0.1 : 0.01;
    const to = {
      ArrowLeft: ui.splitPos - step,
      ArrowDown: ui.splitPos - step,
      ArrowRight: ui.splitPos + step,
      ArrowUp: ui.splitPos + step,
      Home: 0,
      End: 1,
      PageDown: ui.splitPos - 0.1,
      PageUp: ui.splitPos + 0.1,
    }[e.key];
    if (to === undefined) return;
    e.preventDefault();
    e.stopPropagation();
    setSplitPos(to);
  });

  // ---- zoom and pan ---------------------------------------------------------
  $('zoom-in').addEventListener('click', () => zoomTo(scale * STEP));
  $('zoom-out').addEventListener('click', () => zoomTo(scale / STEP));
  $('zoom-fit').addEventListener('click', showFit);
  $('zoom-1').addEventListener('click', () => zoomTo(1));
  $('pan-tool').addEventListener('click', () => {
    panTool = !panTool;
    $('pan-tool').setAttribute('aria-pressed', String(panTool));
    layout();
  });
  $('split-toggle').addEventListener('click', () => setSplit(!ui.split));
  wrap.addEventListener(
    'wheel',
    (e) => {
      if (!imgW()) return;
      e.preventDefault();
      const r = wrap.getBoundingClientRect();
      const factor = Math.pow(2, -Math.max(-3, Math.min(3, e.deltaY / 100)) / 2);
      zoomTo(scale * factor, e.clientX - r.left, e.clientY - r.top);
    },
    { passive: false },
  );
  // Two fingers: pinch to zoom around their midpoint (and move it to pan).
  const touches = new Map();
  let pinch = null; // {dist, mid, scale, tx, ty} at the start of the pinch
  const touchInfo = () => {
    const [a, b] = [...touches.values()];
    const r = wrap.getBoundingClientRect();
    return {
      dist: Math.hypot(a.x - b.x, a.y - b.y) || 1,
      mid: { x: (a.x + b.x) / 2 - r.left, y: (a.y + b.y) / 2 - r.top },
    };
  };
  wrap.addEventListener(
    'pointerdown',
    (e) => {
      if (e.pointerType !== 'touch') return;
      touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (touches.size === 2) {
        e.stopPropagation();
        drag = null;
        pinch = Object.assign(touchInfo(), { scale, tx, ty });
      }
    },
    true,
  );
  wrap.addEventListener(
    'pointermove',
    (e) => {
      if (!touches.has(e.pointerId)) return;
      touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (!pinch || touches.size !== 2) return;
      e.stopPropagation();
      const now = touchInfo();
      const s = Math.min(MAX_SCALE, Math.max(Math.min(fitScale(), 1), (pinch.scale * now.dist) / pinch.dist));
      const u = (pinch.mid.x - pinch.tx) / pinch.scale,
        v = (pinch.mid.y - pinch.ty) / pinch.scale;
      fit = false;
      scale = s;
      tx = now.mid.x - u * s;
      ty = now.mid.y - v * s;
      layout();
    },
    true,
  );
  const touchEnd = (e) => {
    if (!touches.delete(e.pointerId)) return;
    if (pinch) {
      e.stopPropagation();
      suppressClick = true; // lifting the fingers is not a tap
      setTimeout(() => {
        suppressClick = false;
      }, 350);
      if (touches.size === 0) pinch = null;
    }
  };
  wrap.addEventListener('pointerup', touchEnd, true);
  wrap.addEventListener('pointercancel', touchEnd, true);
  const panning = (e) => panTool || spaceHeld || e.button === 1;
  // Capture phase: a pan gesture never reaches the picture's own handlers.
  wrap.addEventListener(
    'pointerdown',
    (e) => {
      if (e.target === divider || pinch || !panning(e)) return;
      e.preventDefault();
      e.stopPropagation();
      wrap.setPointerCapture(e.pointerId);
      drag = { id: e.pointerId, x: e.clientX, y: e.clientY, tx, ty };
      wrap.classList.add('panning');
    },
    true,
  );
  wrap.addEventListener(
    'pointermove',
    (e) => {
      if (!drag || pinch || e.pointerId !== drag.id) return;
      e.stopPropagation();
      fit = false;
      tx = drag.tx + e.clientX - drag.x;
      ty = drag.ty + e.clientY - drag.y;
      layout();
    },
    true,
  );
  const endDrag = (e) => {
    if (!drag || e.pointerId !== drag.id) return;
    e.stopPropagation();
    drag = null;
    suppressClick = true;
    setTimeout(() => {
      suppressClick = false;
    }, 0);
    wrap.classList.remove('panning');
  };
  wrap.addEventListener('pointerup', endDrag, true);
  wrap.addEventListener('pointercancel', endDrag, true);
  wrap.addEventListener(
    'click',
    (e) => {
      if (panTool || spaceHeld || suppressClick) {
        e.stopPropagation();
        e.preventDefault();
      }
    },
    true,
  );
  wrap.addEventListener('auxclick', (e) => {
    if (e.button === 1) e.preventDefault();
  });
  wrap.addEventListener('pointerenter', () => {
    pointerInside = true;
  });
  wrap.addEventListener('pointerleave', () => {
    pointerInside = false;
  });
  // Space held with the pointer over the picture: pan (it does not fix then).
  const typing = (el) =>
    el && (el.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA', 'BUTTON'].includes(el.tagName));
  document.addEventListener(
    'keydown',
    (e) => {
      if (e.key !== ' ' || !pointerInside || typing(e.target)) return;
      e.preventDefault();
      e.stopPropagation();
      if (!spaceHeld) {
        spaceHeld = true;
        layout();
      }
    },
    true,
  );
  document.addEventListener(
    'keyup',
    (e) => {
      if (e.key === ' ' && spaceHeld) {
        spaceHeld = false;
        layout();
      }
    },
    true,
  );
  view.addEventListener('keydown', (e) => {
    const d = 0.1 * Math.min(wrap.clientWidth, wrap.clientHeight);
    const moves = { ArrowLeft: [d, 0], ArrowRight: [-d, 0], ArrowUp: [0, d], ArrowDown: [0, -d] };
    if (moves[e.key] && !e.shiftKey) {
      fit = false;
      tx += moves[e.key][0];
      ty += moves[e.key][1];
      layout();
    } else if (e.key === '+' || e.key === '=') zoomTo(scale * STEP);
    else if (e.key === '-') zoomTo(scale / STEP);
    else if (e.key === '0') showFit();
    else if (e.key === '1') zoomTo(1);
    else return;
    e.preventDefault();
  });

  // ---- background -------------------------------------------------------------
  function applyBackground() {
    document.documentElement.dataset.background = ui.background;
    const b = $('background-toggle');
    b.setAttribute('aria-pressed', String(ui.background === 'dark'));
    b.textContent = ui.background === 'dark' ? 'Light background' : 'Dark background';
  }
  $('background-toggle').addEventListener('click', () => {
    ui.background = ui.background === 'dark' ? 'light' : 'dark';
    saveUi(ui);
    applyBackground();
  });

  // New images, new canvases (overlays added by other modules) and resizes.
  new MutationObserver(() => {
    fit = true;
    layout();
  }).observe(view, { attributes: true, attributeFilter: ['width', 'height'] });
  new MutationObserver(layout).observe(wrap, { childList: true });
  let lastSize = '';
  new ResizeObserver(() => {
    const size = `${wrap.clientWidth}x${wrap.clientHeight}`;
    if (size !== lastSize) {
      lastSize = size;
      layout();
    }
  }).observe(wrap);
  window.addEventListener('resize', layout);
  applyBackground();
  layout();
  return {
    layout,
    zoomTo,
    showFit,
    get scale() {
      return scale;
    },
  };
}

function loadUi() {
  const ui = { background: 'light', split: false, splitPos: 0.5 };
  try {
    const s = JSON.parse(localStorage.getItem(UI_KEY) || '{}');
    if (s && typeof s === 'object') {
      if (s.background === 'dark' || s.background === 'light') ui.background = s.background;
      if (typeof s.split === 'boolean') ui.split = s.split;
      if (Number.isFinite(s.splitPos) && s.splitPos >= 0 && s.splitPos <= 1) ui.splitPos = s.splitPos;
    }
  } catch {
    /* a malformed entry: defaults */
  }
  return ui;
}
function saveUi(ui) {
  try {
    localStorage.setItem(UI_KEY, JSON.stringify(ui));
  } catch {
    /* storage disabled */
  }
}
