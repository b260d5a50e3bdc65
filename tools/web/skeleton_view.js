// Draws a skeleton (joint positions and each joint's parent) on a canvas: an orthographic
// camera turned about the vertical (drag to turn), a little above the ground, following
// the root, with a floor grid at height 0. Left limbs blue, right limbs red, the trunk grey
// (an "l..." joint whose "r..." twin exists, as in Acclaim skeletons, or "Left..."/"Right...").
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.SkeletonView = (function () {
  'use strict';
  const LEFT = 'rgb(0, 90, 255)', RIGHT = 'rgb(235, 40, 0)', TRUNK = 'rgb(70, 70, 70)';

  // BVH End Sites are named "<joint>/End Site" and take their joint's side.
  function colours(names) {
    const base = names.map((n) => n.split('/')[0]);
    const known = new Set(base);
    return base.map((n) => {
      if (/^left/i.test(n) || (n[0] === 'l' && known.has('r' + n.slice(1)))) return LEFT;
      if (/^right/i.test(n) || (n[0] === 'r' && known.has('l' + n.slice(1)))) return RIGHT;
      return TRUNK;
    });
  }

  // names: per joint (for the colours); parents: per joint, -1 for the root.
  function SkeletonView(canvas, names, parents) {
    this.canvas = canvas;
    this.parents = parents;
    this.colours = colours(names);
    this.azimuth = -0.6;  // radians about the vertical
    this.elevation = 0.25;
    this.height = null;   // figure height in skeleton units, fixed by fit()
    this.last = null;
    let dragging = null;
    canvas.addEventListener('mousedown', (e) => { dragging = e.clientX; });
    window.addEventListener('mouseup', () => { dragging = null; });
    window.addEventListener('mousemove', (e) => {
      if (dragging === null) return;
      this.azimuth += (e.clientX - dragging) * 0.01;
      dragging = e.clientX;
      if (this.last) this.draw(this.last);
    });
  }

  // Fixes the scale from frames of joints, so a motion does not zoom while it plays.
  SkeletonView.prototype.fit = function (frames) {
    let lo = Infinity, hi = -Infinity;
    for (const joints of frames) for (const p of joints) { lo = Math.min(lo, p[1]); hi = Math.max(hi, p[1]); }
    this.height = Math.max(hi, 1e-9) - Math.min(lo, 0);
  };

  SkeletonView.prototype.project = function (p, centre) {
    const ca = Math.cos(this.azimuth), sa = Math.sin(this.azimuth);
    const ce = Math.cos(this.elevation), se = Math.sin(this.elevation);
    const x = p[0] - centre[0], y = p[1], z = p[2] - centre[2];
    const u = ca * x + sa * z, depth = -sa * x + ca * z;
    const v = ce * y - se * depth;
    const w = this.canvas.width, h = this.canvas.height;
    const s = 0.75 * h / (this.height || 1);
    return [w / 2 + s * u, 0.88 * h - s * v];
  };

  SkeletonView.prototype.draw = function (joints, label) {
    this.last = joints;
    if (!this.height) this.fit([joints]);
    const ctx = this.canvas.getContext('2d');
    const w = this.canvas.width, h = this.canvas.height;
    ctx.fillStyle = '#fbfbf8';
    ctx.fillRect(0, 0, w, h);
    const centre = joints[0];
    // Floor grid around the root, on whole multiples of a tenth of the figure height.
    const step = this.height / 3, n = 6;
    const gx = Math.round(centre[0] / step) * step, gz = Math.round(centre[2] / step) * step;
    ctx.strokeStyle = '#dddcd4';
    ctx.lineWidth = 1;
    for (let i = -n; i <= n; ++i) {
      for (const [a, b] of [[[gx + i * step, 0, gz - n * step], [gx + i * step, 0, gz + n * step]],
                            [[gx - n * step, 0, gz + i * step], [gx + n * step, 0, gz + i * step]]]) {
        const pa = this.project(a, centre), pb = this.project(b, centre);
        ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
      }
    }
    const pts = joints.map((p) => this.project(p, centre));
    ctx.lineCap = 'round';
    ctx.lineWidth = Math.max(3, h / 90);
    for (let j = 0; j < pts.length; ++j) {
      const parent = this.parents[j];
      if (parent < 0) continue;
      ctx.strokeStyle = this.colours[j];
      ctx.beginPath();
      ctx.moveTo(pts[parent][0], pts[parent][1]);
      ctx.lineTo(pts[j][0], pts[j][1]);
      ctx.stroke();
    }
    ctx.fillStyle = TRUNK;
    for (const p of pts) { ctx.beginPath(); ctx.arc(p[0], p[1], ctx.lineWidth * 0.7, 0, 2 * Math.PI); ctx.fill(); }
    if (label) {
      ctx.fillStyle = '#333';
      ctx.font = '13px sans-serif';
      ctx.fillText(label, 8, 18);
    }
  };

  // The frames of an exported animation (rows of x, y, z per joint) as joint lists.
  SkeletonView.framesOf = function (animation) {
    return animation.positions.map((row) => {
      const j = [];
      for (let k = 0; k < row.length; k += 3) j.push([row[k], row[k + 1], row[k + 2]]);
      return j;
    });
  };

  return SkeletonView;
})();
