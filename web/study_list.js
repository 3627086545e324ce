// The study list: every study the server knows, newest first, with how many of its members are done.

import { element } from './dom.js';
import { formatTime } from './format.js';
import { progressBar, statusBadge } from './job_status.js';

const kColumns = ['Name', 'Status', 'Members', 'Progress', 'Created'];

export class StudyList {
  constructor(container) {
    this.body = element('tbody');
    this.empty = element('p', { className: 'empty', hidden: true },
      'No studies yet. A study runs the job of the form over a list of values of one or two of its fields.');
    this.table = element('table', { className: 'job-table study-table' },
      element('caption', { className: 'visually-hidden' }, 'Studies, newest first'),
      element('thead', {}, element('tr', {}, kColumns.map((name) => element('th', { scope: 'col' }, name)))),
      this.body);
    container.replaceChildren(element('div', { className: 'table-scroll' }, this.table), this.empty);
  }

  /** Shows `studies` (newest first); the one with `selectedId` is marked as the one in view. */
  update(studies, selectedId) {
    this.empty.hidden = studies.length > 0;
    this.table.hidden = studies.length === 0;
    const focused = this.body.contains(document.activeElement) ? document.activeElement.closest('tr')?.dataset.studyId : null;
    this.body.replaceChildren(...studies.map((study) => row(study, study.id === selectedId)));
    if (focused) this.body.querySelector(`tr[data-study-id="${CSS.escape(focused)}"] a`)?.focus();
  }
}

/** "12/18 done, 2 running, 1 failed": the members by status, the ones that are there. */
export function memberCounts(counts) {
  if (!counts) return '–';
  const parts = [`${counts.done}/${counts.members} done`];
  for (const status of ['running', 'failed', 'cancelled'])
    if (counts[status] > 0) parts.push(`${counts[status]} ${status}`);
  return parts.join(', ');
}

function row(study, selected) {
  const cell = (column, ...content) => element('td', { dataset: { label: column } }, ...content);
  const counts = study.counts || {};
  const ended = (counts.done || 0) + (counts.failed || 0) + (counts.cancelled || 0);
  return element('tr', { className: selected ? 'selected' : '', dataset: { studyId: study.id, status: study.status } },
    element('th', { scope: 'row', dataset: { label: 'Name' } },
      element('a', { href: `#study=${encodeURIComponent(study.id)}`, 'aria-current': selected ? 'true' : false },
        study.name || study.id)),
    cell('Status', statusBadge(study.status)),
    cell('Members', memberCounts(counts)),
    cell('Progress', progressBar(counts.members ? ended / counts.members : 0, `Members of ${study.name} that have ended`)),
    cell('Created', element('time', { datetime: study.created_at }, formatTime(study.created_at))));
}
