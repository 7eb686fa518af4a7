// The view's axes and scale bar, drawn over both views (bottom right): a triad of the world axes x
// (red), y (green), z (blue) as the camera sees them, and a bar of a round length (1, 2 or 5 times
// a power of ten, metres) at the view's scale (the 3D view: at the distance of the orbit centre).
// Both set data attributes for people and browser tests: the triad's <svg class="sg-axes"> holds
// one <line data-axis="x|y|z"> each, the bar's element has data-length-m and data-px.

const SVG = 'http://www.w3.org/2000/svg';
const AXES = [
  { name: 'x', colour: '#dc2626' },
  { name: 'y', colour: '#16a34a' },
  { name: 'z', colour: '#2563eb' },
];
const TRIAD = 64; // px, the triad's box
const ARM = 24; // px, an axis seen side on

/** The round length (m) whose bar is nearest `targetPx` px at `pxPerMetre`, and its label. */
export function scaleBarLength(pxPerMetre, targetPx = 100) {
  if (!(pxPerMetre > 0) || !Number.isFinite(pxPerMetre)) return { metres: 0, label: '' };
  const raw = targetPx / pxPerMetre;
  const power = 10 ** Math.floor(Math.log10(raw));
  let best = power;
  for (const m of [1, 2, 5, 10]) {
    if (Math.abs(Math.log(m * power / raw)) < Math.abs(Math.log(best / raw))) best = m * power;
  }
  const metres = Number(best.toPrecision(1));
  const label = metres >= 0.1 ? `${metres} m` : `${Number((metres * 1000).toPrecision(1))} mm`;
  return { metres, label };
}

/**
 * Adds the triad and the scale bar to `container`. update(axes, pxPerMetre) redraws them: axes
 * gives per world axis x, y, z its screen direction [right, down] scaled by how much of it faces
 * the screen (length <= 1), and whether it points towards the viewer.
 */
export function createOverlay(container) {
  const box = document.createElement('div');
  box.className = 'sg-overlay';
  const triad = document.createElementNS(SVG, 'svg');
  triad.setAttribute('class', 'sg-axes');
  triad.setAttribute('width', String(TRIAD));
  triad.setAttribute('height', String(TRIAD));
  triad.setAttribute('viewBox', `0 0 ${TRIAD} ${TRIAD}`);
  const title = document.createElementNS(SVG, 'title');
  title.textContent = 'world axes: x red, y green, z blue';
  triad.appendChild(title);
  const parts = AXES.map((a) => {
    const line = document.createElementNS(SVG, 'line');
    line.setAttribute('data-axis', a.name);
    line.setAttribute('stroke', a.colour);
    line.setAttribute('stroke-width', '2.5');
    line.setAttribute('stroke-linecap', 'round');
    const text = document.createElementNS(SVG, 'text');
    text.setAttribute('fill', a.colour);
    text.setAttribute('font-size', '12');
    text.setAttribute('font-weight', 'bold');
    text.setAttribute('text-anchor', 'middle');
    text.setAttribute('dominant-baseline', 'central');
    text.textContent = a.name;
    triad.append(line, text);
    return { line, text };
  });
  const bar = document.createElement('div');
  bar.className = 'sg-scalebar';
  const rule = document.createElement('div');
  rule.className = 'sg-scalebar-rule';
  const label = document.createElement('span');
  label.className = 'sg-scalebar-label';
  bar.append(rule, label);
  box.append(triad, bar);
  container.appendChild(box);

  return {
    update(axes, pxPerMetre) {
      const c = TRIAD / 2;
      // Axes pointing away from the viewer first, so the nearer ones are drawn over them.
      const order = [0, 1, 2].sort((i, j) => (axes[i].towards ? 1 : 0) - (axes[j].towards ? 1 : 0));
      for (const i of order) {
        const [dx, dy] = axes[i].screen;
        const { line, text } = parts[i];
        const x = c + ARM * dx;
        const y = c + ARM * dy;
        line.setAttribute('x1', String(c));
        line.setAttribute('y1', String(c));
        line.setAttribute('x2', x.toFixed(1));
        line.setAttribute('y2', y.toFixed(1));
        const length = Math.hypot(dx, dy);
        // The label past the tip; an axis facing the viewer (a point) gets its label beside it.
        const far = length > 0.2 ? (ARM + 9) / ARM : 0;
        text.setAttribute('x', (length > 0.2 ? c + (x - c) * far : c + 9).toFixed(1));
        text.setAttribute('y', (length > 0.2 ? c + (y - c) * far : c - 9).toFixed(1));
        triad.appendChild(line);
        triad.appendChild(text);
      }
      const { metres, label: text } = scaleBarLength(pxPerMetre);
      const px = metres * pxPerMetre;
      rule.style.width = `${px.toFixed(1)}px`;
      label.textContent = text;
      bar.dataset.lengthM = String(metres);
      bar.dataset.px = px.toFixed(1);
      bar.title = `${text} at the view's centre`;
    },
  };
}
