// The submit form: the main parameters of a vibrated-packing job, prefilled from the server's default job
// (GET /api/defaults: `cubepack validate examples/default.json`), built into the job JSON that `cubepack run`
// reads: the default job with the form's fields written over it. While the fields change, the server's
// estimate of the job (POST /api/jobs/estimate) shows what it would cost and whether a limit would refuse it.
// The server validates; its messages are shown next to the field they name.

import { ApiError, estimateJob, getDefaults, onReachabilityChange, submitJob } from './server_api.js';
import { element } from './dom.js';
import { FormErrors, errorList, showSubmitFailure } from './form_errors.js';
import { deletePath, getPath, setPath } from './job_paths.js';
import { formatBytes, formatDuration, formatNumber } from './format.js';

// How long the fields must rest before the estimate is asked for again.
const kEstimateDelay_ms = 400;

// Which two of frequency, amplitude and Γ the job gives; the server derives the third.
const kVibrationPairs = {
  'frequency+gamma': ['frequency', 'gamma'],
  'frequency+amplitude': ['frequency', 'amplitude'],
  'amplitude+gamma': ['amplitude', 'gamma'],
};

/** One form field: its dotted path in the job JSON is also its input's name and its error's key. */
const kFieldGroups = [
  { legend: 'Job', fields: [
    { path: 'name', label: 'Name', kind: 'text' },
    { path: 'seed', label: 'Random seed', kind: 'integer' },
  ] },
  { legend: 'Particles', fields: [
    { path: 'particle.count', label: 'Number of cubes', kind: 'integer' },
    { path: 'particle.side', label: 'Cube side', unit: 'm', kind: 'number' },
    { path: 'particle.spheres_per_edge', label: 'Spheres per edge', kind: 'integer' },
  ] },
  { legend: 'Friction', fields: [
    // The default job's friction: the one at which the pour gives the paper's random loose packing (README).
    { path: 'material.sliding_friction', label: 'Sliding friction μ_s, cubes', unit: '–', kind: 'number' },
    { path: 'wall_material.sliding_friction', label: 'Sliding friction μ_s, walls', unit: '–', kind: 'number' },
  ] },
  { legend: 'Container', fields: [
    { path: 'container.type', label: 'Type', kind: 'select',
      options: [['box', 'Box'], ['cylinder', 'Cylinder']] },
    { path: 'container.width', label: 'Width', unit: 'm', kind: 'number', when: isBox },
    { path: 'container.depth', label: 'Depth', unit: 'm', kind: 'number', when: isBox },
    { path: 'container.diameter', label: 'Diameter', unit: 'm', kind: 'number', when: (f) => !isBox(f) },
    { path: 'container.periodic_xy', label: 'Periodic side walls', kind: 'checkbox', when: isBox },
  ] },
  { legend: 'Vibration', fields: [
    { path: 'vibration.axis', label: 'Axis', kind: 'select',
      options: [['z', 'z (vertical)'], ['x', 'x'], ['y', 'y'], ['xyz', 'xyz (all three)']] },
    { path: 'vibration.given', label: 'Given by', kind: 'select', local: true,
      options: [['frequency+gamma', 'f and Γ'], ['frequency+amplitude', 'f and A'], ['amplitude+gamma', 'A and Γ']] },
    { path: 'vibration.frequency', label: 'Frequency f', unit: 'Hz', kind: 'number', when: (f) => gives(f, 'frequency') },
    { path: 'vibration.amplitude', label: 'Amplitude A', unit: 'm', kind: 'number', when: (f) => gives(f, 'amplitude') },
    { path: 'vibration.gamma', label: 'Γ = A(2πf)²/g', unit: '–', kind: 'number', when: (f) => gives(f, 'gamma') },
    { path: 'vibration.cycles', label: 'Cycles', kind: 'number' },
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
    this.defaults = null;       // the server's filled-in default job, once it has answered
    this.estimateTimer = null;
    this.estimateAsked = 0;     // the number of the latest estimate asked for: older answers are dropped
    this.form = element('form', { className: 'job-form', novalidate: true, 'aria-labelledby': 'submit-heading' });
    this.generalError = element('p', { className: 'form-error', role: 'alert', hidden: true });
    this.errors = new FormErrors(this.form, this.generalError);
    this.status = element('p', { className: 'form-status', role: 'status', 'aria-live': 'polite' });
    for (const group of kFieldGroups) {
      this.form.append(element('fieldset', {}, element('legend', {}, group.legend), group.fields.map(fieldRow)));
    }
    this.estimate = new EstimatePanel();
    this.submitButton = element('button', { type: 'submit', className: 'primary', disabled: true }, 'Submit job');
    const resetButton = element('button', { type: 'button', onclick: () => this.reset() }, 'Reset to defaults');
    this.form.append(this.estimate.node, this.generalError,
      element('div', { className: 'form-actions' }, this.submitButton, resetButton), this.status);
    this.form.addEventListener('change', () => {
      this.updateVisibility();
      this.scheduleEstimate();
    });
    this.form.addEventListener('input', () => this.scheduleEstimate());
    this.form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.submit();
    });
    container.replaceChildren(this.form);
    this.updateVisibility();
    onReachabilityChange((reachable) => {
      if (reachable && !this.defaults) this.loadDefaults();
    });
    this.loadDefaults();
  }

  /** Asks the server for its default job and fills the form from it; until then nothing can be submitted. */
  async loadDefaults() {
    if (this.loadingDefaults) return;
    this.loadingDefaults = true;
    this.status.textContent = 'Loading the default job…';
    try {
      this.defaults = await getDefaults();
      this.status.textContent = '';
      this.submitButton.disabled = false;
      this.reset();
    } catch (error) {
      this.status.textContent = '';
      this.showGeneralError(`The default job could not be loaded from the server (${error.message}); `
        + '“Reset to defaults” tries again.');
    } finally {
      this.loadingDefaults = false;
    }
  }

  /** Fills every field from the default job (loading it first when the server has not given it yet). */
  reset() {
    this.clearErrors();
    if (!this.defaults) {
      this.loadDefaults();
      return;
    }
    for (const field of allFields) {
      const input = this.form.elements[field.path];
      const value = defaultValue(this.defaults, field.path);
      if (field.kind === 'checkbox') input.checked = Boolean(value);
      else input.value = value === undefined || value === null ? '' : String(value);
    }
    this.updateVisibility();
    this.scheduleEstimate(0);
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

  /**
   * The job of the form: the default job with each shown field written over it and each hidden one taken
   * out (the server derives those), and `problems`, the fields that are not numbers.
   */
  buildJob() {
    const job = structuredClone(this.defaults);
    delete job.version;  // the server writes its own
    const problems = [];
    for (const field of allFields) {
      const input = this.form.elements[field.path];
      if (field.local) continue;
      if (input.disabled) {
        deletePath(job, field.path);
        continue;
      }
      let value;
      if (field.kind === 'checkbox') value = input.checked;
      else if (field.kind === 'text' || field.kind === 'select') value = input.value.trim();
      else {
        value = input.value.trim() === '' ? NaN : Number(input.value);
        if (!Number.isFinite(value)) {
          problems.push({ path: field.path, message: 'must be a number' });
          continue;
        }
      }
      setPath(job, field.path, value);
    }
    // What the default job derived from a field the form changed is derived again by the server.
    const base = this.defaults.particle;
    if (job.particle.side !== base.side || job.particle.spheres_per_edge !== base.spheres_per_edge) {
      delete job.particle.sphere_radius;
    }
    delete job.vibration.duration;  // the form gives the vibration's length in cycles
    return { job, problems };
  }

  /** Asks for the estimate once the fields have rested for `delay` ms. */
  scheduleEstimate(delay = kEstimateDelay_ms) {
    clearTimeout(this.estimateTimer);
    if (!this.defaults) return;
    this.estimateTimer = setTimeout(() => this.updateEstimate(), delay);
  }

  async updateEstimate() {
    const asked = ++this.estimateAsked;
    const { job, problems } = this.buildJob();
    if (problems.length > 0) {
      this.estimate.showProblems(problems.map(({ path, message }) => ({ field: path, error: message })));
      return;
    }
    this.estimate.showPending();
    try {
      const answer = await estimateJob(job);
      if (asked === this.estimateAsked) this.estimate.show(answer);
    } catch (error) {
      if (asked !== this.estimateAsked) return;
      if (error instanceof ApiError && error.status === 400) this.estimate.showProblems(errorList(error.body));
      else this.estimate.showUnavailable(error);
    }
  }

  async submit() {
    this.clearErrors();
    if (!this.defaults) {
      this.loadDefaults();
      return;
    }
    const { job, problems } = this.buildJob();
    if (problems.length > 0) {
      for (const { path, message } of problems) this.showFieldError(path, message);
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
    showSubmitFailure(this.errors, error, 'job', (field, message) => this.showFieldError(field, message));
  }

  /** Shows `message` under the input for `path` (or the nearest enclosing field shown); false if none. */
  showFieldError(path, message) {
    for (let candidate = path || ''; candidate; candidate = candidate.slice(0, Math.max(0, candidate.lastIndexOf('.'))))
      if (this.errors.mark(candidate, message)) return true;
    return false;
  }

  showGeneralError(message) {
    this.errors.showGeneral(message);
  }

  focusFirstError() {
    this.errors.focusFirst();
  }

  clearErrors() {
    this.errors.clear();
  }
}

/** The estimate under the fields: the job's cost, and in plain words whether this server would take it. */
class EstimatePanel {
  constructor() {
    this.numbers = element('dl', { className: 'estimate-numbers' });
    this.verdict = element('div', { className: 'estimate-verdict', 'aria-live': 'polite' });
    this.node = element('section', { className: 'estimate', 'aria-labelledby': 'estimate-heading', dataset: { state: 'none' } },
      element('h3', { id: 'estimate-heading' }, 'Estimate'), this.numbers, this.verdict);
    this.numbers.hidden = true;
    this.verdict.textContent = 'The estimate appears once the default job is loaded.';
  }

  showPending() {
    this.node.dataset.state = 'pending';
    this.node.setAttribute('aria-busy', 'true');
  }

  /** Draws POST /api/jobs/estimate's answer. */
  show(answer) {
    this.node.removeAttribute('aria-busy');
    const limits = Array.isArray(answer.limits) ? answer.limits : [];
    const over = new Set(limits.filter((row) => row.exceeded).map((row) => row.quantity));
    const row = (key, term, value, quantity) => element('div', { dataset: { estimate: key }, className: over.has(quantity) ? 'over' : null },
      element('dt', {}, term), element('dd', {}, value));
    // The expected simulated time, and the longest the protocol may take (which the server limits).
    const simulated = Number.isFinite(answer.simulated_time)
      ? `${formatNumber(answer.simulated_time, 3)} s (≤ ${formatNumber(answer.longest_simulated_time, 3)} s)`
      : `≤ ${formatNumber(answer.longest_simulated_time, 3)} s`;
    this.numbers.replaceChildren(
      row('particles', 'Particles', formatCount(answer.particles), 'particles'),
      row('element-spheres', 'Element spheres', formatCount(answer.element_spheres), 'element_spheres'),
      row('memory', 'Memory', formatBytes(answer.memory_bytes), 'memory_bytes'),
      row('sphere-steps', 'Sphere-steps', formatNumber(answer.sphere_steps, 3), 'sphere_steps'),
      row('simulated-time', 'Simulated time', simulated, 'longest_simulated_time'),
      row('wall-time', 'Wall time, one core', Number.isFinite(answer.wall_time) ? `about ${formatDuration(answer.wall_time)}` : '–'));
    this.numbers.hidden = false;
    if (answer.accepted) {
      this.node.dataset.state = 'accepted';
      this.verdict.replaceChildren(element('p', {}, 'Within this server’s limits.'));
      return;
    }
    this.node.dataset.state = 'refused';
    this.verdict.replaceChildren(
      element('p', { className: 'estimate-refusal' }, 'This server would refuse the job:'),
      element('ul', {}, limits.filter((limit) => limit.exceeded).map((limit) =>
        element('li', {}, `${fieldLabel(limit.field)}: ${limit.error}`))));
  }

  /** The job cannot be estimated as it stands: the fields and why. */
  showProblems(problems) {
    this.node.removeAttribute('aria-busy');
    this.node.dataset.state = 'invalid';
    this.numbers.hidden = true;
    this.verdict.replaceChildren(
      element('p', { className: 'estimate-refusal' }, 'The job is not valid yet:'),
      element('ul', {}, problems.map(({ field, error }) => element('li', {}, field ? `${fieldLabel(field)}: ${error}` : error))));
  }

  showUnavailable(error) {
    this.node.removeAttribute('aria-busy');
    this.node.dataset.state = 'unavailable';
    this.numbers.hidden = true;
    this.verdict.replaceChildren(element('p', {}, error instanceof ApiError
      ? `No estimate: ${error.message}.` : 'No estimate: the server cannot be reached.'));
  }
}


/** The label of the form's field at `path` ("Number of cubes (particle.count)"), or the path itself. */
function fieldLabel(path) {
  const field = allFields.find((candidate) => candidate.path === path);
  return field ? `${field.label} (${path})` : path;
}

function formatCount(value) {
  return Number.isFinite(value) ? Math.round(value).toLocaleString('en') : '–';
}

/** The value a field starts with in the default job `job`: the field's own, or for the form's own choices
 *  (which two vibration quantities, a box's periodic walls, the size of the other container type) what the
 *  job implies. */
function defaultValue(job, path) {
  const vibration = job.vibration || {};
  const container = job.container || {};
  const given = Object.keys(kVibrationPairs).find((pair) => kVibrationPairs[pair].every((q) => q in vibration))
    || 'frequency+gamma';
  switch (path) {
    case 'vibration.given': return given;
    case 'container.type': return container.type === 'cylinder' ? 'cylinder' : 'box';
    case 'container.periodic_xy': return container.type === 'periodic' || container.periodic_xy === true;
    case 'container.width': case 'container.depth': return getPath(job, path) ?? container.diameter;
    case 'container.diameter': return container.diameter ?? container.width;
    default: break;
  }
  const value = getPath(job, path);
  if (value !== undefined || !path.startsWith('vibration.')) return value;
  // The third of f, A and Γ = A (2πf)² / g, from the two the job gives, for when the user gives another pair.
  const g = Math.hypot(...(job.gravity || [0, 0, 9.81]));
  const { frequency: f, amplitude: a, gamma } = vibration;
  const third = { amplitude: () => gamma * g / (2 * Math.PI * f) ** 2,
    frequency: () => Math.sqrt(gamma * g / a) / (2 * Math.PI), gamma: () => a * (2 * Math.PI * f) ** 2 / g };
  const quantity = path.slice('vibration.'.length);
  const derived = quantity in third ? third[quantity]() : NaN;
  return Number.isFinite(derived) ? Number(derived.toPrecision(4)) : undefined;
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
