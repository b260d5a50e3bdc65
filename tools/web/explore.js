// The latent-space explorer page (`tclvm explore`): the training latent points over the
// log predictive variance (Fig. 3's colouring), the pose at the point under the mouse,
// paths drawn with the mouse or read from trajectory CSVs played as motions, and true
// motions played beside them. Everything is computed here from the page's inline data.
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.explore = (function () {
  'use strict';
  const PALETTE = ['#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2', '#bcbd22', '#7f7f7f'];
  const PATH_COLOURS = ['#000000', '#b8860b', '#008b8b', '#8b008b'];
  const FPS = 30;  // the frame rate of a drawn path, a CSV trajectory, a training sequence (tclvm simulate's default)

  function el(tag, attrs, parent) {
    const e = document.createElement(tag);
    for (const k in attrs || {}) e[k] = attrs[k];
    if (parent) parent.appendChild(e);
    return e;
  }

  // Grey level of the log variance: light where the model is confident, dark where not.
  function grey(t) {
    const g = Math.round(255 - 175 * Math.min(1, Math.max(0, t)));
    return [g, g, Math.min(255, g + 8)];
  }

  function Explorer(data, root) {
    this.data = data;
    this.model = new tclvm.modelPose.ModelPose(data);
    this.q = data.X[0].length;
    this.dims = [0, Math.min(1, this.q - 1)];
    // Coordinates of the dimensions not shown: the training points' median.
    this.rest = [];
    for (let d = 0; d < this.q; ++d) {
      const v = data.X.map((x) => x[d]).sort((a, b) => a - b);
      this.rest.push(v[Math.floor(v.length / 2)]);
    }
    this.colourBy = 'activity';
    this.activities = [...new Set(data.sequences.map((s) => s.activity))];
    this.drawn = null;  // the latent path drawn with the mouse
    this.hover = null;
    this.build(root);
    this.setAnimation(0);
    this.redraw(true);
  }

  Explorer.prototype.build = function (root) {
    const d = this.data;
    el('h1', { textContent: 'tclvm explore: ' + d.model }, root);
    el('p', {
      className: 'help',
      textContent: 'Move the mouse over the latent space to see the mean pose there; drag to draw a path, ' +
        'then play it. Background: log predictive variance of the mapping (light: confident). ' +
        'Drag a skeleton to turn it.'
    }, root);
    const row = el('div', { className: 'row' }, root);
    const left = el('div', { className: 'panel' }, row);
    this.canvas = el('canvas', { width: 520, height: 520, className: 'latent' }, left);
    this.status = el('div', { className: 'status' }, left);
    const controls = el('div', { className: 'controls' }, left);
    if (this.q > 2) {
      const sel = el('div', {}, controls);
      for (let a = 0; a < 2; ++a) {
        el('label', { textContent: a === 0 ? 'horizontal ' : ' vertical ' }, sel);
        const s = el('select', {}, sel);
        for (let k = 0; k < this.q; ++k) el('option', { value: k, textContent: 'x' + k, selected: k === this.dims[a] }, s);
        s.addEventListener('change', () => { this.dims[a] = Number(s.value); this.buildSliders(); this.redraw(true); });
      }
      this.sliderBox = el('div', { className: 'sliders' }, controls);
      this.buildSliders();
    }
    const cb = el('div', {}, controls);
    el('label', { textContent: 'colour points by ' }, cb);
    const by = el('select', {}, cb);
    for (const k of ['activity', 'sequence']) el('option', { value: k, textContent: k }, by);
    by.addEventListener('change', () => { this.colourBy = by.value; this.redraw(false); });
    this.legend = el('div', { className: 'legend' }, controls);

    const right = el('div', { className: 'panel' }, row);
    const views = el('div', { className: 'row' }, right);
    const size = d.motions.length ? 380 : 440;
    this.poseCanvas = el('canvas', { width: size, height: size }, views);
    const names = ['root'].concat(d.skeleton.bones.map((b) => b.name));
    this.poseView = new tclvm.SkeletonView(this.poseCanvas, names, this.model.parents);
    this.poseView.fit([this.model.at(d.X[0]).joints]);
    this.motionViews = d.motions.map((m) => {
      const v = new tclvm.SkeletonView(el('canvas', { width: size, height: size }, views), m.joints, m.parents);
      const frames = tclvm.SkeletonView.framesOf(m);
      v.fit(frames);
      return { motion: m, view: v, frames: frames };
    });
    const pick = el('div', {}, right);
    el('label', { textContent: 'play ' }, pick);
    this.animSelect = el('select', {}, pick);
    this.animSelect.addEventListener('change', () => this.setAnimation(Number(this.animSelect.value)));
    const clear = el('button', { textContent: 'clear drawn path' }, pick);
    clear.addEventListener('click', () => { this.drawn = null; this.fillAnimations(); this.setAnimation(0); });
    this.player = new tclvm.Player(right, (t) => this.showTime(t));
    this.fillAnimations();
    this.attachMouse();
  };


  Explorer.prototype.buildSliders = function () {
    const box = this.sliderBox;
    box.innerHTML = '';
    for (let k = 0; k < this.q; ++k) {
      if (k === this.dims[0] || k === this.dims[1]) continue;
      const v = this.data.X.map((x) => x[k]);
      const lo = Math.min(...v), hi = Math.max(...v);
      const line = el('div', {}, box);
      el('label', { textContent: 'x' + k + ' ' }, line);
      const s = el('input', { type: 'range', min: lo, max: hi, step: (hi - lo) / 200 || 1, value: this.rest[k] }, line);
      const val = el('span', { textContent: this.rest[k].toFixed(3) }, line);
      s.addEventListener('input', () => {
        this.rest[k] = Number(s.value);
        val.textContent = this.rest[k].toFixed(3);
        this.redraw(true);
      });
    }
  };

  // The animations on offer: the drawn path, each trajectory, each training sequence.
  // A path plays at `fps` from `start` (the root's {tx, tz, ry_degrees}; default the
  // origin) after `firstFrame` frames: a reconstruction starts where its motion's root
  // starts, one frame in (the 59-dim vector drops the first frame), at the motion's rate,
  // so that it plays in step with the true motion beside it.
  function animation(name, X, colour, extra) {
    return Object.assign({ name: name, X: X, colour: colour, fps: FPS, start: undefined, firstFrame: 0 }, extra || {});
  }

  Explorer.prototype.fillAnimations = function () {
    const d = this.data;
    this.animations = [];
    if (this.drawn) this.animations.push(animation('drawn path', this.drawn, PATH_COLOURS[0]));
    d.trajectories.forEach((t, i) => this.animations.push(animation(
      t.start ? t.name : 'trajectory ' + t.name, t.X, PATH_COLOURS[(i + 1) % 4],
      t.start ? { start: t.start, firstFrame: t.first_frame, fps: t.fps } : {})));
    d.sequences.forEach((s, i) => this.animations.push(animation(
      'training sequence ' + (i + 1) + ' (' + s.activity + ')', d.X.slice(s.start, s.start + s.length), null)));
    this.animSelect.innerHTML = '';
    this.animations.forEach((a, i) => el('option', { value: i, textContent: a.name }, this.animSelect));
  };

  Explorer.prototype.setAnimation = function (i) {
    this.anim = this.animations[i];
    this.animSelect.value = i;
    this.anim.frames = this.model.along(this.anim.X, this.anim.start);
    let duration = (this.anim.frames.length + this.anim.firstFrame) / this.anim.fps;
    for (const m of this.motionViews) duration = Math.max(duration, m.frames.length / m.motion.fps);
    this.player.setDuration(duration);
    this.player.seek(0);
  };

  Explorer.prototype.showTime = function (t) {
    if (!this.anim) return;
    const f = Math.max(0, Math.min(this.anim.frames.length - 1, Math.floor(t * this.anim.fps) - this.anim.firstFrame));
    this.frame = f;
    if (!this.hover) this.poseView.draw(this.anim.frames[f], this.anim.name + ', frame ' + (f + 1) + ' / ' + this.anim.frames.length);
    for (const m of this.motionViews) {
      const g = Math.min(m.frames.length - 1, Math.floor(t * m.motion.fps));
      m.view.draw(m.frames[g], m.motion.name + ', frame ' + (g + 1) + ' / ' + m.frames.length);
    }
    this.redraw(false);
  };

  // Latent-plot geometry: the bounds of every shown point, padded.
  Explorer.prototype.bounds = function () {
    const [a, b] = this.dims;
    const all = this.data.X.concat(...this.data.trajectories.map((t) => t.X));
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const x of all) { x0 = Math.min(x0, x[a]); x1 = Math.max(x1, x[a]); y0 = Math.min(y0, x[b]); y1 = Math.max(y1, x[b]); }
    const pad = 0.12 * Math.max(x1 - x0, y1 - y0, 1e-6);
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2, half = Math.max(x1 - x0, y1 - y0) / 2 + pad;
    return { x0: cx - half, x1: cx + half, y0: cy - half, y1: cy + half };
  };

  Explorer.prototype.toPixel = function (x) {
    const B = this.box, w = this.canvas.width, h = this.canvas.height;
    return [(x[this.dims[0]] - B.x0) / (B.x1 - B.x0) * w, (B.y1 - x[this.dims[1]]) / (B.y1 - B.y0) * h];
  };

  Explorer.prototype.toLatent = function (px, py) {
    const B = this.box, w = this.canvas.width, h = this.canvas.height;
    const x = this.rest.slice();
    x[this.dims[0]] = B.x0 + px / w * (B.x1 - B.x0);
    x[this.dims[1]] = B.y1 - py / h * (B.y1 - B.y0);
    if (this.q === 1) return [x[0]];
    return x;
  };

  // The background: log variance on a grid (coarser for big posteriors, which cost M^2 a point).
  Explorer.prototype.computeBackground = function () {
    this.box = this.bounds();
    const M = this.data.posterior.U.length;
    const G = M <= 150 ? 80 : M <= 400 ? 48 : 28;
    const logv = new Float64Array(G * G);
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < G; ++i)
      for (let j = 0; j < G; ++j) {
        const x = this.toLatent((j + 0.5) / G * this.canvas.width, (i + 0.5) / G * this.canvas.height);
        const v = Math.log(Math.max(tclvm.gp.variance(this.data.posterior, x), 1e-300));
        logv[i * G + j] = v;
        lo = Math.min(lo, v); hi = Math.max(hi, v);
      }
    const img = document.createElement('canvas');
    img.width = img.height = G;
    const ctx = img.getContext('2d');
    const pixels = ctx.createImageData(G, G);
    for (let k = 0; k < G * G; ++k) {
      const [r, g, b] = grey((logv[k] - lo) / ((hi - lo) || 1));
      pixels.data.set([r, g, b, 255], 4 * k);
    }
    ctx.putImageData(pixels, 0, 0);
    this.background = img;
    this.range = [lo, hi];
  };

  Explorer.prototype.colourOf = function (seqIndex) {
    const s = this.data.sequences[seqIndex];
    const k = this.colourBy === 'activity' ? this.activities.indexOf(s.activity) : seqIndex;
    return PALETTE[k % PALETTE.length];
  };

  Explorer.prototype.redraw = function (recompute) {
    if (recompute || !this.background) this.computeBackground();
    const ctx = this.canvas.getContext('2d');
    const w = this.canvas.width, h = this.canvas.height;
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(this.background, 0, 0, w, h);
    const d = this.data;
    d.sequences.forEach((s, i) => {
      ctx.strokeStyle = this.colourOf(i);
      ctx.fillStyle = this.colourOf(i);
      ctx.lineWidth = 1;
      ctx.globalAlpha = 0.5;
      ctx.beginPath();
      for (let t = s.start; t < s.start + s.length; ++t) {
        const p = this.toPixel(d.X[t]);
        t === s.start ? ctx.moveTo(p[0], p[1]) : ctx.lineTo(p[0], p[1]);
      }
      ctx.stroke();
      ctx.globalAlpha = 1;
      for (let t = s.start; t < s.start + s.length; ++t) {
        const p = this.toPixel(d.X[t]);
        ctx.beginPath(); ctx.arc(p[0], p[1], 2.6, 0, 2 * Math.PI); ctx.fill();
      }
    });
    // Inducing inputs of a FITC model as small crosses.
    if (d.posterior.approx === 'fitc') {
      ctx.strokeStyle = 'rgba(0,0,0,0.45)';
      for (const u of d.posterior.U) {
        const p = this.toPixel(u);
        ctx.beginPath(); ctx.moveTo(p[0] - 3, p[1] - 3); ctx.lineTo(p[0] + 3, p[1] + 3);
        ctx.moveTo(p[0] - 3, p[1] + 3); ctx.lineTo(p[0] + 3, p[1] - 3); ctx.stroke();
      }
    }
    for (const a of this.animations) if (a.colour) this.drawPath(ctx, a.X, a.colour, a === this.anim ? 2.5 : 1.2);
    if (this.anim && this.frame !== undefined) {
      const p = this.toPixel(this.anim.X[Math.min(this.frame, this.anim.X.length - 1)]);
      ctx.fillStyle = '#ffd700';
      ctx.strokeStyle = '#000';
      ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(p[0], p[1], 6, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    }
    if (this.sketch) this.drawPath(ctx, this.sketch, PATH_COLOURS[0], 2.5);
    this.drawLegend();
  };

  Explorer.prototype.drawPath = function (ctx, X, colour, width) {
    ctx.strokeStyle = colour;
    ctx.lineWidth = width;
    ctx.setLineDash([6, 4]);
    ctx.beginPath();
    X.forEach((x, i) => { const p = this.toPixel(x); i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1]); });
    ctx.stroke();
    ctx.setLineDash([]);
  };

  Explorer.prototype.drawLegend = function () {
    const items = this.colourBy === 'activity'
      ? this.activities.map((a, i) => [PALETTE[i % PALETTE.length], a])
      : this.data.sequences.map((s, i) => [this.colourOf(i), 'sequence ' + (i + 1) + ' (' + s.activity + ')']);
    let html = items.map(([c, n]) => '<span class="swatch" style="background:' + c + '"></span>' + escapeHtml(n)).join(' ');
    html += '<br>background: log variance from ' + this.range[0].toFixed(2) + ' (light) to ' + this.range[1].toFixed(2) + ' (dark)';
    if (this.data.posterior.approx === 'fitc') html += '; crosses: inducing inputs';
    this.legend.innerHTML = html;
  };

  function escapeHtml(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
  }

  // A drawn path, resampled to steps as long as the training sequences' mean step, so it
  // plays at about the speed of the data.
  Explorer.prototype.resample = function (points) {
    const d = this.data;
    let sum = 0, n = 0;
    for (const s of d.sequences)
      for (let t = s.start + 1; t < s.start + s.length; ++t) { sum += dist(d.X[t], d.X[t - 1]); ++n; }
    const step = n ? sum / n : 0.05;
    const out = [points[0]];
    let carry = 0;
    for (let i = 1; i < points.length; ++i) {
      const a = points[i - 1], b = points[i], len = dist(a, b);
      let s = step - carry;
      while (s <= len) {
        out.push(a.map((v, k) => v + (b[k] - v) * s / len));
        s += step;
      }
      carry = len - (s - step);
    }
    return out.length > 1 ? out : points;
  };

  function dist(a, b) {
    let s = 0;
    for (let k = 0; k < a.length; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
    return Math.sqrt(s);
  }

  Explorer.prototype.attachMouse = function () {
    const c = this.canvas;
    const at = (e) => { const r = c.getBoundingClientRect(); return this.toLatent(e.clientX - r.left, e.clientY - r.top); };
    c.addEventListener('mousedown', (e) => { this.sketch = [at(e)]; this.player.pause(); });
    c.addEventListener('mousemove', (e) => {
      const x = at(e);
      if (this.sketch) {
        this.sketch.push(x);
        this.redraw(false);
      }
      this.hover = x;
      const p = this.model.at(x);
      this.poseView.draw(p.joints, 'mean pose at [' + x.map((v) => v.toFixed(3)).join(', ') + ']');
      this.status.textContent = 'x = [' + x.map((v) => v.toFixed(3)).join(', ') + ']   log variance ' +
        Math.log(p.variance).toFixed(3);
    });
    c.addEventListener('mouseleave', () => { this.hover = null; this.showTime(this.player.time); });
    window.addEventListener('mouseup', () => {
      if (!this.sketch) return;
      const pts = this.sketch;
      this.sketch = null;
      if (pts.length < 2) return;
      this.drawn = this.resample(pts);
      this.fillAnimations();
      this.hover = null;
      this.setAnimation(0);
      this.player.play();
    });
  };

  function start() {
    const data = JSON.parse(document.getElementById('tclvm-data').textContent);
    tclvm.explorer = new Explorer(data, document.getElementById('app'));
  }

  // Under Node (the tests) there is no document: only the computing modules are used.
  if (typeof document !== 'undefined') {
    if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
    else start();
  }
  return { Explorer };
})();
