// SPDX-License-Identifier: MIT
// The histogram colour maps (docs/DESIGNER.md: a perceptual map on log counts). viridis
// and inferno are the point lists of src/tf/presets.cpp (matplotlib's tables, CC0, kept
// where linear interpolation stays within 0.5/255 of all 256 entries): the page and the
// server's presets draw the same colours.

// [index of the 256-entry table, r, g, b]
const LISTED = {
  viridis: [
    [0, 0.2670, 0.0049, 0.3294],
    [7, 0.2760, 0.0442, 0.3702],
    [20, 0.2832, 0.1157, 0.4361],
    [32, 0.2788, 0.1755, 0.4834],
    [44, 0.2651, 0.2330, 0.5166],
    [58, 0.2412, 0.2965, 0.5397],
    [77, 0.2049, 0.3757, 0.5535],
    [108, 0.1548, 0.4933, 0.5578],
    [130, 0.1254, 0.5743, 0.5491],
    [141, 0.1195, 0.6148, 0.5377],
    [149, 0.1263, 0.6441, 0.5253],
    [157, 0.1466, 0.6730, 0.5089],
    [165, 0.1807, 0.7014, 0.4882],
    [174, 0.2328, 0.7322, 0.4593],
    [185, 0.3119, 0.7678, 0.4156],
    [198, 0.4219, 0.8058, 0.3519],
    [213, 0.5655, 0.8424, 0.2629],
    [233, 0.7729, 0.8779, 0.1311],
    [239, 0.8353, 0.8860, 0.1026],
    [243, 0.8762, 0.8911, 0.0952],
    [247, 0.9162, 0.8961, 0.1007],
    [252, 0.9649, 0.9023, 0.1239],
    [255, 0.9932, 0.9062, 0.1439],
  ],
  inferno: [
    [0, 0.0015, 0.0005, 0.0139],
    [3, 0.0045, 0.0034, 0.0309],
    [11, 0.0224, 0.0172, 0.0973],
    [19, 0.0564, 0.0346, 0.1684],
    [28, 0.1046, 0.0470, 0.2534],
    [36, 0.1558, 0.0446, 0.3253],
    [42, 0.1973, 0.0384, 0.3675],
    [48, 0.2383, 0.0366, 0.3964],
    [56, 0.2908, 0.0456, 0.4186],
    [67, 0.3603, 0.0692, 0.4315],
    [81, 0.4474, 0.1016, 0.4311],
    [96, 0.5409, 0.1347, 0.4151],
    [111, 0.6340, 0.1690, 0.3837],
    [127, 0.7299, 0.2128, 0.3339],
    [142, 0.8122, 0.2668, 0.2747],
    [156, 0.8780, 0.3321, 0.2123],
    [170, 0.9296, 0.4115, 0.1454],
    [183, 0.9634, 0.4955, 0.0791],
    [192, 0.9784, 0.5579, 0.0349],
    [196, 0.9829, 0.5866, 0.0247],
    [200, 0.9860, 0.6158, 0.0256],
    [204, 0.9876, 0.6453, 0.0399],
    [210, 0.9875, 0.6904, 0.0800],
    [219, 0.9812, 0.7591, 0.1569],
    [227, 0.9698, 0.8208, 0.2387],
    [234, 0.9568, 0.8741, 0.3240],
    [240, 0.9476, 0.9174, 0.4107],
    [245, 0.9479, 0.9493, 0.4914],
    [250, 0.9618, 0.9759, 0.5719],
    [255, 0.9884, 0.9984, 0.6449],
  ],  grey: [
    [0, 0, 0, 0],
    [255, 1, 1, 1],
  ],
};

function expand(points) {
  const lut = new Uint8ClampedArray(256 * 3);
  let k = 0;
  for (let i = 0; i < 256; ++i) {
    while (k + 1 < points.length - 1 && points[k + 1][0] < i) ++k;
    const [i0, r0, g0, b0] = points[k];
    const [i1, r1, g1, b1] = points[Math.min(k + 1, points.length - 1)];
    const t = i1 > i0 ? Math.min(1, Math.max(0, (i - i0) / (i1 - i0))) : 0;
    lut[3 * i] = Math.round(255 * (r0 + t * (r1 - r0)));
    lut[3 * i + 1] = Math.round(255 * (g0 + t * (g1 - g0)));
    lut[3 * i + 2] = Math.round(255 * (b0 + t * (b1 - b0)));
  }
  return lut;
}

export const COLORMAPS = Object.fromEntries(Object.entries(LISTED).map(([k, v]) => [k, expand(v)]));

// The colour of t in [0, 1] as a CSS string.
export function cssOf(lut, t) {
  const i = 3 * Math.max(0, Math.min(255, Math.floor(t * 255.999)));
  return `rgb(${lut[i]}, ${lut[i + 1]}, ${lut[i + 2]})`;
}

export function hexOf(r, g, b) {
  const h = (c) => Math.round(Math.max(0, Math.min(1, c)) * 255).toString(16).padStart(2, '0');
  return `#${h(r)}${h(g)}${h(b)}`;
}

// '#rrggbb' → [r, g, b] in [0, 1], rounded to 4 decimals so documents stay readable.
export function rgbOf(hex) {
  const n = parseInt(hex.slice(1), 16);
  const c = (v) => Math.round((v / 255) * 10000) / 10000;
  return [c((n >> 16) & 255), c((n >> 8) & 255), c(n & 255)];
}
