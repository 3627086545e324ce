// The status page in a real browser against a real server: Debian's Chromium, headless, driven by
// playwright-core. Checks that the form starts from the server's default job and shows the server's estimate
// of the job as its fields change, submits a tiny job through the form, watches the chart gain points and the
// job finish, shows the pictures its file list names (one the page has no caption for too), downloads a result
// file, runs a two-member study from the study form and sees its chart gain both points, checks that a bad
// value shows the server's message next to its field, that the
// page says so when the server is gone and recovers when it is back, and that the console stays clean.
// A page of another origin (a second local HTTP server) tries to submit a job and read the job list: the
// server refuses it, while its own page (with and without a token) works.
//
// Usage: node status_page.test.mjs CUBEPACK_BINARY SOURCE_DIR OUTPUT_DIR
// Screenshots (1280 and 400 px wide) and the downloaded file go to OUTPUT_DIR.

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';

const [binary, sourceDir, outputDir] = process.argv.slice(2);
if (!binary || !sourceDir || !outputDir) {
  console.error('usage: node status_page.test.mjs CUBEPACK_BINARY SOURCE_DIR OUTPUT_DIR');
  process.exit(2);
}
const webDir = path.join(sourceDir, 'web');
// playwright-core lives in web/node_modules (installed by scripts/setup.sh), not beside this file.
const { chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core');

const kChromiumFlags = ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const kServerStart_ms = 20000;
const kJobFinish_ms = 90000;

// A job that runs the whole protocol (pour, vibrate, relax) in a few seconds: 100 cubes of 2 spheres per
// edge in a periodic 4a × 4a box, 5 cycles. Periodic so the density sampling region is not empty.
const kTinyJob = {
  name: 'browser-tiny', seed: '1', 'particle.count': '100', 'particle.side': '0.01',
  'particle.spheres_per_edge': '2', 'container.width': '0.04', 'container.depth': '0.04',
  'vibration.frequency': '50', 'vibration.gamma': '2', 'vibration.cycles': '5',
};

fs.mkdirSync(outputDir, { recursive: true });
const scratch = fs.mkdtempSync(path.join(os.tmpdir(), 'cubepack-browser-'));
const dataDir = path.join(scratch, 'data');
let server = null;
let context = null;
let passed = 0;
let otherSite = null;
const refusals = [];  // the server's "refused" log lines

function check(condition, what) {
  if (!condition) throw new Error(`check failed: ${what}`);
  passed += 1;
  console.log(`ok ${passed} - ${what}`);
}

/** Starts `cubepack serve` and resolves with the port of its "listening" log line. */
function startServer(port, extraArgs = []) {
  const child = spawn(binary, ['serve', '--port', String(port), '--data', dataDir, '--web', webDir, '--workers', '1', ...extraArgs],
    { stdio: ['ignore', 'inherit', 'pipe'] });
  server = child;
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('the server did not log "listening" in time')), kServerStart_ms);
    child.on('exit', (code) => reject(new Error(`the server exited with ${code} before listening`)));
    readline.createInterface({ input: child.stderr }).on('line', (line) => {
      let entry = null;
      try {
        entry = JSON.parse(line);
      } catch {
        process.stderr.write(`server: ${line}\n`);
        return;
      }
      if (entry.event !== 'request') process.stderr.write(`server: ${line}\n`);  // one per poll: too many
      if (entry.event === 'refused') refusals.push(entry);
      if (entry.event === 'listening' && Number.isInteger(entry.port)) {
        clearTimeout(timer);
        resolve(entry.port);
      }
    });
  });
}

function stopServer() {
  if (!server || server.exitCode !== null) return Promise.resolve();
  const child = server;
  return new Promise((resolve) => {
    child.on('exit', resolve);
    child.kill('SIGTERM');
  });
}

