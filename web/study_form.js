// The study form: the job form's job as the base, one or two of its fields varied over a list of values, and
// the number of seeds (replicates of every point), built into the study JSON that `cubepack study` reads. The
// server validates; a message about the base job is shown next to the job form's field, the others here.

import { submitStudy } from './server_api.js';
import { element } from './dom.js';
import { FormErrors, showSubmitFailure } from './form_errors.js';
import { deletePath } from './job_paths.js';

/** The fields a study usually varies, with how they read. */
const kAxisFields = [
  ['vibration.gamma', 'Γ = A(2πf)²/g'],
  ['vibration.amplitude', 'Amplitude A (m)'],
  ['vibration.frequency', 'Frequency f (Hz)'],
  ['vibration.cycles', 'Cycles'],
  ['container.width', 'Box width (m)'],
  ['container.diameter', 'Cylinder diameter (m)'],
  ['particle.count', 'Number of cubes'],
  ['particle.spheres_per_edge', 'Spheres per edge'],
  ['material.sliding_friction', 'Sliding friction μ_s, cubes'],
  ['material.rolling_friction', 'Rolling friction μ_r, cubes'],
];

const kDefaults = { name: 'gamma-study', axis1: 'vibration.gamma', values1: '1, 2, 3, 4, 5, 6', axis2: '', values2: '',
  combine: 'product', seeds: '3' };

