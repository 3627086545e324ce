// Follows a job's progress records: every record from the first, then live until the job ends.
// Without a token it uses EventSource, which reconnects by itself and resumes with Last-Event-ID; with a
// token (which EventSource cannot send) it reads the NDJSON stream with fetch and resumes with ?after=n.

import { authHeaders, hasToken } from './server_api.js';

const kRetryDelay_ms = 2000;

/**
 * Starts following `progressUrl`. `onRecord(record)` is called once per record in order, `onEnd(status)`
 * once when the job has ended, `onConnection(connected)` when the stream drops or comes back.
 * Returns a function that stops following.
 */
export function followProgress(progressUrl, { onRecord, onEnd, onConnection }) {
  let lastSeq = -1;
  const deliver = (record) => {
    if (!Number.isInteger(record.seq) || record.seq <= lastSeq) return;  // a resumed stream may repeat one
    lastSeq = record.seq;
    onRecord(record);
  };
  return hasToken()
    ? followWithFetch(progressUrl, deliver, () => lastSeq, onEnd, onConnection)
    : followWithEventSource(progressUrl, deliver, () => lastSeq, onEnd, onConnection);
}

function followWithEventSource(url, deliver, lastSeq, onEnd, onConnection) {
  let source = null;
  let retryTimer = null;
  let ended = false;
  const open = () => {
    // Within one EventSource the browser resumes with Last-Event-ID; a new one resumes with ?after=n.
    source = new EventSource(lastSeq() >= 0 ? `${url}?after=${lastSeq()}` : url);
    source.addEventListener('open', () => onConnection(true));
    source.addEventListener('progress', (event) => deliver(JSON.parse(event.data)));
    source.addEventListener('end', (event) => {
      // The server closes the response after this event; closing first keeps EventSource from reconnecting.
      ended = true;
      source.close();
      let status = null;
      try {
        status = JSON.parse(event.data).status;
      } catch {
        status = null;
      }
      onEnd(status);
    });
    source.addEventListener('error', () => {
      if (ended) return;
      onConnection(false);
      // An HTTP error answer makes EventSource give up for good; start a new one after a pause.
      if (source.readyState === EventSource.CLOSED) retryTimer = setTimeout(open, kRetryDelay_ms);
    });
  };
  open();
  return () => {
    ended = true;
    clearTimeout(retryTimer);
    source.close();
  };
}

function followWithFetch(url, deliver, lastSeq, onEnd, onConnection) {
  const controller = new AbortController();
  let stopped = false;
  const run = async () => {
    while (!stopped) {
      try {
        const resume = lastSeq() >= 0 ? `?after=${lastSeq()}` : '';
        const response = await fetch(url + resume, {
          headers: { Accept: 'application/x-ndjson', ...authHeaders() },
          signal: controller.signal,
          cache: 'no-store',
        });
        if (!response.ok) throw new Error(`progress stream answered ${response.status}`);
        onConnection(true);
        const reader = response.body.pipeThrough(new TextDecoderStream()).getReader();
        let buffered = '';
        for (;;) {
          const { value, done } = await reader.read();
          if (done) break;
          buffered += value;
          const lines = buffered.split('\n');
          buffered = lines.pop();
          for (const line of lines) if (line.trim()) deliver(JSON.parse(line));
        }
        // NDJSON carries no end event: the response ends when the job does.
        onEnd(null);
        return;
      } catch (error) {
        if (stopped) return;
        onConnection(false);
        await new Promise((resolve) => setTimeout(resolve, kRetryDelay_ms));
      }
    }
  };
  run();
  return () => {
    stopped = true;
    controller.abort();
  };
}
