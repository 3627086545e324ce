// One study in detail: its members by status, the density against the varied field with seed error bars
// (gaining its points as members finish), the RLP and RCP read from it, each member with its numbers and a
// link to its job, a cancel button while it runs, and its pictures and files once they are there.

import { ApiError, cancelStudy, getStudy } from './server_api.js';
import { element } from './dom.js';
import { downloadLink, resultImage } from './file_links.js';
import { formatBytes, formatDensity, formatNumber, formatTime } from './format.js';
import { isActive, statusBadge } from './job_status.js';
import { followProgress } from './progress_stream.js';
import { StudyChart } from './study_chart.js';
import { memberCounts } from './study_list.js';

const kRefreshDelay_ms = 300;

/** What a study picture shows, by its name (study_pictures.cpp names them). */
function pictureCaption(name) {
  const axis = /^density_vs_(.+)\.png$/.exec(name);
  if (axis) return `Density against ${axis[1]}`;
  const captions = {
    'cn_vs_density.png': 'Coordination number against final density',
    'p4_vs_density.png': 'Cubatic order P4 against final density',
    'face_face_vs_density.png': 'Face–face contact fraction against final density',
    'wall_order_vs_density.png': 'Cubes lying on the side walls against final density',
  };
  return captions[name] || name.replace(/\.png$/, '').replace(/_/g, ' ');
}

export class StudyView {
  /**
   * Shows study `id` in `container`. `onChanged()` asks the app to poll again; `onConnection(connected)`
   * reports the progress stream dropping or coming back.
   */
  constructor(container, id, onChanged, onConnection) {
    this.id = id;
    this.onChanged = onChanged;
    this.study = null;
    this.results = new Map();  // member job id -> its result, from the stream's "done" records
    this.filesKey = '';
    this.refreshTimer = null;

    this.title = element('h2', { id: 'job-heading', tabindex: '-1' }, 'Study');
    this.badge = element('span');
    this.cancelButton = element('button', { type: 'button', className: 'danger', hidden: true,
      onclick: () => this.cancel() }, 'Cancel study');
    this.message = element('p', { className: 'job-message', role: 'status', 'aria-live': 'polite' });
    this.stats = element('dl', { className: 'stat-grid live-numbers' });
    this.chartBox = element('div', { className: 'density-chart study-chart', id: 'study-chart' });
    this.members = element('tbody');
    this.outputs = element('div', { className: 'outputs' });
    container.replaceChildren(
      element('header', { className: 'job-header' },
        element('div', { className: 'job-title' }, this.title, this.badge), this.cancelButton),
      element('p', { className: 'job-id' }, 'study id ', element('code', {}, id)),
      this.message,
      this.stats,
      element('section', { 'aria-labelledby': 'study-chart-heading', className: 'panel-section' },
        element('h3', { id: 'study-chart-heading' }, 'Density against the varied field'),
        this.chartBox),
      element('section', { 'aria-labelledby': 'members-heading', className: 'panel-section' },
        element('h3', { id: 'members-heading' }, 'Members'),
        element('div', { className: 'table-scroll' }, element('table', { className: 'job-table member-table' },
          element('thead', {}, element('tr', {},
            ['Member', 'Status', 'Loose', 'Final', 'CN', 'P4'].map((name) => element('th', { scope: 'col' }, name)))),
          this.members))),
      this.outputs);
    this.chart = new StudyChart(this.chartBox);
    this.stopStream = followProgress(`/api/studies/${encodeURIComponent(id)}/progress`, {
      onRecord: (record) => {
        if (record.kind === 'member' && record.result) this.results.set(record.job, record.result);
        this.scheduleRefresh();
      },
      onEnd: () => {
        this.refresh();
        this.onChanged();
      },
      onConnection,
    });
  }

  /** The stream says something changed: fetch the study again (once for a burst of records). */
  scheduleRefresh() {
    if (this.refreshTimer) return;
    this.refreshTimer = setTimeout(() => {
      this.refreshTimer = null;
      this.refresh();
    }, kRefreshDelay_ms);
  }

  async refresh() {
    try {
      this.update(await getStudy(this.id));
    } catch (error) {
      if (error instanceof ApiError && error.status === 404) this.showMissing();
    }
  }

