// The parameter form, generated from the specs that the Rust core exports: groups, labels
// with units, defaults, limits and help with the source all come from `specs()`; no value is
// typed here. Fields are keyed by their dotted path (`vehicle.body_mass_kg`,
// `flats.0.depth_m`), the same path the core's violations name.
//
// Each field is shown and typed in its display unit (the spec's `display_unit`: a flat's
// depth in mm) while the tree it reads stays in SI: the conversions are the core's
// (`toDisplay`, `fromDisplay`: the decimal point moved, exact both ways).

import { toDisplay, fromDisplay } from './pkg/railvib.js';
import { el } from './ui.js';

const LIST_PREFIX = 'flats[].';

const idOf = (path) => `f-${path.replaceAll('.', '-')}`;

function withUnit(value, spec) {
  return spec.display_unit ? `${value} ${spec.display_unit}` : `${value}`;
}

/** A spec number in the field's display unit, as text. */
const shown = (x, spec) => (x === null || x === undefined ? '' : toDisplay(x, spec.display_exponent ?? 0));

/** One field: label (with unit), input or select, error line, help line (with source). */
function field(spec, path, value) {
  const id = idOf(path);
  const label = el('label', { for: id }, spec.label);
  if (spec.display_unit) label.append(' ', el('span', { class: 'unit', text: `(${spec.display_unit})` }));
  let input;
  if (spec.kind === 'choice') {
    input = el('select', { id, name: path });
    for (const option of spec.options) input.append(el('option', { value: option, text: option }));
    input.value = value;
  } else {
    input = el('input', {
      id,
      name: path,
      type: 'number',
      inputmode: spec.kind === 'integer' ? 'numeric' : 'decimal',
      step: spec.kind === 'integer' ? 1 : 'any',
      min: shown(spec.min, spec),
      max: shown(spec.max, spec),
      value: shown(value, spec),
    });
    input.dataset.exponent = String(spec.display_exponent ?? 0);
  }
  input.dataset.kind = spec.kind;
  input.setAttribute('aria-describedby', `${id}-err ${id}-help`);
  const limits = spec.kind === 'choice'
    ? `one of ${spec.options.join(', ')}`
    : `from ${withUnit(shown(spec.min, spec), spec)} to ${withUnit(shown(spec.max, spec), spec)}`;
  const deflt = spec.kind === 'choice' ? spec.default : withUnit(shown(spec.default, spec), spec);
  const help = el('p', { class: 'help', id: `${id}-help` },
    `${spec.help} `,
    el('span', { class: 'meta', text: `Default ${deflt}, ${limits}. Source: ${spec.source}.` }),
    el('span', { class: 'meta live', hidden: true }));
  const error = el('p', { class: 'error', id: `${id}-err`, hidden: true });
  return el('div', { class: 'field', 'data-path': path }, label, input, error, help);
}

/**
 * Builds the form into `form` and returns an object that reads it and marks violations.
 * `onChange()` is called after every edit (typing, choosing, adding or removing a flat).
 */
