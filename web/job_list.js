// The job list: every job the server knows, newest first, redrawn whenever the app polls the server.

import { element } from './dom.js';
import { formatDensity, formatTime } from './format.js';
import { phaseLabel, progressBar, statusBadge } from './job_status.js';

const kColumns = ['Name', 'Status', 'Phase', 'Progress', 'Density', 'Created', 'Finished'];

export class JobList {
  constructor(container) {
    this.body = element('tbody');
    this.empty = element('p', { className: 'empty', hidden: true }, 'No jobs yet. Submit one with the form.');
    this.table = element('table', { className: 'job-table' },
      element('caption', { className: 'visually-hidden' }, 'Jobs, newest first'),
      element('thead', {}, element('tr', {}, kColumns.map((name) => element('th', { scope: 'col' }, name)))),
      this.body);
    container.replaceChildren(element('div', { className: 'table-scroll' }, this.table), this.empty);
  }

  /** Shows `jobs` (newest first); the job with `selectedId` is marked as the one in view. */
  update(jobs, selectedId) {
    this.empty.hidden = jobs.length > 0;
    this.table.hidden = jobs.length === 0;
    // Rows are rebuilt on every poll; keep the keyboard focus on the link it was on.
    const focused = this.body.contains(document.activeElement) ? document.activeElement.closest('tr')?.dataset.jobId : null;
    this.body.replaceChildren(...jobs.map((job) => row(job, job.id === selectedId)));
    if (focused) this.body.querySelector(`tr[data-job-id="${CSS.escape(focused)}"] a`)?.focus();
  }
}

function row(job, selected) {
  const cell = (column, ...content) => element('td', { dataset: { label: column } }, ...content);
  return element('tr', { className: selected ? 'selected' : '', dataset: { jobId: job.id, status: job.status } },
    element('th', { scope: 'row', dataset: { label: 'Name' } },
      element('a', { href: `#job=${encodeURIComponent(job.id)}`, 'aria-current': selected ? 'true' : false }, job.name || job.id)),
    cell('Status', statusBadge(job.status)),
    cell('Phase', phaseLabel(job.phase)),
    cell('Progress', progressBar(job.status === 'done' ? 1 : job.progress, `Progress of ${job.name}`)),
    cell('Density', element('span', { className: 'number' }, formatDensity(job.density))),
    cell('Created', element('time', { datetime: job.created_at }, formatTime(job.created_at))),
    cell('Finished', job.finished_at ? element('time', { datetime: job.finished_at }, formatTime(job.finished_at)) : '–'));
}
