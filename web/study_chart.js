// A study's density against its first varied field: the mean final and loose density of each point with the
// seed scatter (± one standard deviation) as error bars, one pair of curves per value of a second field. It
// is drawn from the study's summary, so it gains its points as members finish.

import uPlot from '/vendor/uPlot.esm.js';
import { element } from './dom.js';

const kHeight_px = 260;
const kColors = ['#1d4ed8', '#b91c1c', '#15803d', '#7e22ce', '#c2410c', '#0e7490'];

export class StudyChart {
  constructor(container) {
    this.container = container;
    this.plot = null;
    this.key = '';
    this.holder = element('div', { className: 'chart-plot', role: 'img' });
    this.caption = element('p', { className: 'hint' });
    container.replaceChildren(this.holder, this.caption);
    this.resizeObserver = new ResizeObserver(() => {
      const width = this.holder.clientWidth;
      if (this.plot && width > 0 && width !== this.plot.width) this.plot.setSize({ width, height: kHeight_px });
    });
    this.resizeObserver.observe(this.holder);
  }

  /** Redraws from the study object (its axes and summary) when its points have changed. */
  update(study) {
    const axes = Array.isArray(study.axes) ? study.axes : [];
    const points = study.summary && Array.isArray(study.summary.points) ? study.summary.points : [];
    if (axes.length === 0) return;
    const xField = axes[0].field;
    const xs = [...new Set(axes[0].values.map(Number))].sort((a, b) => a - b);
    const groups = axes.length > 1 ? axes[1].values : [null];
    const series = [];
    for (const [g, group] of groups.entries()) {
      for (const quantity of ['final_density', 'loose_density']) {
        const mean = xs.map(() => null);
        const sd = xs.map(() => null);
        for (const point of points) {
          if (group !== null && JSON.stringify(point.values[axes[1].field]) !== JSON.stringify(group)) continue;
          const q = point.quantities && point.quantities[quantity];
          const i = xs.indexOf(Number(point.values[xField]));
          if (i < 0 || !q || !Number.isFinite(q.mean)) continue;
          mean[i] = q.mean;
          sd[i] = Number.isFinite(q.sd) ? q.sd : 0;
        }
        const name = `${quantity === 'final_density' ? 'final' : 'loose'}${group !== null ? `, ${axes[1].field} = ${group}` : ''}`;
        series.push({ name, mean, sd, color: kColors[g % kColors.length], dashed: quantity === 'loose_density' });
      }
    }
    const drawn = series.reduce((n, s) => n + s.mean.filter((v) => v !== null).length, 0);
    const key = JSON.stringify([xs, series.map((s) => [s.mean, s.sd])]);
    this.container.dataset.points = String(drawn);
    if (key === this.key) return;
    this.key = key;
    this.holder.setAttribute('aria-label', `Packing density against ${xField}, mean over seeds with ± 1 sd error bars: ${
      series.map((s) => `${s.name}: ${s.mean.map((m, i) => (m === null ? '' : `${xs[i]} → ${m.toFixed(4)}`)).filter(Boolean).join('; ')}`).join('. ')}`);
    this.caption.textContent = drawn === 0
      ? 'The points appear here as members finish.'
      : 'Solid: final density; dashed: loose density (after the pour). Error bars: ± 1 standard deviation over the seeds.';
    if (this.plot) this.plot.destroy();
    this.plot = new uPlot(options(this.holder.clientWidth || 600, xField, series), [xs, ...series.map((s) => s.mean)], this.holder);
  }

  destroy() {
    this.resizeObserver.disconnect();
    if (this.plot) this.plot.destroy();
  }
}

function options(width, xField, series) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const s of series)
    s.mean.forEach((m, i) => {
      if (m === null) return;
      lo = Math.min(lo, m - s.sd[i]);
      hi = Math.max(hi, m + s.sd[i]);
    });
  if (!Number.isFinite(lo)) [lo, hi] = [0.5, 0.7];
  const pad = Math.max(0.005, (hi - lo) * 0.1);
  return {
    width,
    height: kHeight_px,
    legend: { show: true, live: false },
    cursor: { drag: { x: false, y: false } },
    scales: { x: { time: false }, y: { range: () => [lo - pad, hi + pad] } },
    axes: [
      { label: xField, labelSize: 20, size: 36, stroke: '#475569', grid: { stroke: '#e2e8f0' } },
      { label: 'packing density', labelSize: 20, size: 60, stroke: '#475569', grid: { stroke: '#e2e8f0' } },
    ],
    series: [{ label: xField }, ...series.map((s) => ({
      label: s.name, stroke: s.color, width: 2, dash: s.dashed ? [6, 4] : undefined, spanGaps: true,
      points: { show: true, size: 7, fill: s.color },
    }))],
    hooks: { draw: [(u) => drawErrorBars(u, series)] },
  };
}

/** A vertical bar of ± sd, with caps, at each point of each series. */
function drawErrorBars(u, series) {
  const ctx = u.ctx;
  const cap = 4 * devicePixelRatio;
  ctx.save();
  ctx.lineWidth = 1.5 * devicePixelRatio;
  series.forEach((s, k) => {
    if (!u.series[k + 1].show) return;
    ctx.strokeStyle = s.color;
    s.mean.forEach((m, i) => {
      if (m === null || !(s.sd[i] > 0)) return;
      const x = u.valToPos(u.data[0][i], 'x', true);
      const top = u.valToPos(m + s.sd[i], 'y', true);
      const bottom = u.valToPos(m - s.sd[i], 'y', true);
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, bottom);
      ctx.moveTo(x - cap, top);
      ctx.lineTo(x + cap, top);
      ctx.moveTo(x - cap, bottom);
      ctx.lineTo(x + cap, bottom);
      ctx.stroke();
    });
  });
  ctx.restore();
}
