// chart.js - the live energy chart: the best total energy, each term, and
// the temperature (log scale, right axis) over the optimiser's steps, drawn
// on a canvas (no charting dependency).
const SERIES = [
  ['total', '#111', 2.5],
  ['col', '#1f77b4', 1.2],
  ['area', '#2ca02c', 1.2],
  ['alike', '#d62728', 1.2],
  ['opp', '#9467bd', 1.2],
  ['group', '#8c564b', 1.2],
];
const MAX_POINTS = 2000;

export function createEnergyChart(canvas, legend) {
  let points = []; // {steps, temperature, best: {...}}
  if (legend) {
    legend.innerHTML = '';
    for (const [name, colour] of [...SERIES, ['temperature', '#ff7f0e']]) {
      const item = document.createElement('span');
      item.className = 'legend-item';
      const sw = document.createElement('i');
      sw.style.background = colour;
      item.append(
        sw,
        document.createTextNode(
          { col: 'colour', area: 'black area', alike: 'edges', opp: 'similar neighbours', group: 'features' }[
            name
          ] || name,
        ),
      );
      legend.append(item);
    }
  }
  // Labelled axes: steps along the bottom, energy on the left (0 to the
  // largest value drawn), temperature on a log scale on the right.
  function draw() {
    const ctx = canvas.getContext('2d');
    const w = canvas.width,
      h = canvas.height;
    const left = 64,
      right = 64,
      top = 10,
      bottom = 34;
    const pw = w - left - right,
      ph = h - top - bottom;
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, w, h);
    ctx.strokeStyle = '#bbb';
    ctx.lineWidth = 1;
    ctx.strokeRect(left + 0.5, top + 0.5, pw - 1, ph - 1);
    ctx.fillStyle = '#333';
    ctx.font = '13px system-ui, sans-serif';
    ctx.textBaseline = 'middle';
    ctx.save();
    ctx.translate(14, top + ph / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('energy (lower: better)', 0, 0);
    ctx.restore();
    ctx.save();
    ctx.translate(w - 12, top + ph / 2);
    ctx.rotate(Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('temperature (log)', 0, 0);
    ctx.restore();
    ctx.textAlign = 'center';
    ctx.fillText('optimiser steps (temperature changes)', left + pw / 2, h - 10);
    if (points.length < 2) {
      ctx.fillText('The chart fills in while the optimiser runs.', left + pw / 2, top + ph / 2);
      return;
    }
    const s0 = points[0].steps,
      s1 = Math.max(s0 + 1, points[points.length - 1].steps);
    const x = (s) => left + ((s - s0) / (s1 - s0)) * pw;
    let emax = 1e-9;
    for (const p of points) for (const [k] of SERIES) emax = Math.max(emax, p.best[k]);
    const y = (v) => top + ph - (v / emax) * ph;
    ctx.textAlign = 'left';
    ctx.fillText(String(s0), left, h - 25);
    ctx.textAlign = 'right';
    ctx.fillText(String(s1), left + pw, h - 25);
    ctx.fillText(emax.toPrecision(2), left - 4, top + 6);
    ctx.fillText('0', left - 4, top + ph - 4);
    for (const [k, colour, width] of SERIES) {
      ctx.beginPath();
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      points.forEach((p, i) =>
        i ? ctx.lineTo(x(p.steps), y(p.best[k])) : ctx.moveTo(x(p.steps), y(p.best[k])),
      );
      ctx.stroke();
    }
    const lt = points.map((p) => Math.log10(Math.max(1e-6, p.temperature)));
    const tmin = Math.min(...lt),
      tmax = Math.max(tmin + 1e-6, ...lt);
    const yt = (v) => top + ph - ((v - tmin) / (tmax - tmin)) * ph;
    ctx.fillStyle = '#333';
    ctx.textAlign = 'left';
    ctx.fillText((10 ** tmax).toPrecision(2), left + pw + 4, top + 6);
    ctx.fillText((10 ** tmin).toPrecision(2), left + pw + 4, top + ph - 4);
    ctx.beginPath();
    ctx.strokeStyle = '#ff7f0e';
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 1.2;
    points.forEach((p, i) => (i ? ctx.lineTo(x(p.steps), yt(lt[i])) : ctx.moveTo(x(p.steps), yt(lt[i]))));
    ctx.stroke();
    ctx.setLineDash([]);
  }
  return {
    reset() {
      points = [];
      draw();
    },
    add(p) {
      if (points.length && p.steps < points[points.length - 1].steps) points = []; // a new run
      points.push({ steps: p.steps, temperature: p.temperature, best: p.best });
      if (points.length > MAX_POINTS) points = points.filter((_, i) => i % 2 === 0);
      draw();
    },
    get length() {
      return points.length;
    },
  };
}
