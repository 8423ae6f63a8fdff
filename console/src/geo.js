// The search's local frame on the Earth, for labels only. castaway projects positions with the
// azimuthal equidistant projection on WGS84 about `geography.origin`; here the same projection
// is taken on the sphere, scaled to the ellipsoid's meridian and prime-vertical radii at the
// origin, which is within a metre or so of castaway's over a search area (tens of km). The page
// never sends these back: inputs are sent in metres.

const A = 6378137; // WGS84 semi-major axis [m]
const F = 1 / 298.257223563;
const E2 = F * (2 - F);
const DEG = Math.PI / 180;

export function makeFrame(origin) {
  if (!origin) return null;
  const phi0 = origin.latitude * DEG;
  const lam0 = origin.longitude * DEG;
  const s = Math.sin(phi0);
  const w = Math.sqrt(1 - E2 * s * s);
  const N = A / w; // prime vertical radius: the scale along the parallel
  const M = (A * (1 - E2)) / (w * w * w); // meridian radius: the scale along the meridian
  const R = Math.sqrt(M * N);
  const sin0 = Math.sin(phi0);
  const cos0 = Math.cos(phi0);

  return {
    /** Local x east, y north [m] to {latitude, longitude} [deg]. */
    toLatLon(x, y) {
      const xs = (x * R) / N;
      const ys = (y * R) / M;
      const rho = Math.hypot(xs, ys);
      if (rho < 1e-9) return { latitude: origin.latitude, longitude: origin.longitude };
      const c = rho / R;
      const lat = Math.asin(Math.cos(c) * sin0 + (ys * Math.sin(c) * cos0) / rho);
      const lon = lam0 + Math.atan2(xs * Math.sin(c), rho * cos0 * Math.cos(c) - ys * sin0 * Math.sin(c));
      return { latitude: lat / DEG, longitude: ((lon / DEG + 540) % 360) - 180 };
    },
    /** {latitude, longitude} [deg] to local [x, y] [m]. */
    toXY(latitude, longitude) {
      const phi = latitude * DEG;
      const dl = longitude * DEG - lam0;
      const cosc = sin0 * Math.sin(phi) + cos0 * Math.cos(phi) * Math.cos(dl);
      const c = Math.acos(Math.min(1, Math.max(-1, cosc)));
      const k = c < 1e-12 ? 1 : c / Math.sin(c);
      const xs = R * k * Math.cos(phi) * Math.sin(dl);
      const ys = R * k * (cos0 * Math.sin(phi) - sin0 * Math.cos(phi) * Math.cos(dl));
      return [(xs * N) / R, (ys * M) / R];
    },
  };
}

/** 61.0452 -> "61.0452°N" (and longitudes E/W). */
export function formatLatLon({ latitude, longitude }) {
  const la = `${Math.abs(latitude).toFixed(4)}°${latitude >= 0 ? 'N' : 'S'}`;
  const lo = `${Math.abs(longitude).toFixed(4)}°${longitude >= 0 ? 'E' : 'W'}`;
  return `${la} ${lo}`;
}
