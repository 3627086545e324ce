// The colours of the protocol's phases, shared by the chart's shading and its legend.

/** Phase name → [label, translucent fill for shading, solid colour for the legend swatch]. */
export const kPhases = {
  pour: { label: 'Pour', fill: 'rgba(59, 130, 246, 0.10)', solid: '#3b82f6' },
  vibrate: { label: 'Vibrate', fill: 'rgba(245, 158, 11, 0.14)', solid: '#f59e0b' },
  relax: { label: 'Relax', fill: 'rgba(16, 185, 129, 0.12)', solid: '#10b981' },
};
