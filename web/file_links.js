// Result files as images and download links, and what each one is. Served on loopback without a token, plain
// URLs do; with a token, which neither <img> nor a link can send, the file is fetched with the header and shown
// from a blob.

import { authHeaders, hasToken } from './server_api.js';
import { element } from './dom.js';

/** What the result files a job may have are, by name: the captions of its images and the notes of its file
 *  list. A file named nowhere here (a picture the runner has newly learnt to write, a snapshot) is still
 *  shown, with a caption made from its name. */
const kFileCaptions = {
  'job.json': 'The job as run, every default filled in',
  'series.csv': 'One row per progress record',
  'summary.json': 'The headline numbers',
  'result.h5': 'Final state, series and analyses (HDF5)',
  'packing.vtu': 'The final packing, for ParaView',
  'packing.pvd': 'The snapshots over time, for ParaView',
  'packing.png': 'The packing',
  'packing_orientation.png': 'Coloured by orientation',
  'packing_cn.png': 'Coloured by coordination number',
  'density.png': 'Density against time',
  'wall_order.png': 'Order against the distance from the walls',
};

/** The caption of result file `name`: the table's, "Snapshot N" for packing_NNNN.*, else its name in words
 *  ("packing_contacts.png" reads "Packing contacts"). */
export function fileCaption(name) {
  if (Object.hasOwn(kFileCaptions, name)) return kFileCaptions[name];
  const snapshot = /^packing_(\d+)\.[a-z0-9]+$/i.exec(name);
  if (snapshot) return `Snapshot ${Number(snapshot[1])}`;
  const words = name.replace(/\.[^.]*$/, '').replace(/[_-]+/g, ' ').trim();
  return words ? words[0].toUpperCase() + words.slice(1) : name;
}

/** True for the files a browser shows as pictures. */
export function isImageFile(name) {
  return /\.(png|jpe?g|gif|svg|webp)$/i.test(name);
}

async function blobUrl(url) {
  const response = await fetch(url, { headers: authHeaders(), cache: 'no-store' });
  if (!response.ok) throw new Error(`${url} answered ${response.status}`);
  return URL.createObjectURL(await response.blob());
}

/** An <img> of the result file at `url` (inline, not as an attachment). */
export function resultImage(url, alt, name) {
  const inline = `${url}?inline=1`;
  const image = element('img', { alt, loading: 'lazy', dataset: { file: name } });
  if (!hasToken()) image.src = inline;
  else blobUrl(inline).then((src) => { image.src = src; }, () => { image.alt = `${alt}: could not be loaded`; });
  return image;
}

/** A link that downloads the result file at `url` as `name`; it reads `text` (the name unless given). */
export function downloadLink(url, name, text = name) {
  const link = element('a', { href: url, download: name, className: 'file-link' }, text);
  if (hasToken()) {
    link.addEventListener('click', async (event) => {
      event.preventDefault();
      const src = await blobUrl(url);
      const temporary = element('a', { href: src, download: name });
      document.body.append(temporary);
      temporary.click();
      temporary.remove();
      setTimeout(() => URL.revokeObjectURL(src), 60000);  // after the browser has taken the file
    });
  }
  return link;
}
