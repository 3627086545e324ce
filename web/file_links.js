// Result files as images and download links. Served on loopback without a token, plain URLs do; with a
// token, which neither <img> nor a link can send, the file is fetched with the header and shown from a blob.

import { authHeaders, hasToken } from './server_api.js';
import { element } from './dom.js';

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