  /** Takes the study object from the server's latest answer. */
  update(study) {
    // An answer sent before the study ended may arrive after one sent after: an ended study stays ended.
    if (this.study && !isActive(this.study.status) && isActive(study.status)) return;
    this.study = study;
    this.title.textContent = study.name || 'Study';
    this.badge.replaceChildren(statusBadge(study.status));
    this.cancelButton.hidden = !isActive(study.status);
    const counts = study.counts || {};
    if (study.status === 'queued') this.message.textContent = 'Waiting for a free worker.';
    else if (study.status === 'cancelled') this.message.textContent = 'The study was cancelled.';
    else if (study.status === 'failed') this.message.textContent = 'No member of the study finished.';
    else if (counts.pours_done < counts.pours) this.message.textContent = `Pouring: ${counts.pours_done}/${counts.pours} pours done.`;
    else this.message.textContent = '';
    this.renderStats();
    this.chart.update(study);
    this.renderMembers();
    this.renderOutputs();
  }

  showMissing() {
    this.title.textContent = 'Study not found';
    this.message.textContent = 'The server knows no study with this id.';
    this.cancelButton.hidden = true;
  }

  renderStats() {
    const study = this.study;
    const summary = study.summary || {};
    const estimate = (e) => {
      if (!e || !Number.isFinite(e.value)) return '–';
      return `${formatDensity(e.value)}${Number.isFinite(e.sd) ? ` ± ${formatDensity(e.sd)}` : ''} (n = ${e.n})`;
    };
    const stat = (term, value, key, title) => element('div', { dataset: { stat: key }, title },
      element('dt', {}, term), element('dd', {}, value));
    this.stats.replaceChildren(
      stat('Members', memberCounts(study.counts), 'members'),
      stat('Pours', study.counts ? `${study.counts.pours_done}/${study.counts.pours} done` : '–', 'pours'),
      stat('RLP estimate', estimate(summary.rlp), 'rlp', summary.rlp && (summary.rlp.rule || summary.rlp.why_none)),
      stat('RCP estimate', estimate(summary.rcp), 'rcp', summary.rcp && (summary.rcp.rule || summary.rcp.why_none)),
      stat('Created', formatTime(study.created_at), 'created'));
  }

  renderMembers() {
    const members = Array.isArray(this.study.members) ? this.study.members : [];
    this.members.replaceChildren(...members.map((member) => {
      const result = this.results.get(member.job) || {};
      const cell = (column, value) => element('td', { dataset: { label: column } }, element('span', { className: 'number' }, value));
      return element('tr', { dataset: { jobId: member.job, status: member.status } },
        element('th', { scope: 'row', dataset: { label: 'Member' } },
          element('a', { href: `#job=${encodeURIComponent(member.job)}` }, member.name)),
        element('td', { dataset: { label: 'Status' } }, statusBadge(member.status)),
        cell('Loose', formatDensity(result.loose_density)),
        cell('Final', formatDensity(result.final_density)),
        cell('CN', formatNumber(result.mean_cn, 3)),
        cell('P4', formatNumber(result.p4, 3)));
    }));
  }

  renderOutputs() {
    const files = Array.isArray(this.study.files) ? this.study.files : [];
    const key = files.map((f) => `${f.name}:${f.size}`).join(',');
    if (key === this.filesKey) return;
    this.filesKey = key;
    const pictures = files.filter((f) => f.name.endsWith('.png'));
    const sections = [];
    if (pictures.length > 0) {
      sections.push(element('section', { className: 'panel-section', 'aria-labelledby': 'study-images-heading' },
        element('h3', { id: 'study-images-heading' }, 'Pictures'),
        element('div', { className: 'image-grid' }, pictures.map((file) => element('figure', { className: 'result-image' },
          resultImage(file.url, `${pictureCaption(file.name)} (${file.name})`, file.name),
          element('figcaption', {}, pictureCaption(file.name), ' · ', downloadLink(file.url, file.name, 'download')))))));
    }
    if (files.length > 0) {
      sections.push(element('section', { className: 'panel-section', 'aria-labelledby': 'study-files-heading' },
        element('h3', { id: 'study-files-heading' }, 'Files'),
        element('ul', { className: 'file-list' }, files.map((file) => element('li', {},
          downloadLink(file.url, file.name), element('span', { className: 'file-size' }, formatBytes(file.size)))))));
    }
    this.outputs.replaceChildren(...sections);
  }

  async cancel() {
    this.cancelButton.disabled = true;
    try {
      this.update(await cancelStudy(this.id));
    } catch (error) {
      this.message.textContent = error instanceof ApiError ? `Not cancelled: ${error.message}` : 'The server cannot be reached.';
    } finally {
      this.cancelButton.disabled = false;
      this.onChanged();
    }
  }

  destroy() {
    this.stopStream();
    clearTimeout(this.refreshTimer);
    this.chart.destroy();
  }
}
