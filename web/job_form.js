// The submit form: the main parameters of a vibrated-packing job, prefilled with the defaults of
// `cubepack validate examples/default.json`, built into the job JSON that `cubepack run` reads. The server
// validates; its messages are shown next to the field they name.

import { ApiError, submitJob } from './server_api.js';
import { element } from './dom.js';

// Which two of frequency, amplitude and Γ the job gives; the server derives the third.
const kVibrationPairs = {
  'frequency+gamma': ['frequency', 'gamma'],
  'frequency+amplitude': ['frequency', 'amplitude'],
  'amplitude+gamma': ['amplitude', 'gamma'],
};

/** One form field: its dotted path in the job JSON is also its input's name and its error's key. */
const kFieldGroups = [
  { legend: 'Job', fields: [
    { path: 'name', label: 'Name', kind: 'text', value: 'default' },
    { path: 'seed', label: 'Random seed', kind: 'integer', value: 1 },
  ] },
  { legend: 'Particles', fields: [
    { path: 'particle.count', label: 'Number of cubes', kind: 'integer', value: 400 },
    { path: 'particle.side', label: 'Cube side', unit: 'm', kind: 'number', value: 0.01 },
    { path: 'particle.spheres_per_edge', label: 'Spheres per edge', kind: 'integer', value: 4 },
  ] },
  { legend: 'Friction', fields: [
    // The default job's friction: the one at which the pour gives the paper's random loose packing (README).
    { path: 'material.sliding_friction', label: 'Sliding friction μ_s, cubes', unit: '–', kind: 'number', value: 1.0 },
    { path: 'wall_material.sliding_friction', label: 'Sliding friction μ_s, walls', unit: '–', kind: 'number', value: 1.0 },
  ] },
  { legend: 'Container', fields: [
    { path: 'container.type', label: 'Type', kind: 'select', value: 'box',
      options: [['box', 'Box'], ['cylinder', 'Cylinder']] },
    { path: 'container.width', label: 'Width', unit: 'm', kind: 'number', value: 0.08, when: isBox },
    { path: 'container.depth', label: 'Depth', unit: 'm', kind: 'number', value: 0.08, when: isBox },
    { path: 'container.diameter', label: 'Diameter', unit: 'm', kind: 'number', value: 0.08, when: (f) => !isBox(f) },
    { path: 'container.periodic_xy', label: 'Periodic side walls', kind: 'checkbox', value: false, when: isBox },
  ] },
  { legend: 'Vibration', fields: [
    { path: 'vibration.axis', label: 'Axis', kind: 'select', value: 'z',
      options: [['z', 'z (vertical)'], ['x', 'x'], ['y', 'y'], ['xyz', 'xyz (all three)']] },
    { path: 'vibration.given', label: 'Given by', kind: 'select', value: 'frequency+gamma', local: true,
      options: [['frequency+gamma', 'f and Γ'], ['frequency+amplitude', 'f and A'], ['amplitude+gamma', 'A and Γ']] },
    { path: 'vibration.frequency', label: 'Frequency f', unit: 'Hz', kind: 'number', value: 50, when: (f) => gives(f, 'frequency') },
    { path: 'vibration.amplitude', label: 'Amplitude A', unit: 'm', kind: 'number', value: 0.0002, when: (f) => gives(f, 'amplitude') },
    { path: 'vibration.gamma', label: 'Γ = A(2πf)²/g', unit: '–', kind: 'number', value: 2, when: (f) => gives(f, 'gamma') },
    { path: 'vibration.cycles', label: 'Cycles', kind: 'number', value: 100 },
  ] },
];

function isBox(form) {
  return form.elements['container.type'].value === 'box';
}

function gives(form, quantity) {
  return kVibrationPairs[form.elements['vibration.given'].value].includes(quantity);
}

const allFields = kFieldGroups.flatMap((group) => group.fields);

