// The inverse of the 59-dim pose vector (lib/mocap/pose59.h: pose59_to_channels): rows of
// 59 values -> rows of the 62 CMU-35 channels in degrees. Root translation is integrated
// from the per-frame deltas, the heading RY from its integrated sin/cos (unwrapped to the
// branch nearest the previous frame), RX and RZ by atan2, bone angles from their asin
// values; the six dropped channels stay 0. `layout` is what `tclvm explore` exported
// (angle_channels, channels); the root's channels are TX TY TZ RX RY RZ = 0..5 in that
// layout (tclvm explore checks the skeleton has it). A model of heading-frame rows
// (layout.frame 'heading') has them turned back first, fromHeadingFrame.
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.pose59 = (function () {
  'use strict';
  const DEG = Math.PI / 180;
  const TX = 0, TY = 1, TZ = 2, RX = 3, RY = 4, RZ = 5;

  // start: {tx, tz, ry_degrees} of the frame before the first row (default all 0).
  function toChannels(poses, layout, start) {
    const s = start || { tx: 0, tz: 0, ry_degrees: 0 };
    let tx = s.tx, tz = s.tz, ry = s.ry_degrees;
    let sinRy = Math.sin(ry * DEG), cosRy = Math.cos(ry * DEG);
    const angles = layout.angle_channels;
    const out = [];
    for (const p of poses) {
      if (p.length !== 59) throw new Error('pose vector has ' + p.length + ' values, expected 59');
      const c = new Array(layout.channels).fill(0);
      for (let j = 0; j < angles.length; ++j) c[angles[j]] = p[j] / DEG;
      tx -= p[50];
      tz -= p[51];
      c[TX] = tx;
      c[TZ] = tz;
      c[TY] = p[52];
      c[RX] = Math.atan2(p[53], p[56]) / DEG;
      c[RZ] = Math.atan2(p[54], p[57]) / DEG;
      sinRy -= p[55];
      cosRy -= p[58];
      const wrapped = Math.atan2(sinRy, cosRy) / DEG;
      ry = wrapped + 360 * roundHalfAway((ry - wrapped) / 360);
      c[RY] = ry;
      out.push(c);
    }
    return out;
  }

  // The heading frame undone (lib/mocap/pose59_heading.cpp: pose59_from_heading_frame):
  // rows whose columns 50-51 are the root's step in the frame of the heading before it and
  // 55, 58 the turn (sin, 1 - cos) -> the protocol's rows, from startRyDegrees.
  function fromHeadingFrame(rows, startRyDegrees) {
    let ry = startRyDegrees * DEG;
    return rows.map((h) => {
      if (h.length !== 59) throw new Error('pose vector has ' + h.length + ' values, expected 59');
      const p = h.slice();
      const side = h[50], ahead = h[51];
      p[50] = -(side * Math.cos(ry) + ahead * Math.sin(ry));
      p[51] = -(-side * Math.sin(ry) + ahead * Math.cos(ry));
      const next = ry + Math.atan2(h[55], 1 - h[58]);
      p[55] = Math.sin(ry) - Math.sin(next);
      p[58] = Math.cos(ry) - Math.cos(next);
      ry = next;
      return p;
    });
  }

  // std::round (halves away from zero), which Math.round is not for negative halves.
  function roundHalfAway(v) {
    return v < 0 ? -Math.round(-v) : Math.round(v);
  }

  return { toChannels, fromHeadingFrame };
})();
