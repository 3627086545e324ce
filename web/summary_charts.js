// A finished job's summary as small charts: coordination-number histogram, radial distribution function,
// and the orientational order parameters, next to the headline numbers.

import uPlot from '/vendor/uPlot.esm.js';
import { element } from './dom.js';
import { formatDensity, formatDuration, formatNumber } from './format.js';

const kSmallHeight_px = 170;

/** Renders `summary` (summary.json) into `container`; returns a function that frees the charts. */
export function renderSummary(container, summary) {
  const plots = [];
  const observers = [];
  const small = (title, description, build) => {
    const holder = element('div', { className: 'chart-plot', role: 'img', 'aria-label': description });
    const figure = element('figure', { className: 'small-chart' }, element('figcaption', {}, title), holder);
    container.append(figure);
    const plot = build(holder, holder.clientWidth || 280);
    if (!plot) return;
    plots.push(plot);
    const observer = new ResizeObserver(() => {
      if (holder.clientWidth > 0 && holder.clientWidth !== plot.width)
        plot.setSize({ width: holder.clientWidth, height: kSmallHeight_px });
    });
    observer.observe(holder);
    observers.push(observer);
  };

  container.replaceChildren(headlineNumbers(summary));

  const histogram = summary.coordination && summary.coordination.histogram;
  if (Array.isArray(histogram) && histogram.length > 0) {
    const cn = histogram.map((_, i) => i);
    small('Coordination number', `Histogram of coordination numbers, mean ${formatNumber(summary.coordination.mean)}`,
      (holder, width) => new uPlot(smallOptions(width, 'CN', 'cubes', {
        stroke: '#1d4ed8', fill: 'rgba(29, 78, 216, 0.55)', width: 1,
        paths: uPlot.paths.bars({ size: [0.7, 40] }), points: { show: false },
      }, { x: { time: false, range: [-0.5, cn.length - 0.5] } }, { incrs: [1, 2, 5, 10, 20] }), [cn, histogram], holder));
  }

  const rdf = summary.rdf;
  if (rdf && Array.isArray(rdf.r) && Array.isArray(rdf.g) && rdf.r.length > 0) {
    const r = rdf.r.map((value) => value * 1000);
    small('Radial distribution g(r)', 'Radial distribution function of cube centres',
      (holder, width) => new uPlot(smallOptions(width, 'r (mm)', 'g(r)', {
        stroke: '#0f766e', width: 1.5, points: { show: false },
      }, { x: { time: false }, y: { range: (u, min, max) => [0, Math.max(1.5, max * 1.1)] } }), [r, rdf.g], holder));
  }

  if (summary.order) container.append(orderParameters(summary.order));

  return () => {
    for (const observer of observers) observer.disconnect();
    for (const plot of plots) plot.destroy();
  };
}

/** `xAxis` adds to the x axis, e.g. whole-number tick steps for counts. */
function smallOptions(width, xLabel, yLabel, series, scales, xAxis = {}) {
  return {
    width,
    height: kSmallHeight_px,
    legend: { show: false },
    cursor: { show: false },
    scales,
    axes: [
      { label: xLabel, labelSize: 16, size: 30, stroke: '#475569', grid: { stroke: '#eef2f7' }, font: '11px system-ui', ...xAxis },
      { label: yLabel, labelSize: 16, size: 40, stroke: '#475569', grid: { stroke: '#eef2f7' }, font: '11px system-ui' },
    ],
    series: [{}, series],
  };
}

function headlineNumbers(summary) {
  const loose = summary.loose_density && summary.loose_density.solid;
  const final = summary.final_density && summary.final_density.solid;
  const rows = [
    ['Loose density', formatDensity(loose)],
    ['Final density', formatDensity(final)],
    ['Density gain', Number.isFinite(summary.density_gain) ? `${summary.density_gain >= 0 ? '+' : ''}${summary.density_gain.toFixed(4)}` : '–'],
    ['CN (region)', formatNumber(summary.coordination && summary.coordination.mean_in_region)],
    ['CN (all cubes)', formatNumber(summary.coordination && summary.coordination.mean)],
    ['Wall time', formatDuration(summary.wall_time_s)],
  ];
  return element('dl', { className: 'stat-grid summary-numbers' },
    rows.map(([term, value]) => element('div', {}, element('dt', {}, term), element('dd', {}, value))));
}

function orderParameters(order) {
  const rows = [
    ['P4 (sampling region)', order.p4],
    ['P4 (all cubes)', order.p4_all],
    ['S2 (sampling region)', order.s2],
    ['S2 (all cubes)', order.s2_all],
  ].filter(([, value]) => Number.isFinite(value));
  return element('figure', { className: 'small-chart order-chart' },
    element('figcaption', {}, 'Orientational order'),
    element('ul', { className: 'bar-list' }, rows.map(([label, value]) => element('li', {},
      element('span', { className: 'bar-label' }, label),
      element('span', { className: 'bar-track', role: 'meter', 'aria-valuemin': 0, 'aria-valuemax': 1,
        'aria-valuenow': value.toFixed(3), 'aria-label': label },
      element('span', { className: 'bar-fill', style: `width:${Math.max(0, Math.min(1, value)) * 100}%` })),
      element('span', { className: 'bar-value' }, value.toFixed(3))))),
    element('p', { className: 'hint' }, '0: random orientations, 1: all cubes aligned.'));
}