/** A page on a second origin (another port of 127.0.0.1) that tries to use the cubepack server's API. */
function startOtherSite(apiBase) {
  const page = `<!doctype html><title>another site</title><script>
    window.attempts = (async () => {
      const job = JSON.stringify({ name: 'from-another-site', particle: { count: 10 } });
      const out = {};
      for (const [what, init] of [
        ['simple', { method: 'POST', body: job, headers: { 'Content-Type': 'text/plain' } }],
        ['json', { method: 'POST', body: job, headers: { 'Content-Type': 'application/json' } }],
        ['list', { method: 'GET' }],
      ]) {
        try {
          const response = await fetch('${apiBase}/api/jobs', init);
          out[what] = 'answered ' + response.status;
        } catch (error) {
          out[what] = 'refused: ' + error.name;
        }
      }
      return out;
    })();
  </script>`;
  const site = http.createServer((request, response) => {
    response.writeHead(200, { 'Content-Type': 'text/html; charset=utf-8' });
    response.end(page);
  });
  return new Promise((resolve) => site.listen(0, '127.0.0.1', () => resolve(site)));
}

async function main() {
  let port = await startServer(0);
  const base = `http://127.0.0.1:${port}`;
  console.log(`server on ${base}`);

  context = await chromium.launchPersistentContext(path.join(scratch, 'profile'), {
    executablePath: '/usr/bin/chromium', headless: true, args: kChromiumFlags,
    viewport: { width: 1280, height: 900 }, acceptDownloads: true,
  });
  const page = context.pages()[0] || await context.newPage();
  const consoleErrors = [];
  let expectingErrors = false;  // while the server is deliberately down, refused requests are the point
  page.on('console', (message) => {
    // Chromium logs every 4xx answer to the console: an estimate of a job being typed in may be a 400 (the
    // form shows its message), which is no error of the page's.
    const estimate400 = message.text().includes('status of 400') && message.location().url.endsWith('/api/jobs/estimate');
    if (message.type() === 'error' && !expectingErrors && !estimate400) consoleErrors.push(message.text());
  });
  page.on('pageerror', (error) => consoleErrors.push(`uncaught: ${error.message}`));

  await page.goto(base + '/');
  await page.waitForSelector('form.job-form');
  // The form starts from the server's default job.
  const defaults = await (await page.request.get(`${base}/api/defaults`)).json();
  await page.waitForFunction(() => document.querySelector('[name="particle.count"]').value !== '');
  const prefilled = {
    name: defaults.name, 'particle.count': defaults.particle.count, 'particle.side': defaults.particle.side,
    'particle.spheres_per_edge': defaults.particle.spheres_per_edge,
    'material.sliding_friction': defaults.material.sliding_friction, 'container.width': defaults.container.width,
    'vibration.frequency': defaults.vibration.frequency, 'vibration.gamma': defaults.vibration.gamma,
    'vibration.cycles': defaults.vibration.cycles,
  };
  for (const [name, value] of Object.entries(prefilled)) {
    check(await page.inputValue(`[name="${name}"]`) === String(value), `the form's ${name} is the default job's (${value})`);
  }
  check(defaults.particle.count === 600, 'the default job is examples/default.json (600 cubes)');

  // The estimate of the default job, and how it follows the particle count.
  const estimateNumber = (key) => page.textContent(`.estimate [data-estimate="${key}"] dd`);
  await page.waitForSelector('.estimate[data-state="accepted"]');
  const spheres = (count) => (count * defaults.particle.spheres_per_edge ** 3).toLocaleString('en');
  check(await estimateNumber('element-spheres') === spheres(600), `the estimate shows ${spheres(600)} element spheres`);
  check(/\d/.test(await estimateNumber('memory')) && /about \d/.test(await estimateNumber('wall-time')),
    `the estimate shows the memory (${await estimateNumber('memory')}) and wall time (${await estimateNumber('wall-time')})`);
  check((await page.textContent('.estimate-verdict')).includes('Within this server’s limits'), 'the default job is within the limits');
  const memoryBefore = await estimateNumber('memory');
  await page.fill('[name="particle.count"]', '800');
  await page.waitForFunction((text) => document.querySelector('.estimate [data-estimate="element-spheres"] dd')?.textContent === text
    && document.querySelector('.estimate').dataset.state === 'accepted', spheres(800));
  check(await estimateNumber('memory') !== memoryBefore,
    `with 800 cubes the estimate changes (${spheres(800)} element spheres, ${memoryBefore} → ${await estimateNumber('memory')})`);
  await page.fill('[name="particle.count"]', '50000');
  await page.waitForSelector('.estimate[data-state="refused"]');
  const refusal = await page.textContent('.estimate-verdict');
  check(refusal.includes('would refuse') && refusal.includes('--max-particles'),
    `with 50000 cubes the form says the server would refuse the job ("${refusal.trim()}")`);
  await page.locator('.form-panel').screenshot({ path: path.join(outputDir, 'estimate-refused-1280.png') });
  await page.click('button:text("Reset to defaults")');
  await page.waitForFunction((text) => document.querySelector('.estimate [data-estimate="element-spheres"] dd')?.textContent === text
    && document.querySelector('.estimate').dataset.state === 'accepted', spheres(600));
  check(await page.inputValue('[name="particle.count"]') === '600', 'Reset to defaults puts the default job back, and its estimate');

  // A bad value: the server's own message appears next to that field.
  await page.fill('[name="particle.count"]', '0');
  const [rejected] = await Promise.all([
    page.waitForResponse((response) => response.url().endsWith('/api/jobs') && response.request().method() === 'POST'),
    page.click('button[type="submit"]'),
  ]);
  const rejection = await rejected.json();
  check(rejected.status() === 400, 'the server rejects a job with 0 cubes');
  const countError = page.locator('[data-error-for="particle.count"]');
  await countError.waitFor({ state: 'visible' });
  const serverMessage = (rejection.errors || []).find((entry) => entry.field === 'particle.count')?.error || rejection.error;
  check((await countError.textContent()).includes(serverMessage), `the count field shows the server's message "${serverMessage}"`);
  check(await page.getAttribute('[name="particle.count"]', 'aria-invalid') === 'true', 'the count field is marked invalid');
  check(await page.evaluate(() => document.activeElement.name) === 'particle.count', 'the focus moves to the invalid field');
  await page.screenshot({ path: path.join(outputDir, 'field-error-1280.png') });
  // Chromium logs every 4xx answer to the console; this one was asked for.
  const rejectedLog = consoleErrors.findIndex((text) => text.includes('status of 400'));
  if (rejectedLog >= 0) consoleErrors.splice(rejectedLog, 1);

  // The tiny job, submitted from the keyboard (Enter in a field).
  for (const [name, value] of Object.entries(kTinyJob)) await page.fill(`[name="${name}"]`, value);
  await page.check('[name="container.periodic_xy"]');
  const [accepted] = await Promise.all([
    page.waitForResponse((response) => response.url().endsWith('/api/jobs') && response.request().method() === 'POST'),
    page.press('[name="vibration.cycles"]', 'Enter'),
  ]);
  check(accepted.status() === 201, 'the server accepts the tiny job');
  const created = await accepted.json();
  await page.waitForFunction((id) => window.location.hash === `#job=${id}`, created.id);
  check(!(await page.isVisible('[data-error-for="particle.count"]')), 'the field error is gone after a good submission');
  await page.waitForSelector(`.job-table tr[data-job-id="${created.id}"]`);
  check(true, 'the job appears in the job list');

  // The chart gains points while the job runs.
  const points = () => page.getAttribute('#density-chart', 'data-points').then(Number);
  await page.waitForFunction(() => Number(document.querySelector('#density-chart')?.dataset.points) > 0, null, { timeout: kJobFinish_ms });
  const early = await points();
  await page.waitForFunction((n) => Number(document.querySelector('#density-chart').dataset.points) > n, early, { timeout: kJobFinish_ms });
  check(await points() > early, `the chart gains points (${early} → ${await points()})`);
  await page.screenshot({ path: path.join(outputDir, 'running-1280.png'), fullPage: true });

  // The job finishes; its images (when the renderer wrote them) and files appear.
  await page.waitForSelector('#job-view .badge-done', { timeout: kJobFinish_ms });
  check(true, 'the job view shows the job done');
  const done = await (await page.request.get(`${base}/api/jobs/${created.id}`)).json();
  const fileNames = done.files.map((file) => file.name);
  await page.waitForSelector('.file-list a.file-link');
  const records = (await (await page.request.get(`${base}/api/jobs/${created.id}/progress`)).text()).trim().split('\n');
  await page.waitForFunction((n) => Number(document.querySelector('#density-chart').dataset.points) >= n, records.length);
  check(await points() === records.length, `the chart holds every progress record (${records.length})`);
  check(/\d\.\d{4}/.test(await page.textContent('[data-stat="loose-density"] dd')), 'the loose density is shown');
  check(/\d\.\d{4}/.test(await page.textContent('[data-stat="density"] dd')), 'the current density is shown');
  await page.waitForSelector('.summary-charts canvas');
  check(await page.locator('.summary-charts canvas').count() >= 2, 'the summary has its small charts');
  if (fileNames.includes('packing.png')) {
    const image = page.locator('img[data-file="packing.png"]');
    await image.scrollIntoViewIfNeeded();
    await page.waitForFunction(() => document.querySelector('img[data-file="packing.png"]')?.naturalWidth > 0);
    check(true, 'the packing image is shown');
  } else {
    console.log('# the server lists no packing.png for this job: the image check is skipped');
  }
  for (const name of fileNames) {
    check(await page.locator(`.file-list a[download="${name}"]`).count() === 1, `a download link for ${name}`);
  }

  // A download link gives the file.
  const [download] = await Promise.all([
    page.waitForEvent('download'),
    page.click('.file-list a[download="summary.json"]'),
  ]);
  const saved = path.join(outputDir, 'downloaded-summary.json');
  await download.saveAs(saved);
  const listed = done.files.find((file) => file.name === 'summary.json');
  check(fs.statSync(saved).size === listed.size, `the downloaded summary.json has the listed size (${listed.size} B)`);
  check(JSON.parse(fs.readFileSync(saved, 'utf8')).steps === done.summary.steps, 'the downloaded summary.json is the job\'s');

  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: path.join(outputDir, 'done-1280.png'), fullPage: true });

  // The pictures are those the file list names: each has its caption; one the page knows nothing of (as a
  // newer runner might list it) appears too, captioned from its name.
  for (const name of fileNames.filter((name) => name.endsWith('.png'))) {
    check(await page.locator(`.result-image img[data-file="${name}"]`).count() === 1, `the view shows the listed picture ${name}`);
  }
  if (fileNames.includes('packing.png')) {
    check((await page.textContent('.result-image:has(img[data-file="packing.png"]) figcaption')).startsWith('The packing'),
      'packing.png has its caption');
    const extra = { ...done.files.find((file) => file.name === 'packing.png'), name: 'packing_contact_network.png' };
    const addExtra = async (route) => {
      const answer = await route.fetch();
      const body = await answer.json();
      for (const job of body.jobs || [body]) if (job.id === created.id) job.files = [...job.files, extra];
      await route.fulfill({ response: answer, json: body });
    };
    const listed = (url) => url.pathname === '/api/jobs' || url.pathname === `/api/jobs/${created.id}`;
    await page.route(listed, addExtra);
    await page.waitForSelector('.result-image img[data-file="packing_contact_network.png"]', { timeout: 10000 });
    check((await page.textContent('.result-image:has(img[data-file="packing_contact_network.png"]) figcaption'))
      .startsWith('Packing contact network'), 'a picture the page has no caption for is shown, captioned from its name');
    await page.unroute(listed, addExtra);
    await page.waitForSelector('.result-image img[data-file="packing_contact_network.png"]', { state: 'detached', timeout: 10000 });
  }

  // A two-member study of the tiny job (Γ = 2 and 4, one seed), from the study form: its chart gains both
  // points, its members link to their jobs, and its pictures appear once it has ended.
  await page.click('#study-form-box > summary');
  await page.fill('#study-name', 'browser-study');
  await page.selectOption('#study-axis1', 'vibration.gamma');
  await page.fill('#study-values1', '2, 4');
  await page.fill('#study-seeds', '1');
  const [studyPosted] = await Promise.all([
    page.waitForResponse((response) => response.url().endsWith('/api/studies') && response.request().method() === 'POST'),
    page.click('.study-form button[type="submit"]'),
  ]);
  check(studyPosted.status() === 201, 'the server accepts the two-member study');
  const study = await studyPosted.json();
  await page.waitForFunction((id) => window.location.hash === `#study=${id}`, study.id);
  await page.waitForSelector(`.study-table tr[data-study-id="${study.id}"]`);
  check(true, 'the study appears in the study list');
  // The study's own badge (its members' rows have badges of their own).
  await page.waitForSelector('#job-view .job-title .badge-done', { timeout: kJobFinish_ms });
  check(true, 'the study view shows the study done');
  // Final and loose density at each of the two values of Γ.
  await page.waitForFunction(() => Number(document.querySelector('#study-chart')?.dataset.points) === 4, null,
    { timeout: 10000 });
  check(true, 'the study chart shows both points (final and loose density at Γ = 2 and 4)');
  const memberLinks = page.locator('.member-table tbody tr th a');
  check(await memberLinks.count() === 2, 'the study view lists its two members');
  check(/\d\.\d{4}/.test(await page.textContent('.member-table tbody tr:first-child td[data-label="Final"]')),
    'a member\'s final density is shown');
  const firstMember = study.members[0].job;
  check(await page.getAttribute('.member-table tbody tr:first-child th a', 'href') === `#job=${firstMember}`,
    'a member links to its job view');
  await page.waitForFunction(() => document.querySelector('img[data-file="density_vs_gamma.png"]')?.naturalWidth > 0,
    null, { timeout: 10000 });
  check(true, 'the study\'s density picture is shown');
  check(await page.locator('#job-view .file-list a[download="members.csv"]').count() === 1, 'a download link for members.csv');
  await page.locator('#job-panel').screenshot({ path: path.join(outputDir, 'study-1280.png') });
  await page.click('.member-table tbody tr:first-child th a');
  await page.waitForSelector('#job-view .badge-done');
  check((await page.textContent('#job-heading')).includes('browser-study/gamma=2_seed=1'), 'the member\'s job view opens');
  await page.click('#study-form-box > summary');  // folded again

  // A long job, cancelled with the keyboard from its view while it runs.
  await page.fill('[name="name"]', 'browser-cancel');
  await page.fill('[name="vibration.cycles"]', '1000');
  const [long] = await Promise.all([
    page.waitForResponse((response) => response.url().endsWith('/api/jobs') && response.request().method() === 'POST'),
    page.click('button[type="submit"]'),
  ]);
  const longJob = await long.json();
  await page.waitForFunction((id) => window.location.hash === `#job=${id}`, longJob.id);
  await page.waitForSelector('#job-view .badge-running', { timeout: kJobFinish_ms });
  await page.focus('#job-view button.danger');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#job-view .badge-cancelled', { timeout: kJobFinish_ms });
  check(true, 'the cancel button stops a running job');
  check(await page.isHidden('#job-view button.danger'), 'the cancel button is gone once the job has ended');
  // Resumed, the cancelled job runs again (from the start: a cancel removes the checkpoint); cancelled once
  // more, within a second, it stops.
  await page.click('#job-view button.resume');
  await page.waitForSelector('#job-view .badge-running', { timeout: kJobFinish_ms });
  check(await page.isHidden('#job-view button.resume'), 'the resume button queues the cancelled job again and it runs');
  await page.click('#job-view button.danger');
  await page.waitForSelector('#job-view .badge-cancelled', { timeout: kJobFinish_ms });
  check(true, 'the resumed job is cancelled again');
  await page.goto(`${base}/#job=${created.id}`);
  await page.waitForSelector('#job-view .badge-done');
  await page.setViewportSize({ width: 400, height: 860 });
  await page.waitForTimeout(300);  // the charts follow their new width on the next frame
  await page.screenshot({ path: path.join(outputDir, 'done-400.png'), fullPage: true });
  await page.locator('#job-panel').screenshot({ path: path.join(outputDir, 'job-400.png') });
  const pageWidth = await page.evaluate(() => document.documentElement.scrollWidth);
  const wideElements = await page.evaluate(() => [...document.querySelectorAll('body *')]
    .filter((node) => node.getBoundingClientRect().right > 401 && !node.closest('[hidden]'))
    .slice(0, 5).map((node) => `${node.tagName.toLowerCase()}.${node.className}`));
  check(pageWidth <= 400, `nothing overflows sideways at 400 px (page ${pageWidth} px wide${
    wideElements.length ? `; too wide: ${wideElements.join(', ')}` : ''})`);
  await page.setViewportSize({ width: 1280, height: 900 });

  // Another site's page tries the API: the browser sends its simple POST, the server refuses it (403), the
  // JSON POST's preflight is refused so it is never sent, and the list cannot be read across origins.
  const jobsBefore = (await (await page.request.get(`${base}/api/jobs`)).json()).jobs.length;
  otherSite = await startOtherSite(base);
  const other = await context.newPage();
  const refusedBefore = refusals.length;
  await other.goto(`http://127.0.0.1:${otherSite.address().port}/`);
  const attempts = await other.evaluate(() => window.attempts);
  await page.waitForTimeout(200);  // the server's log lines of the refusals
  const seen = refusals.slice(refusedBefore).map((entry) => `${entry.method} ${entry.status} ${entry.field}`);
  console.log(`# another site's attempts: ${JSON.stringify(attempts)}; the server refused: ${seen.join(', ')}`);
  check(attempts.simple.startsWith('refused') && attempts.json.startsWith('refused') && attempts.list.startsWith('refused'),
    'another site\'s page can neither submit a job nor read the job list');
  check(seen.includes('POST 403 Origin'), 'the server refuses the other site\'s simple POST with 403 (Origin)');
  check(seen.includes('OPTIONS 403 Origin'), 'the server refuses the other site\'s preflight of a JSON POST');
  const jobsAfter = (await (await page.request.get(`${base}/api/jobs`)).json()).jobs.length;
  check(jobsAfter === jobsBefore, `the other site made no job (${jobsBefore} jobs before and after)`);
  await other.close();
  otherSite.close();
  otherSite = null;

  check(consoleErrors.length === 0, `no errors in the browser console${consoleErrors.length ? `: ${consoleErrors.join(' | ')}` : ''}`);

  // The server goes away: the page says so; it comes back on the same port: the page recovers.
  expectingErrors = true;
  await stopServer();
  await page.waitForSelector('#connection-banner', { state: 'visible', timeout: 15000 });
  check((await page.textContent('#connection-banner')).includes('unreachable'), 'the page says the server is unreachable');
  await page.screenshot({ path: path.join(outputDir, 'unreachable-1280.png') });
  port = await startServer(port);
  await page.waitForSelector('#connection-banner', { state: 'hidden', timeout: 15000 });
  check(true, 'the page reconnects when the server is back');
  await page.waitForSelector(`.job-table tr[data-job-id="${created.id}"]`);
  check(true, 'the job list is back after reconnecting');

  // With a token: the page given it in its address lists, submits and cancels, its requests carrying it.
  await stopServer();
  port = await startServer(port, ['--token', 'browser-token']);
  expectingErrors = false;
  await page.goto(`${base}/?token=browser-token#job=${created.id}`);
  await page.waitForSelector(`.job-table tr[data-job-id="${created.id}"]`);
  await page.waitForSelector('#job-view .badge-done');
  check(true, 'with a token the page lists the jobs and shows a finished one');
  await page.fill('[name="name"]', 'browser-token-job');
  const [withToken] = await Promise.all([
    page.waitForResponse((response) => response.url().endsWith('/api/jobs') && response.request().method() === 'POST'),
    page.click('button[type="submit"]'),
  ]);
  check(withToken.status() === 201, 'with a token the page submits a job');
  const tokenJob = await withToken.json();
  await page.waitForSelector('#job-view .badge-running, #job-view .badge-queued', { timeout: kJobFinish_ms });
  await page.focus('#job-view button.danger');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#job-view .badge-cancelled', { timeout: kJobFinish_ms });
  check(true, `with a token the page cancels its job (${tokenJob.id})`);
  check(consoleErrors.length === 0, `no errors in the browser console with a token${consoleErrors.length ? `: ${consoleErrors.join(' | ')}` : ''}`);
}

// Killed from outside (CTest's timeout, Ctrl-C): take the server down too, it would outlive the test.
for (const signal of ['SIGTERM', 'SIGINT']) {
  process.on(signal, () => {
    if (server && server.exitCode === null) server.kill('SIGKILL');
    fs.rmSync(scratch, { recursive: true, force: true });
    process.exit(1);
  });
}

try {
  await main();
  console.log(`${passed} passed, 0 failed`);
} catch (error) {
  console.error(error.stack || String(error));
  console.log(`${passed} passed, 1 failed`);
  process.exitCode = 1;
} finally {
  if (otherSite) otherSite.close();
  if (context) await context.close().catch(() => {});
  await stopServer();
  fs.rmSync(scratch, { recursive: true, force: true });
}
