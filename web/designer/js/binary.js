// SPDX-License-Identifier: MIT
// The binary answers of docs/SERVER.md (histograms and frames, HTTP and WebSocket alike):
//   uint32 n (little-endian) | n bytes of header JSON | padding to 8 bytes | payload
// The payload is float64 counts (x fastest) for a histogram, the image bytes for a frame.

export function parseBinary(buffer) {
  if (buffer.byteLength < 4) throw new Error('binary message shorter than its length word');
  const n = new DataView(buffer).getUint32(0, true);
  if (4 + n > buffer.byteLength) throw new Error(`binary header of ${n} bytes runs past the message`);
  const text = new TextDecoder().decode(new Uint8Array(buffer, 4, n));
  const header = JSON.parse(text);
  const start = Math.ceil((4 + n) / 8) * 8;
  return { header, start, buffer };
}

export function histogramOf(parsed) {
  const { header, start, buffer } = parsed;
  const total = header.axes.reduce((p, a) => p * a.bins, 1);
  if (start + total * 8 > buffer.byteLength) {
    throw new Error(`histogram of ${total} bins needs ${total * 8} bytes, got ${buffer.byteLength - start}`);
  }
  // The counts start on an 8-byte boundary of the message, so a typed view needs no copy.
  const counts = new Float64Array(buffer, start, total);
  return { ...header, counts };
}

export function frameOf(parsed) {
  const { header, start, buffer } = parsed;
  const type = header.format === 'jpeg' ? 'image/jpeg' : 'image/png';
  return { ...header, blob: new Blob([new Uint8Array(buffer, start)], { type }) };
}
