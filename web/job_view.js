// One job in detail: its live density chart from the progress stream, the loose and current density,
// a cancel button while it may still run, a resume button once it has failed or was cancelled, and when it is done its images, summary charts and files:
// every picture and file its file list names, so a new picture of the runner's appears without a change here.

import { ApiError, cancelJob, resumeJob } from './server_api.js';
import { DensityChart } from './density_chart.js';
import { element } from './dom.js';
import { downloadLink, fileCaption, isImageFile, resultImage } from './file_links.js';
import { formatBytes, formatDensity, formatNumber, formatTime } from './format.js';
import { isActive, phaseLabel, progressBar, statusBadge } from './job_status.js';
import { followProgress } from './progress_stream.js';
import { renderSummary } from './summary_charts.js';

export class JobView {
  /**
   * Shows job `id` in `container`. `onChanged()` asks the app to poll again (after a cancel, or when the
   * job's stream has ended); `onConnection(connected)` reports the progress stream dropping or coming back.
   */
  constructor(container, id, onChanged, onConnection) {
    this.container = container;
    this.id = id;
    this.onChanged = onChanged;
    this.job = null;
    this.latest = null;       // the last progress record
    this.filesKey = '';       // the file list last drawn, to redraw the outputs only when it changes
    this.freeSummary = null;
    this.pendingSummary = null;  // the summary's box, drawn into once it is in the page
    this.statsPending = false;   // a redraw of the numbers is waiting for the next frame
    this.stopStream = null;

    this.title = element('h2', { id: 'job-heading', tabindex: '-1' }, 'Job');
    this.badge = element('span');
    this.cancelButton = element('button', { type: 'button', className: 'danger', hidden: true,
      onclick: () => this.cancel() }, 'Cancel job');
    this.resumeButton = element('button', { type: 'button', className: 'resume', hidden: true,
      onclick: () => this.resume() }, 'Resume job');
    this.message = element('p', { className: 'job-message', role: 'status', 'aria-live': 'polite' });
    this.stats = element('dl', { className: 'stat-grid live-numbers' });
    this.chartBox = element('div', { className: 'density-chart', id: 'density-chart' });
    this.outputs = element('div', { className: 'outputs' });
    container.replaceChildren(
      element('header', { className: 'job-header' },
        element('div', { className: 'job-title' }, this.title, this.badge),
        this.cancelButton, this.resumeButton),
      element('p', { className: 'job-id' }, 'id ', element('code', {}, id)),
      this.message,
      this.stats,
      element('section', { 'aria-labelledby': 'chart-heading', className: 'panel-section' },
        element('h3', { id: 'chart-heading' }, 'Packing density'),
        this.chartBox),
      this.outputs);
    this.onConnection = onConnection;
    this.follow();
  }

  /** Draws the job's records from the first, following them live until the job ends. */
  follow() {
    this.chart = new DensityChart(this.chartBox, 'Packing density against simulated time, phases shaded');
    this.latest = null;
    this.stopStream = followProgress(`/api/jobs/${encodeURIComponent(this.id)}/progress`, {
      onRecord: (record) => {
        this.latest = record;
        this.chart.add(record);
        // A resumed stream delivers thousands of records at once; the numbers are redrawn once a frame.
        if (!this.statsPending) {
          this.statsPending = true;
          requestAnimationFrame(() => {
            this.statsPending = false;
            this.renderStats();
          });
        }
      },
      onEnd: () => this.onChanged(),
      onConnection: this.onConnection,
    });
  }

  /** Takes the job object from the server's latest answer. */
  update(job) {
    // An answer sent before the job ended may arrive after one sent after: an ended job stays ended.
    if (this.job && !isActive(this.job.status) && isActive(job.status)) return;
    // After a resume, an answer sent before it still shows the end the job had then; once an answer has shown
    // the job active again, an end is its new one (finished_at has whole seconds: a quick cancel may share it).
    if (isActive(job.status)) this.staleFinishedAt = null;
    if (this.staleFinishedAt && job.finished_at === this.staleFinishedAt) return;
    this.job = job;
    this.title.textContent = job.name || 'Job';
    this.badge.replaceChildren(statusBadge(job.status));
    this.cancelButton.hidden = !isActive(job.status);
    this.resumeButton.hidden = job.status !== 'failed' && job.status !== 'cancelled';
    if (job.status === 'failed') this.message.textContent = `The job failed: ${job.error || 'no reason given'}`;
    else if (job.status === 'cancelled') this.message.textContent = 'The job was cancelled.';
    else if (job.status === 'queued') this.message.textContent = 'Waiting for a free worker.';
    else this.message.textContent = '';
    this.chart.setLooseDensity(job.loose_density);
    this.renderStats();
    this.renderOutputs();
  }

  /** Shows that the server knows no job with this id. */
  showMissing() {
    this.title.textContent = 'Job not found';
    this.message.textContent = 'The server knows no job with this id.';
    this.cancelButton.hidden = true;
    this.resumeButton.hidden = true;
  }

