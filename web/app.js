// The status page: polls the server for its jobs, shows the one named in the URL fragment (#job=<id>),
// and says so while the server cannot be reached.

import { getJob, listJobs, onReachabilityChange } from './server_api.js';
import { JobForm } from './job_form.js';
import { JobList } from './job_list.js';
import { JobView } from './job_view.js';

const kPollInterval_ms = 2000;

const banner = document.getElementById('connection-banner');
const viewBox = document.getElementById('job-view');
const list = new JobList(document.getElementById('job-list'));
const placeholder = viewBox.firstElementChild;
let view = null;
let jobs = [];
let pollTimer = null;
let streamConnected = true;
let serverReachable = true;

function showConnection() {
  const down = !serverReachable || !streamConnected;
  banner.hidden = !down;
  document.body.classList.toggle('offline', down);
}

onReachabilityChange((reachable) => {
  serverReachable = reachable;
  if (reachable) streamConnected = true;  // EventSource retries on its own; the poll is the reliable signal
  showConnection();
});

function selectedId() {
  const match = /^#job=(.+)$/.exec(window.location.hash);
  return match ? decodeURIComponent(match[1]) : null;
}

function showSelected({ focus = false } = {}) {
  const id = selectedId();
  if (view && view.id === id) return;
  if (view) view.destroy();
  view = null;
  if (!id) {
    viewBox.replaceChildren(placeholder);
    return;
  }
  view = new JobView(viewBox, id, () => poll(), (connected) => {
    streamConnected = connected;
    showConnection();
  });
  const known = jobs.find((job) => job.id === id);
  if (known) view.update(known);
  list.update(jobs, id);
  if (focus) document.getElementById('job-heading').focus();
  refreshSelected();
}

/** The selected job may be missing from the list (another page's id); ask for it alone then. */
async function refreshSelected() {
  const id = selectedId();
  if (!view || jobs.some((job) => job.id === id)) return;
  try {
    const job = await getJob(id);
    if (view && view.id === id) view.update(job);
  } catch (error) {
    if (error.status === 404 && view && view.id === id) view.showMissing();
  }
}

async function poll() {
  clearTimeout(pollTimer);
  try {
    const answer = await listJobs();
    jobs = Array.isArray(answer.jobs) ? answer.jobs : [];
    const id = selectedId();
    list.update(jobs, id);
    const job = jobs.find((candidate) => candidate.id === id);
    if (view && job) view.update(job);
    else refreshSelected();
  } catch {
    // Unreachable or refused: the banner says so, and the next poll tries again.
  }
  pollTimer = setTimeout(poll, kPollInterval_ms);
}

new JobForm(document.getElementById('job-form'), (job) => {
  jobs = [job, ...jobs.filter((other) => other.id !== job.id)];
  window.location.hash = `job=${encodeURIComponent(job.id)}`;
  poll();
});

window.addEventListener('hashchange', () => showSelected({ focus: true }));
showSelected();
poll();
