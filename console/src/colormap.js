// The probability map's colours: viridis (perceptually uniform, readable in grey and by most
// colour-blind readers), from the polynomial fit of Matt Zucker (CC0), as a 256-entry table.

const C = [
  [0.2777273272234177, 0.005407344544966578, 0.3340998053353061],
  [0.1050930431085774, 1.404613529898575, 1.384590162594685],
  [-0.3308618287255563, 0.214847559468213, 0.09509516302823659],
  [-4.634230498983486, -5.799100973351585, -19.33244095627987],
  [6.228269936347081, 14.17993336680509, 56.69055260068105],
  [4.776384997670288, -13.74514537774601, -65.35303263337234],
  [-5.435455855934631, 4.645852612178535, 26.3124352495832],
];

function viridis(t) {
  const rgb = [0, 1, 2].map((c) => {
    let v = C[6][c];
    for (let k = 5; k >= 0; k -= 1) v = C[k][c] + t * v;
    return Math.round(255 * Math.min(1, Math.max(0, v)));
  });
  return rgb;
}

/** 256 RGB triples, index 0 the least probable. */
export const VIRIDIS = Array.from({ length: 256 }, (_, i) => viridis(i / 255));

/** A CSS linear-gradient of the colour map, for the legend. */
export function viridisGradient() {
  const stops = [];
  for (let i = 0; i <= 8; i += 1) {
    const [r, g, b] = VIRIDIS[Math.round((i / 8) * 255)];
    stops.push(`rgb(${r} ${g} ${b}) ${(i / 8) * 100}%`);
  }
  return `linear-gradient(to right, ${stops.join(', ')})`;
}
