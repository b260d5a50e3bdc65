// The motion viewer page (`tclvm view`): one or two motions (joint positions computed by
// tclvm from the BVH or AMC file) played as skeletons side by side on one clock.
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.view = (function () {
  'use strict';


  function start() {
    const data = JSON.parse(document.getElementById('tclvm-data').textContent);
    const app = document.getElementById('app');
    const h1 = document.createElement('h1');
    h1.textContent = 'tclvm view: ' + data.motions.map((m) => m.name).join(' | ');
    app.appendChild(h1);
    const row = document.createElement('div');
    row.className = 'row';
    app.appendChild(row);
    const size = data.motions.length > 1 ? 480 : 640;
    const shown = data.motions.map((m) => {
      const panel = document.createElement('div');
      panel.className = 'panel';
      const c = document.createElement('canvas');
      c.width = c.height = size;
      panel.appendChild(c);
      row.appendChild(panel);
      const frames = tclvm.SkeletonView.framesOf(m);
      const v = new tclvm.SkeletonView(c, m.joints, m.parents);
      v.fit(frames);
      return { m, frames, v };
    });
    const player = new tclvm.Player(app, (t) => {
      for (const s of shown) {
        const f = Math.min(s.frames.length - 1, Math.floor(t * s.m.fps));
        s.v.draw(s.frames[f], s.m.name + ', frame ' + (f + 1) + ' / ' + s.frames.length + ' (' + s.m.fps.toFixed(0) + ' fps)');
      }
    });
    player.setDuration(Math.max(...shown.map((s) => s.frames.length / s.m.fps)));
    player.seek(0);
  }

  if (typeof document !== 'undefined') {
    if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
    else start();
  }
  return {};
})();