export function buildForm(form, specs, defaults, onChange, parseMeasured) {
  let measured = null;
  let measuredRefusal = null; // why the last profile file was refused, kept through every check
  const groups = new Map();
  for (const spec of specs) {
    if (!groups.has(spec.group)) groups.set(spec.group, []);
    groups.get(spec.group).push(spec);
  }
  const itemSpecs = specs.filter((s) => s.path.startsWith(LIST_PREFIX));
  const get = (tree, path) => path.split('.').reduce((node, k) => node?.[k], tree);
  let first = true;
  let flatList = null;
  let flatsError = null;
  let flatsGroup = null;

  const renderFlats = (flats) => {
    flatList.replaceChildren();
    flats.forEach((flat, i) => {
      const box = el('fieldset', { class: 'item', 'data-index': i },
        el('legend', { text: `Flat ${i + 1}` }));
      for (const spec of itemSpecs) {
        const key = spec.path.slice(LIST_PREFIX.length);
        box.append(field(spec, `flats.${i}.${key}`, flat[key]));
      }
      const remove = el('button', { type: 'button', class: 'remove', text: `Remove flat ${i + 1}` });
      remove.addEventListener('click', () => {
        const now = read().flats;
        now.splice(i, 1);
        renderFlats(now);
        onChange();
      });
      box.append(remove);
      flatList.append(box);
    });
    if (flats.length === 0) {
      flatList.append(el('p', { class: 'note', text: 'No flats: every wheel is round.' }));
    }
  };

  for (const [group, members] of groups) {
    const details = el('details', { class: 'group', open: first || members[0].path.startsWith(LIST_PREFIX) || members[0].path.startsWith('simulation.') });
    first = false;
    details.append(el('summary', { text: group }));
    if (members[0].path.startsWith(LIST_PREFIX)) {
      flatsGroup = details;
      flatsError = el('p', { class: 'error', id: 'flats-err', hidden: true });
      flatList = el('div', { class: 'items' });
      const add = el('button', { type: 'button', class: 'add', text: 'Add a flat' });
      add.addEventListener('click', () => {
        const now = read().flats;
        const fresh = {};
        for (const spec of itemSpecs) fresh[spec.path.slice(LIST_PREFIX.length)] = spec.default;
        now.push(fresh);
        renderFlats(now);
        flatList.lastElementChild?.querySelector('input, select')?.focus();
        onChange();
      });
      details.append(flatsError, flatList, add);
      renderFlats(defaults.flats ?? []);
    } else {
      const box = el('div', { class: 'fields' });
      for (const spec of members) box.append(field(spec, spec.path, get(defaults, spec.path)));
      details.append(box);
      if (members[0].path.startsWith('irregularity.')) details.append(measuredUpload());
    }
    form.append(details);
  }

  /** The CSV upload of a measured profile (used when the kind is `measured`). */
  function measuredUpload() {
    const id = 'f-irregularity-measured';
    const note = el('p', { class: 'help', id: `${id}-help`, text: 'No measured profile loaded. CSV columns x_m,left_m,right_m; used when the kind is "measured". A measured profile does not travel in a shared link.' });
    const error = el('p', { class: 'error', id: `${id}-err`, hidden: true });
    const input = el('input', { id, type: 'file', accept: '.csv,text/csv,text/plain', 'aria-describedby': `${id}-err ${id}-help` });
    input.dataset.skip = 'true';
    input.addEventListener('change', async (e) => {
      e.stopPropagation();
      const file = input.files?.[0];
      if (!file) return;
      try {
        measured = parseMeasured(await file.text());
        measuredRefusal = null;
        note.textContent = `Loaded ${file.name}: ${measured.x_m.length} points from x = ${measured.x_m[0]} m to ${measured.x_m.at(-1)} m. Not carried by a shared link.`;
      } catch (err) {
        measured = null;
        measuredRefusal = `${file.name} was refused: ${err.message ?? String(err)}`;
        note.textContent = 'No measured profile loaded. CSV columns x_m,left_m,right_m; used when the kind is "measured".';
      }
      showRefusal(error);
      onChange();
    });
    return el('div', { class: 'field', 'data-path': 'irregularity.measured' },
      el('label', { for: id, text: 'Measured profile (CSV)' }), input, error, note);
  }

  /** The refusal of the last profile file, first in the upload's error line. */
  function showRefusal(error) {
    error.replaceChildren();
    if (measuredRefusal) error.append(measuredRefusal);
    error.hidden = !measuredRefusal;
  }

  /** Puts the values of `params` into the form (the flats list as given; a measured profile
   * the tree carries, as from a parameter file, becomes the loaded profile). */
  function load(params) {
    renderFlats(params.flats ?? []);
    for (const input of form.querySelectorAll('input:not([data-skip]), select')) {
      const v = get(params, input.name);
      if (v === undefined || v === null) continue;
      input.value = input.dataset.kind === 'choice' ? String(v) : toDisplay(v, Number(input.dataset.exponent));
    }
    if (params.irregularity?.measured) {
      measured = params.irregularity.measured;
      measuredRefusal = null;
      form.querySelector('#f-irregularity-measured-help').textContent = `Loaded with the parameters: ${measured.x_m.length} points from x = ${measured.x_m[0]} m to ${measured.x_m.at(-1)} m.`;
    }
  }

  const hasMeasured = () => measured !== null;

  form.addEventListener('input', () => onChange());
  form.addEventListener('change', () => onChange());
  form.addEventListener('submit', (e) => e.preventDefault());

  /** The parameter tree as the form holds it; an unreadable number is null. */
  function read() {
    const params = structuredClone(defaults);
    params.flats = [];
    for (const input of form.querySelectorAll('input:not([data-skip]), select')) {
      const raw = input.value;
      // A number in its display unit, read back to SI by the core; unreadable: null.
      const value = input.dataset.kind === 'choice'
        ? raw
        : fromDisplay(raw, Number(input.dataset.exponent)) ?? null;
      const parts = input.name.split('.');
      let node = params;
      for (let k = 0; k < parts.length - 1; k++) {
        const key = /^\d+$/.test(parts[k]) ? Number(parts[k]) : parts[k];
        node[key] ??= {};
        node = node[key];
      }
      node[parts.at(-1)] = value;
    }
    if (params.irregularity?.kind === 'measured' && measured) params.irregularity.measured = measured;
    return params;
  }

  /**
   * Marks every violated field with its reason: `violations` as `explainViolations` tells
   * them ({path, label, value, constraint, suggestion}, in the field's display unit). Returns
   * the violations no field shows.
   */
  function mark(violations) {
    for (const f of form.querySelectorAll('.field.invalid')) {
      f.classList.remove('invalid');
      f.querySelector('input, select')?.removeAttribute('aria-invalid');
      const err = f.querySelector('.error');
      err.hidden = true;
      err.replaceChildren();
    }
    const upload = form.querySelector('#f-irregularity-measured-err');
    if (upload) showRefusal(upload);
    flatsError.hidden = true;
    flatsError.textContent = '';
    const elsewhere = [];
    for (const v of violations) {
      const box = form.querySelector(`.field[data-path="${CSS.escape(v.path)}"]`);
      if (box) {
        box.classList.add('invalid');
        box.querySelector('input, select')?.setAttribute('aria-invalid', 'true');
        const err = box.querySelector('.error');
        const text = `${v.constraint} (is ${v.value})`;
        if (err.childNodes.length) err.append('; ', text);
        else err.append(text);
        // A value the core says would do (the largest stable time step): one click sets it.
        if (v.suggestion != null) {
          const input = box.querySelector('input');
          const use = el('button', { type: 'button', class: 'suggest', text: `Use ${v.suggestion}` });
          use.addEventListener('click', () => {
            input.value = v.suggestion;
            input.dispatchEvent(new Event('input', { bubbles: true }));
            input.focus();
          });
          err.append(' ', use);
        }
        err.hidden = false;
        box.closest('details').open = true;
      } else if (v.path === 'flats') {
        flatsError.textContent = `${v.constraint} (is ${v.value})`;
        flatsError.hidden = false;
        flatsGroup.open = true;
      } else {
        elsewhere.push(v);
      }
    }
    return elsewhere;
  }

  /** Opens the group of the field at `path` (or the flats' group) and puts the focus in it. */
  function focusField(path) {
    const box = form.querySelector(`.field[data-path="${CSS.escape(path)}"]`) ?? (path.startsWith('flats') ? flatsGroup : null);
    if (!box) return false;
    const group = box.closest('details.group') ?? box;
    group.open = true;
    for (let d = form.parentElement?.closest('details'); d; d = d.parentElement?.closest('details')) d.open = true;
    const target = box.querySelector('input, select, button') ?? box.querySelector('summary');
    target?.focus({ preventScroll: true });
    box.scrollIntoView({ block: 'center' });
    return true;
  }

  /** A note under the field at `path` (its help line), computed by the core: '' hides it. */
  function note(path, text) {
    const live = form.querySelector(`.field[data-path="${CSS.escape(path)}"] .help .live`);
    if (!live) return;
    live.textContent = text;
    live.hidden = !text;
  }

  return { read, mark, load, hasMeasured, focusField, note };
}
