// The live density-against-time chart of one job: uPlot, one point per progress record, the protocol's
// phases shaded behind the curve.

import uPlot from '/vendor/uPlot.esm.js';
import { element } from './dom.js';
import { kPhases } from './phase_colors.js';

const kHeight_px = 260;
const kLooseColor = '#64748b';

export class DensityChart {
  /** Draws into `container` (emptied first); `label` names the chart for screen readers. */
  constructor(container, label) {
    this.container = container;
    this.times = [];
    this.densities = [];
    this.spans = [];  // [{ phase, start, end }] in simulated seconds, in order
    this.redrawPending = false;
    this.looseDensity = null;
    this.zoomed = false;  // the user has zoomed in: new points must not reset the time axis

    const plotHolder = element('div', { className: 'chart-plot', role: 'img', 'aria-label': label });
    this.legend = element('ul', { className: 'phase-legend', 'aria-label': 'Phases' });
    const hint = element('p', { className: 'hint' }, 'Drag across the chart to zoom in on a stretch of time; double-click to see it all.');
    container.replaceChildren(plotHolder, this.legend, hint);
    container.dataset.points = '0';

    this.plot = new uPlot(this.options(plotHolder.clientWidth || 600), [this.times, this.densities], plotHolder);
    this.resizeObserver = new ResizeObserver(() => {
      const width = plotHolder.clientWidth;
      if (width > 0 && width !== this.plot.width) this.plot.setSize({ width, height: this.height() });
    });
    this.resizeObserver.observe(plotHolder);
  }

  height() {
    return window.innerWidth < 600 ? 200 : kHeight_px;
  }

  options(width) {
    return {
      width,
      height: this.height(),
      legend: { show: false },
      // Dragging across the plot zooms in on that stretch of time (y follows); a double click shows all.
      cursor: { y: false, drag: { x: true, y: false, setScale: true }, points: { size: 6 } },
      scales: { x: { time: false }, y: { range: (u, min, max) => paddedRange(min, max) } },
      axes: [
        { label: 'simulated time (s)', labelSize: 20, size: 36, stroke: '#475569', grid: { stroke: '#e2e8f0' } },
        { label: 'packing density', labelSize: 20, size: 60, stroke: '#475569', grid: { stroke: '#e2e8f0' },
          incrs: [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2],
          // As many decimals as the tick step has, so neighbouring labels never round to the same text.
          values: (u, ticks, axis, space, step) => ticks.map((v) => v.toFixed(Math.max(1, -Math.floor(Math.log10(step))))) },
      ],
      series: [
        {},
        { label: 'density', stroke: '#1d4ed8', width: 2, spanGaps: false, points: { show: false } },
      ],
      hooks: {
        drawClear: [(u) => this.shadePhases(u)],
        draw: [(u) => this.drawLooseDensity(u)],
        setSelect: [(u) => { if (u.select.width > 0) this.zoomed = true; }],
        ready: [(u) => u.over.addEventListener('dblclick', () => { this.zoomed = false; })],
      },
    };
  }

  /** Adds one progress record; the redraw waits for the next frame so a burst of records draws once. */
  add(record) {
    if (!Number.isFinite(record.time)) return;
    this.times.push(record.time);
    this.densities.push(Number.isFinite(record.density) ? record.density : null);
    const phase = record.phase;
    const last = this.spans[this.spans.length - 1];
    if (last && last.phase === phase) last.end = record.time;
    else {
      if (last) last.end = record.time;
      if (kPhases[phase]) this.spans.push({ phase, start: record.time, end: record.time });
    }
    if (!this.redrawPending) {
      this.redrawPending = true;
      requestAnimationFrame(() => this.redraw());
    }
  }

  /** The density at the end of the pour, drawn as a dashed line to rise from; null hides it. */
  setLooseDensity(value) {
    const next = Number.isFinite(value) ? value : null;
    if (next === this.looseDensity) return;
    this.looseDensity = next;
    this.plot.redraw(false);
    this.updateLegend();
  }

  drawLooseDensity(u) {
    if (this.looseDensity === null) return;
    const y = u.valToPos(this.looseDensity, 'y', true);
    if (!(y >= u.bbox.top && y <= u.bbox.top + u.bbox.height)) return;
    const { ctx } = u;
    ctx.save();
    ctx.strokeStyle = kLooseColor;
    ctx.lineWidth = 1.5 * devicePixelRatio;
    ctx.setLineDash([6 * devicePixelRatio, 4 * devicePixelRatio]);
    ctx.beginPath();
    ctx.moveTo(u.bbox.left, y);
    ctx.lineTo(u.bbox.left + u.bbox.width, y);
    ctx.stroke();
    ctx.restore();
  }

  redraw() {
    this.redrawPending = false;
    this.plot.setData([this.times, this.densities], !this.zoomed);  // new points keep a zoom in place
    this.container.dataset.points = String(this.times.length);
    this.updateLegend();
  }

  updateLegend() {
    const seen = [...new Set(this.spans.map((span) => span.phase))];
    const entries = seen.length + (this.looseDensity === null ? 0 : 1);
    if (this.legend.childElementCount === entries) return;
    const items = seen.map((phase) => element('li', {},
      element('span', { className: 'swatch', style: `background:${kPhases[phase].solid}` }), kPhases[phase].label));
    if (this.looseDensity !== null) items.push(element('li', {}, element('span', { className: 'dash' }), 'Loose density'));
    this.legend.replaceChildren(...items);
  }

  shadePhases(u) {
    const { ctx, bbox } = u;
    ctx.save();
    for (const span of this.spans) {
      const left = Math.max(bbox.left, u.valToPos(span.start, 'x', true));
      const right = Math.min(bbox.left + bbox.width, u.valToPos(span.end, 'x', true));
      if (!(right > left)) continue;
      ctx.fillStyle = kPhases[span.phase].fill;
      ctx.fillRect(left, bbox.top, right - left, bbox.height);
    }
    ctx.restore();
  }

  destroy() {
    this.resizeObserver.disconnect();
    this.plot.destroy();
  }
}

/** A y range around the data with a little room, never flatter than 0.01 so noise does not look like a cliff. */
function paddedRange(min, max) {
  if (!Number.isFinite(min) || !Number.isFinite(max)) return [0, 1];
  const span = Math.max(max - min, 0.01);
  const middle = (min + max) / 2;
  return [middle - span * 0.6, middle + span * 0.6];
}
