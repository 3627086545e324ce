// Talks to the cubepack server's /api: JSON in and out, the bearer token when the page was given one,
// and one place that notices when the server cannot be reached.

const token = new URLSearchParams(window.location.search).get('token');

/** An answer of the server that is not a success: its status and the JSON body it sent, if any. */
export class ApiError extends Error {
  constructor(status, body) {
    super(body && body.error ? body.error : `the server answered ${status}`);
    this.status = status;
    this.body = body || {};
  }
}

const reachabilityListeners = new Set();
let reachable = true;

/** Calls `listener(reachable)` whenever the server goes from reachable to unreachable or back. */
export function onReachabilityChange(listener) {
  reachabilityListeners.add(listener);
}

function setReachable(value) {
  if (value === reachable) return;
  reachable = value;
  for (const listener of reachabilityListeners) listener(value);
}

/** The headers every /api call carries. */
export function authHeaders() {
  return token ? { Authorization: `Bearer ${token}` } : {};
}

/** True when the page was opened with a token, which EventSource cannot send. */
export function hasToken() {
  return Boolean(token);
}

/**
 * Sends one request and returns the parsed JSON body. Throws ApiError for an HTTP error answer and
 * TypeError when the server cannot be reached (then the page shows it as unreachable).
 */
export async function request(method, path, body) {
  const headers = { Accept: 'application/json', ...authHeaders() };
  const init = { method, headers, cache: 'no-store' };
  if (body !== undefined) {
    headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (error) {
    setReachable(false);
    throw error;
  }
  setReachable(true);
  const text = await response.text();
  let parsed = null;
  if (text) {
    try {
      parsed = JSON.parse(text);
    } catch {
      parsed = { error: text.trim() };
    }
  }
  if (!response.ok) throw new ApiError(response.status, parsed);
  return parsed;
}

export const listJobs = () => request('GET', '/api/jobs');
export const getJob = (id) => request('GET', `/api/jobs/${encodeURIComponent(id)}`);
export const submitJob = (job) => request('POST', '/api/jobs', job);
export const cancelJob = (id) => request('DELETE', `/api/jobs/${encodeURIComponent(id)}`);
export const resumeJob = (id) => request('POST', `/api/jobs/${encodeURIComponent(id)}/resume`);
export const listStudies = () => request('GET', '/api/studies');
export const getStudy = (id) => request('GET', `/api/studies/${encodeURIComponent(id)}`);
export const submitStudy = (study) => request('POST', '/api/studies', study);
export const cancelStudy = (id) => request('DELETE', `/api/studies/${encodeURIComponent(id)}`);
export const getDefaults = () => request('GET', '/api/defaults');
export const estimateJob = (job) => request('POST', '/api/jobs/estimate', job);
