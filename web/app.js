// The status page: polls the server for its jobs and studies, shows the one named in the URL fragment
// (#job=<id> or #study=<id>), and says so while the server cannot be reached.

import { getJob, getStudy, listJobs, listStudies, onReachabilityChange } from './server_api.js';
import { JobForm } from './job_form.js';
import { JobList } from './job_list.js';
import { JobView } from './job_view.js';
import { StudyForm } from './study_form.js';
import { StudyList } from './study_list.js';
import { StudyView } from './study_view.js';

const kPollInterval_ms = 2000;

const banner = document.getElementById('connection-banner');
const viewBox = document.getElementById('job-view');
const list = new JobList(document.getElementById('job-list'));
const studyList = new StudyList(document.getElementById('study-list'));
const placeholder = viewBox.firstElementChild;
let view = null;
let jobs = [];
let studies = [];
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

/** What the URL fragment names: { kind: 'job' | 'study', id }, or null. */
function selected() {
  const match = /^#(job|study)=(.+)$/.exec(window.location.hash);
  return match ? { kind: match[1], id: decodeURIComponent(match[2]) } : null;
}

function selectedId(kind) {
  const chosen = selected();
  return chosen && chosen.kind === kind ? chosen.id : null;
}

function showSelected({ focus = false } = {}) {
  const chosen = selected();
  if (view && chosen && view.id === chosen.id && view.kind === chosen.kind) return;
  if (view) view.destroy();
  view = null;
  if (!chosen) {
    viewBox.replaceChildren(placeholder);
    return;
  }
  const onConnection = (connected) => {
    streamConnected = connected;
    showConnection();
  };
  view = chosen.kind === 'job'
    ? new JobView(viewBox, chosen.id, () => poll(), onConnection)
    : new StudyView(viewBox, chosen.id, () => poll(), onConnection);
  view.kind = chosen.kind;
  const known = (chosen.kind === 'job' ? jobs : studies).find((item) => item.id === chosen.id);
  if (known) view.update(known);
  list.update(jobs, selectedId('job'));
  studyList.update(studies, selectedId('study'));
  if (focus) document.getElementById('job-heading').focus();
  refreshSelected();
}

/** The selected job or study may be missing from the list (another page's id); ask for it alone then. */
async function refreshSelected() {
  const chosen = selected();
  if (!view || !chosen) return;
  const known = chosen.kind === 'job' ? jobs : studies;
  if (known.some((item) => item.id === chosen.id)) return;
  try {
    const item = chosen.kind === 'job' ? await getJob(chosen.id) : await getStudy(chosen.id);
    if (view && view.id === chosen.id) view.update(item);
  } catch (error) {
    if (error.status === 404 && view && view.id === chosen.id) view.showMissing();
  }
}

async function poll() {
  clearTimeout(pollTimer);
  try {
    const [jobAnswer, studyAnswer] = await Promise.all([listJobs(), listStudies()]);
    jobs = Array.isArray(jobAnswer.jobs) ? jobAnswer.jobs : [];
    studies = Array.isArray(studyAnswer.studies) ? studyAnswer.studies : [];
    list.update(jobs, selectedId('job'));
    studyList.update(studies, selectedId('study'));
    const chosen = selected();
    const item = chosen && (chosen.kind === 'job' ? jobs : studies).find((candidate) => candidate.id === chosen.id);
    if (view && item) view.update(item);
    else refreshSelected();
  } catch {
    // Unreachable or refused: the banner says so, and the next poll tries again.
  }
  pollTimer = setTimeout(poll, kPollInterval_ms);
}

const jobForm = new JobForm(document.getElementById('job-form'), (job) => {
  jobs = [job, ...jobs.filter((other) => other.id !== job.id)];
  window.location.hash = `job=${encodeURIComponent(job.id)}`;
  poll();
});

new StudyForm(document.getElementById('study-form'), jobForm, (study) => {
  studies = [study, ...studies.filter((other) => other.id !== study.id)];
  window.location.hash = `study=${encodeURIComponent(study.id)}`;
  poll();
});

window.addEventListener('hashchange', () => showSelected({ focus: true }));
showSelected();
poll();
