// embed-example.mjs - wires web/embed-example.html: imports the custom
// element, reports its events, and changes attributes from the controls.
import './lib/wholetone-image.mjs';

const $ = (id) => document.getElementById(id);

for (const el of document.querySelectorAll('wholetone-image')) {
  const status = $(`${el.id}-status`);
  el.addEventListener('wholetone-done', (e) => {
    const { width, height, regions, progress } = e.detail;
    status.textContent = `${width}×${height}, ${regions} regions, energy ${progress.best.total.toFixed(4)} after ${progress.steps} steps.`;
  });
  el.addEventListener('wholetone-error', (e) => {
    status.textContent = `Error: ${e.detail.message}`;
  });
}

$('cat-target').addEventListener('input', (e) => {
  $('cat-target-out').value = e.target.value;
});
$('cat-target').addEventListener('change', (e) => $('cat').setAttribute('target-area', e.target.value));
$('coffee-seed').addEventListener('click', () => {
  const el = $('coffee');
  el.setAttribute('seed', String(Number(el.getAttribute('seed') || 1) + 1));
});