  renderStats() {
    const job = this.job || {};
    const record = this.latest || {};
    const density = Number.isFinite(record.density) ? record.density : job.density;
    const time = Number.isFinite(record.time) ? record.time : job.time;
    const meanCn = Number.isFinite(record.mean_cn) ? record.mean_cn : job.mean_cn;
    const phase = record.phase || job.phase;
    const stat = (term, value, key) => element('div', { dataset: { stat: key } }, element('dt', {}, term), element('dd', {}, value));
    this.stats.replaceChildren(
      stat('Phase', phaseLabel(phase), 'phase'),
      stat('Progress', progressBar(job.status === 'done' ? 1 : job.progress, 'Progress of the job'), 'progress'),
      stat('Simulated time', Number.isFinite(time) ? `${formatNumber(time, 3)} s` : '–', 'time'),
      stat('Loose density', formatDensity(job.loose_density), 'loose-density'),
      stat('Current density', formatDensity(density), 'density'),
      stat('Mean CN (region)', formatNumber(meanCn, 3), 'mean-cn'),
      stat('Created', formatTime(job.created_at), 'created'),
      stat('Finished', formatTime(job.finished_at), 'finished'));
  }

  renderOutputs() {
    const files = Array.isArray(this.job.files) ? this.job.files : [];
    const key = `${this.job.status}|${files.map((f) => `${f.name}:${f.size}`).join(',')}|${Boolean(this.job.summary)}`;
    if (key === this.filesKey) return;
    this.filesKey = key;
    if (this.freeSummary) this.freeSummary();
    this.freeSummary = null;
    const sections = [];

    // The pictures in the order the server lists them (the main ones first, then any others).
    const images = files.filter((file) => isImageFile(file.name));
    if (images.length > 0 && !isActive(this.job.status)) {
      sections.push(element('section', { className: 'panel-section', 'aria-labelledby': 'images-heading' },
        element('h3', { id: 'images-heading' }, 'Images'),
        element('div', { className: 'image-grid' }, images.map(({ name, url }) => {
          const caption = fileCaption(name);
          return element('figure', { className: 'result-image' },
            resultImage(url, `${caption} (${name})`, name),
            element('figcaption', {}, caption, ' · ', downloadLink(url, name, 'download')));
        }))));
    }

    if (this.job.summary) {
      const charts = element('div', { className: 'summary-charts' });
      sections.push(element('section', { className: 'panel-section', 'aria-labelledby': 'summary-heading' },
        element('h3', { id: 'summary-heading' }, 'Summary'), charts));
      this.pendingSummary = charts;
    }

    if (files.length > 0) {
      sections.push(element('section', { className: 'panel-section', 'aria-labelledby': 'files-heading' },
        element('h3', { id: 'files-heading' }, 'Files'),
        element('ul', { className: 'file-list' }, files.map((file) => element('li', {},
          element('span', { className: 'file-name' }, downloadLink(file.url, file.name),
            element('span', { className: 'file-note' }, fileCaption(file.name))),
          element('span', { className: 'file-size' }, formatBytes(file.size)))))));
    }

    this.outputs.replaceChildren(...sections);
    // The summary charts measure their width, so they are drawn once their section is in the page.
    if (this.pendingSummary) {
      this.freeSummary = renderSummary(this.pendingSummary, this.job.summary);
      this.pendingSummary = null;
    }
  }

  async cancel() {
    this.cancelButton.disabled = true;
    try {
      const job = await cancelJob(this.id);
      this.update(job);
      this.message.textContent = job.status === 'cancelled' ? 'The job was cancelled.' : 'Cancelling: the job stops at its next record.';
    } catch (error) {
      if (error instanceof ApiError && error.status === 409) this.message.textContent = 'The job has already finished.';
      else this.message.textContent = `Cancelling failed: ${error.message}`;
    } finally {
      this.cancelButton.disabled = false;
      this.onChanged();
    }
  }

  /** Queues the failed or cancelled job again: a failed one goes on from its last checkpoint, a cancelled one
   *  (whose checkpoint went with the cancel) starts over. */
  async resume() {
    this.resumeButton.disabled = true;
    try {
      const before = this.job;
      const job = await resumeJob(this.id);
      // The job runs again: its stream starts over from the first record.
      if (this.stopStream) this.stopStream();
      this.chart.destroy();
      this.follow();
      this.job = null;
      this.update(job);
      this.staleFinishedAt = before ? before.finished_at : null;
    } catch (error) {
      this.message.textContent = `Resuming failed: ${error.message}`;
    } finally {
      this.resumeButton.disabled = false;
      this.onChanged();
    }
  }

  destroy() {
    if (this.stopStream) this.stopStream();
    if (this.freeSummary) this.freeSummary();
    this.chart.destroy();
  }
}
