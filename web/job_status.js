// How a job's status and phase read, shared by the list and the job view.

import { element } from './dom.js';

const kStatusLabels = {
  queued: 'Queued', running: 'Running', done: 'Done', failed: 'Failed', cancelled: 'Cancelled',
};

const kPhaseLabels = { pour: 'Pour', vibrate: 'Vibrate', relax: 'Relax', done: 'Done' };

/** A coloured badge naming the status (the colour repeats the word; it never stands alone). */
export function statusBadge(status) {
  return element('span', { className: `badge badge-${status}` }, kStatusLabels[status] || status);
}

export function phaseLabel(phase) {
  return phase ? kPhaseLabels[phase] || phase : '–';
}

/** True while the job may still change. */
export function isActive(status) {
  return status === 'queued' || status === 'running';
}

/** A thin progress bar with its percentage, as a labelled progressbar. */
export function progressBar(fraction, label) {
  const value = Number.isFinite(fraction) ? Math.max(0, Math.min(1, fraction)) : 0;
  const percent = Math.round(value * 100);
  return element('span', { className: 'progress' },
    element('span', { className: 'progress-track', role: 'progressbar', 'aria-label': label,
      'aria-valuemin': 0, 'aria-valuemax': 100, 'aria-valuenow': percent },
    element('span', { className: 'progress-fill', style: `width:${percent}%` })),
    element('span', { className: 'progress-value' }, `${percent} %`));
}
