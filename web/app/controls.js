// controls.js - builds form controls from the engine's parameter registry
// (paramSpecs()), so the page's sliders, ranges, defaults and labels are
// exactly the CLI's flags.
//
// createControl(spec, onChange, options) -> {element, get, set, spec}
//   onChange(name, value, committed)  committed: false while a slider moves
//   options.note  optional {text, title}: how a change takes effect, shown
//                 next to the label (e.g. "applies live"; registry.js)
//   options.idPrefix  prefixes the element ids (two controls of one parameter)
// Each control has a .why line (empty until the page explains why a change
// left the picture as it was) and a number box with a label of its own.
const WIDE = 2500; // more slider positions than this: a number box only

export function createControl(spec, onChange, options = {}) {
  const wrap = document.createElement('div');
  wrap.className = 'param';
  wrap.dataset.param = spec.name;
  const id = `${options.idPrefix || ''}p-${spec.name}`;
  const describedBy = [`${id}-help`];
  const head = document.createElement('div');
  head.className = 'head';
  const label = document.createElement('label');
  label.htmlFor = id;
  label.textContent = spec.label;
  head.append(label);
  if (options.note) {
    const note = document.createElement('span');
    note.className = 'apply';
    note.id = `${id}-apply`;
    describedBy.push(note.id);
    note.dataset.apply = spec.apply;
    note.textContent = options.note.text;
    note.title = options.note.title;
    head.append(note);
  }
  wrap.append(head);
  const row = document.createElement('div');
  row.className = 'row';
  let get, set;
  if (spec.type === 'enum') {
    const sel = document.createElement('select');
    sel.id = id;
    spec.choices.forEach((c) => sel.append(new Option(c, c)));
    sel.addEventListener('change', () => onChange(spec.name, sel.value, true));
    row.append(sel);
    get = () => sel.value;
    set = (v) => {
      sel.value = typeof v === 'number' ? spec.choices[v] : v;
    };
  } else if (spec.type === 'bool') {
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.id = id;
    box.addEventListener('change', () => onChange(spec.name, box.checked ? 1 : 0, true));
    row.append(box);
    get = () => (box.checked ? 1 : 0);
    set = (v) => {
      box.checked = Boolean(Number(v));
    };
  } else {
    const num = document.createElement('input');
    num.type = 'number';
    num.min = spec.min;
    num.max = spec.max;
    num.step = spec.type === 'int' ? Math.max(1, spec.step) : spec.step;
    const positions = (spec.max - spec.min) / spec.step;
    let range = null;
    if (positions <= WIDE) {
      range = document.createElement('input');
      range.type = 'range';
      range.min = spec.min;
      range.max = spec.max;
      range.step = spec.step;
      range.id = id;
      num.id = `${id}-number`;
      const numLabel = document.createElement('label');
      numLabel.htmlFor = num.id;
      numLabel.className = 'visually-hidden';
      numLabel.textContent = `${spec.label} (number)`;
      row.append(numLabel);
      range.addEventListener('input', () => {
        num.value = range.value;
        onChange(spec.name, Number(range.value), false);
      });
      range.addEventListener('change', () => onChange(spec.name, Number(range.value), true));
      row.append(range);
    } else {
      num.id = id;
    }
    num.addEventListener('change', () => {
      if (num.value === '' || !Number.isFinite(Number(num.value))) return;
      if (range) range.value = num.value;
      onChange(spec.name, Number(num.value), true);
    });
    row.append(num);
    get = () => Number(num.value);
    set = (v) => {
      num.value = v;
      if (range) range.value = v;
    };
  }
  wrap.append(row);
  const help = document.createElement('p');
  help.className = 'help';
  help.id = `${id}-help`;
  help.textContent = spec.help;
  wrap.append(help);
  // Why a change left the picture as it was (main.js: no silent controls).
  const why = document.createElement('p');
  why.className = 'why';
  why.id = `${id}-why`;
  why.setAttribute('aria-live', 'polite');
  describedBy.push(why.id);
  wrap.append(why);
  for (const el of wrap.querySelectorAll('input, select'))
    if (el.type !== 'hidden') el.setAttribute('aria-describedby', describedBy.join(' '));
  set(spec.default);
  return { element: wrap, get, set, spec };
}
