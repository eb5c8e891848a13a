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
        document.createTextNode(name === 'col' ? 'colour' : name === 'opp' ? 'opposite' : name),
      );
      legend.append(item);
    }
  }
  function draw() {
    const ctx = canvas.getContext('2d');
    const w = canvas.width,
      h = canvas.height,
      pad = 4;
    ctx.clearRect(0, 0, w, h);
    ctx.strokeStyle = '#ccc';
    ctx.lineWidth = 1;
    ctx.strokeRect(0.5, 0.5, w - 1, h - 1);
    if (points.length < 2) return;
    const s0 = points[0].steps,
      s1 = Math.max(s0 + 1, points[points.length - 1].steps);
    const x = (s) => pad + ((s - s0) / (s1 - s0)) * (w - 2 * pad);
    let emax = 1e-9;
    for (const p of points) for (const [k] of SERIES) emax = Math.max(emax, p.best[k]);
    const y = (v) => h - pad - (v / emax) * (h - 2 * pad);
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
    const yt = (v) => h - pad - ((v - tmin) / (tmax - tmin)) * (h - 2 * pad);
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