export class JobForm {
  /** Builds the form into `container`; `onSubmitted(job)` is called with the server's job object. */
  constructor(container, onSubmitted) {
    this.onSubmitted = onSubmitted;
    this.form = element('form', { className: 'job-form', novalidate: true, 'aria-labelledby': 'submit-heading' });
    this.generalError = element('p', { className: 'form-error', role: 'alert', hidden: true });
    this.status = element('p', { className: 'form-status', role: 'status', 'aria-live': 'polite' });
    for (const group of kFieldGroups) {
      this.form.append(element('fieldset', {}, element('legend', {}, group.legend), group.fields.map(fieldRow)));
    }
    this.submitButton = element('button', { type: 'submit', className: 'primary' }, 'Submit job');
    const resetButton = element('button', { type: 'button', onclick: () => this.reset() }, 'Reset to defaults');
    this.form.append(this.generalError, element('div', { className: 'form-actions' }, this.submitButton, resetButton), this.status);
    this.form.addEventListener('change', () => this.updateVisibility());
    this.form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.submit();
    });
    container.replaceChildren(this.form);
    this.reset();
  }

  reset() {
    for (const field of allFields) {
      const input = this.form.elements[field.path];
      if (field.kind === 'checkbox') input.checked = field.value;
      else input.value = String(field.value);
    }
    this.clearErrors();
    this.updateVisibility();
  }

  /** Shows only the fields that apply (box or cylinder sizes, the two given vibration quantities). */
  updateVisibility() {
    for (const field of allFields) {
      if (!field.when) continue;
      const row = this.form.querySelector(`[data-row="${field.path}"]`);
      const shown = field.when(this.form);
      row.hidden = !shown;
      this.form.elements[field.path].disabled = !shown;
    }
  }

  /** The job JSON of the form, or null after marking the fields that are not numbers. */
  buildJob() {
    const job = {};
    let complete = true;
    for (const field of allFields) {
      const input = this.form.elements[field.path];
      if (field.local || input.disabled) continue;
      let value;
      if (field.kind === 'checkbox') value = input.checked;
      else if (field.kind === 'text' || field.kind === 'select') value = input.value.trim();
      else {
        value = input.value.trim() === '' ? NaN : Number(input.value);
        if (!Number.isFinite(value)) {
          this.showFieldError(field.path, 'must be a number');
          complete = false;
          continue;
        }
      }
      setPath(job, field.path, value);
    }
    if (job.particle) job.particle.shape = 'cube';
    return complete ? job : null;
  }

  async submit() {
    this.clearErrors();
    const job = this.buildJob();
    if (!job) {
      this.focusFirstError();
      return;
    }
    this.submitButton.disabled = true;
    this.status.textContent = 'Submitting…';
    try {
      const created = await submitJob(job);
      this.status.textContent = `Submitted “${created.name}”.`;
      this.onSubmitted(created);
    } catch (error) {
      this.status.textContent = '';
      this.showSubmitError(error);
    } finally {
      this.submitButton.disabled = false;
    }
  }

  showSubmitError(error) {
    if (!(error instanceof ApiError)) {
      this.showGeneralError('The server cannot be reached; the job was not submitted. Try again when it is back.');
      return;
    }
    const body = error.body;
    const errors = Array.isArray(body.errors) && body.errors.length > 0
      ? body.errors
      : [{ field: body.field, error: body.error || error.message }];
    for (const { field, error: message } of errors) {
      if (!this.showFieldError(field, message)) this.showGeneralError(field ? `${field}: ${message}` : message);
    }
    this.focusFirstError();
  }

  /** Shows `message` under the input for `path` (or the nearest enclosing field shown); false if none. */
  showFieldError(path, message) {
    for (let candidate = path || ''; candidate; candidate = candidate.slice(0, Math.max(0, candidate.lastIndexOf('.')))) {
      const input = this.form.elements[candidate];
      if (!input || input.disabled) continue;
      const note = this.form.querySelector(`[data-error-for="${candidate}"]`);
      note.textContent = note.textContent ? `${note.textContent}; ${message}` : message;
      note.hidden = false;
      input.setAttribute('aria-invalid', 'true');
      return true;
    }
    return false;
  }

  showGeneralError(message) {
    this.generalError.textContent = this.generalError.textContent ? `${this.generalError.textContent} ${message}` : message;
    this.generalError.hidden = false;
  }

  focusFirstError() {
    const invalid = this.form.querySelector('[aria-invalid="true"]');
    if (invalid) invalid.focus();
  }

  clearErrors() {
    for (const note of this.form.querySelectorAll('[data-error-for]')) {
      note.textContent = '';
      note.hidden = true;
    }
    for (const input of this.form.querySelectorAll('[aria-invalid]')) input.removeAttribute('aria-invalid');
    this.generalError.textContent = '';
    this.generalError.hidden = true;
  }
}

function fieldRow(field) {
  const id = `field-${field.path.replace(/\./g, '-')}`;
  const errorId = `${id}-error`;
  const common = { id, name: field.path, 'aria-describedby': errorId };
  let input;
  if (field.kind === 'select') {
    input = element('select', common, field.options.map(([value, text]) => element('option', { value }, text)));
  } else if (field.kind === 'checkbox') {
    input = element('input', { ...common, type: 'checkbox' });
  } else if (field.kind === 'text') {
    input = element('input', { ...common, type: 'text', autocomplete: 'off', spellcheck: 'false' });
  } else {
    input = element('input', { ...common, type: 'text', inputmode: field.kind === 'integer' ? 'numeric' : 'decimal',
      autocomplete: 'off', spellcheck: 'false' });
  }
  const label = element('label', { for: id }, field.label, field.unit ? element('span', { className: 'unit' }, ` (${field.unit})`) : null);
  const error = element('p', { className: 'field-error', id: errorId, hidden: true, dataset: { errorFor: field.path } });
  return element('div', { className: `field field-${field.kind}`, dataset: { row: field.path } },
    field.kind === 'checkbox' ? [input, label] : [label, input], error);
}

function setPath(target, path, value) {
  const keys = path.split('.');
  let node = target;
  for (const key of keys.slice(0, -1)) node = node[key] ??= {};
  node[keys[keys.length - 1]] = value;
}
