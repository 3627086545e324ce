// How a form shows what is wrong: a message under the input it is about (marked invalid for assistive
// technology), a general message for the rest, and the focus on the first invalid input.

import { ApiError } from './server_api.js';

export class FormErrors {
  /** `form` holds the inputs and their `[data-error-for="<name>"]` notes; `general` is the form's own note. */
  constructor(form, general) {
    this.form = form;
    this.general = general;
  }

  /** Shows `message` under the input named `name`; false when there is no such input or it is off. */
  mark(name, message) {
    const input = name ? this.form.elements[name] : null;
    if (!input || input.disabled) return false;
    const note = this.form.querySelector(`[data-error-for="${name}"]`);
    note.textContent = note.textContent ? `${note.textContent}; ${message}` : message;
    note.hidden = false;
    input.setAttribute('aria-invalid', 'true');
    return true;
  }

  showGeneral(message) {
    this.general.textContent = this.general.textContent ? `${this.general.textContent} ${message}` : message;
    this.general.hidden = false;
  }

  focusFirst() {
    const invalid = this.form.querySelector('[aria-invalid="true"]');
    if (invalid) invalid.focus();
  }

  clear() {
    for (const note of this.form.querySelectorAll('[data-error-for]')) {
      note.textContent = '';
      note.hidden = true;
    }
    for (const input of this.form.querySelectorAll('[aria-invalid]')) input.removeAttribute('aria-invalid');
    this.general.textContent = '';
    this.general.hidden = true;
  }
}

/**
 * Shows why a submission failed on `errors` (a FormErrors): that the server could not be reached (`what`
 * names the thing not submitted), or each of the server's messages where `place(field, message)` puts it
 * (false: shown as a general message, with its field), then focuses the first marked input.
 */
export function showSubmitFailure(errors, error, what, place) {
  if (!(error instanceof ApiError)) {
    errors.showGeneral(`The server cannot be reached; the ${what} was not submitted. Try again when it is back.`);
    return;
  }
  for (const { field = '', error: message } of errorList(error.body, error.message))
    if (!place(field, message)) errors.showGeneral(field ? `${field}: ${message}` : message);
  errors.focusFirst();
}

/** The errors of an error answer: its list, or its one error. */
export function errorList(body, fallback = 'the server refused the job') {
  return Array.isArray(body.errors) && body.errors.length > 0
    ? body.errors
    : [{ field: body.field, error: body.error || fallback }];
}