export class StudyForm {
  /**
   * Builds the form into `container`. `jobForm` gives the base job (and shows the messages about it);
   * `onSubmitted(study)` is called with the server's study object.
   */
  constructor(container, jobForm, onSubmitted) {
    this.jobForm = jobForm;
    this.onSubmitted = onSubmitted;
    const option = ([value, text]) => element('option', { value }, text);
    const row = (name, labelText, input, hint) => element('div', { className: 'field', dataset: { row: name } },
      element('label', { for: `study-${name}` }, labelText), input,
      hint ? element('p', { className: 'hint' }, hint) : null,
      element('p', { className: 'field-error', id: `study-${name}-error`, hidden: true, dataset: { errorFor: name } }));
    const text = (name, extra = {}) => element('input', { id: `study-${name}`, name, type: 'text', autocomplete: 'off',
      spellcheck: 'false', 'aria-describedby': `study-${name}-error`, ...extra });
    const select = (name, options) => element('select', { id: `study-${name}`, name, 'aria-describedby': `study-${name}-error` },
      options.map(option));

    this.form = element('form', { className: 'job-form study-form', novalidate: true, 'aria-labelledby': 'study-heading' });
    this.generalError = element('p', { className: 'form-error', role: 'alert', hidden: true });
    this.errors = new FormErrors(this.form, this.generalError);
    this.status = element('p', { className: 'form-status', role: 'status', 'aria-live': 'polite' });
    this.form.append(
      element('p', { className: 'hint' }, 'The base job is the one in the job form above; its name and seed are the study’s.'),
      element('fieldset', {}, element('legend', {}, 'Study'),
        row('name', 'Study name', text('name'))),
      element('fieldset', {}, element('legend', {}, 'Varied field'),
        row('axis1', 'Field', select('axis1', kAxisFields)),
        row('values1', 'Values', text('values1'), 'Numbers separated by commas.')),
      element('fieldset', {}, element('legend', {}, 'Second varied field (optional)'),
        row('axis2', 'Field', select('axis2', [['', 'None'], ...kAxisFields])),
        row('values2', 'Values', text('values2')),
        row('combine', 'Combined as', select('combine', [['product', 'every combination'], ['zip', 'in pairs (i-th with i-th)']]))),
      element('fieldset', {}, element('legend', {}, 'Replicates'),
        row('seeds', 'Seeds per point', text('seeds', { inputmode: 'numeric' }),
          'Each point is run with seeds 1…n; its error bar is their standard deviation.')));
    this.submitButton = element('button', { type: 'submit', className: 'primary' }, 'Submit study');
    this.form.append(this.generalError, element('div', { className: 'form-actions' }, this.submitButton), this.status);
    this.form.addEventListener('change', () => this.updateVisibility());
    this.form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.submit();
    });
    container.replaceChildren(this.form);
    for (const [name, value] of Object.entries(kDefaults)) this.form.elements[name].value = value;
    this.updateVisibility();
  }

  updateVisibility() {
    const second = this.form.elements.axis2.value !== '';
    for (const name of ['values2', 'combine']) {
      this.form.querySelector(`[data-row="${name}"]`).hidden = !second;
      this.form.elements[name].disabled = !second;
    }
  }

  /** The study JSON, or null after marking what is not filled in right. */
  buildStudy() {
    const { job: base, problems } = this.jobForm.buildJob();
    if (problems.length > 0) {
      for (const { path, message } of problems) this.jobForm.showFieldError(path, message);
      this.showGeneralError('The base job in the job form has fields to mend first.');
      return null;
    }
    delete base.name;
    delete base.seed;
    const vary = {};
    let complete = true;
    const axes = [['axis1', 'values1']];
    if (this.form.elements.axis2.value) axes.push(['axis2', 'values2']);
    for (const [axisName, valuesName] of axes) {
      const field = this.form.elements[axisName].value;
      const values = this.form.elements[valuesName].value.split(/[,;\s]+/).filter((v) => v !== '').map(Number);
      if (values.length === 0 || values.some((v) => !Number.isFinite(v))) {
        this.showFieldError(valuesName, 'give one or more numbers, separated by commas');
        complete = false;
        continue;
      }
      if (vary[field]) {
        this.showFieldError(axisName, 'this field is varied already');
        complete = false;
        continue;
      }
      vary[field] = values;
      deletePath(base, field);  // the study gives it
    }
    const seeds = Number(this.form.elements.seeds.value);
    if (!Number.isInteger(seeds) || seeds < 1) {
      this.showFieldError('seeds', 'must be a whole number, 1 or more');
      complete = false;
    }
    if (!complete) return null;
    const study = { name: this.form.elements.name.value.trim(), base, vary, seeds };
    if (axes.length > 1) study.combine = this.form.elements.combine.value;
    return study;
  }

  async submit() {
    this.clearErrors();
    const study = this.buildStudy();
    if (!study) {
      this.focusFirstError();
      return;
    }
    this.submitButton.disabled = true;
    this.status.textContent = 'Submitting…';
    try {
      const created = await submitStudy(study);
      this.status.textContent = `Submitted “${created.name}”: ${created.counts.members} members.`;
      this.onSubmitted(created);
    } catch (error) {
      this.status.textContent = '';
      this.showSubmitError(error);
    } finally {
      this.submitButton.disabled = false;
    }
  }

  showSubmitError(error) {
    showSubmitFailure(this.errors, error, 'study', (field, message) => {
      // A message about the base job goes under the job form's field, and is said here too.
      if (field.startsWith('base.') && this.jobForm.showFieldError(field.slice(5), message)) {
        this.showGeneralError(`The base job: ${field.slice(5)} ${message}.`);
        return true;
      }
      return this.showFieldError(this.formFieldOf(field), message);
    });
  }

  /** The input a server message's field path is about ("vary.vibration.gamma[2]" is the values of that axis). */
  formFieldOf(path) {
    const varied = /^vary\.([^[]+)/.exec(path);
    if (varied) {
      for (const [axisName, valuesName] of [['axis1', 'values1'], ['axis2', 'values2']])
        if (this.form.elements[axisName].value === varied[1]) return valuesName;
    }
    if (path === 'vary' || path === 'combine') return 'values1';
    if (path.startsWith('seeds')) return 'seeds';
    if (path === 'name') return 'name';
    return '';
  }

  showFieldError(name, message) {
    return this.errors.mark(name, message);
  }

  showGeneralError(message) {
    this.errors.showGeneral(message);
  }

  focusFirstError() {
    this.errors.focusFirst();
  }

  clearErrors() {
    this.errors.clear();
    this.jobForm.clearErrors();
  }
}
