// Appended to an explorer page by test_browser.cpp: drags a path across the latent plot,
// moves a slider, and writes what the page then holds into <body data-result> (or the
// error into data-error), which Chromium's --dump-dom prints.
window.addEventListener('error', (e) => document.body.setAttribute('data-error', e.message));
setTimeout(() => {
  try {
    const ex = tclvm.explorer, c = ex.canvas, r = c.getBoundingClientRect();
    const send = (type, x, y) => (type === 'mouseup' ? window : c).dispatchEvent(
      new MouseEvent(type, { clientX: r.left + x, clientY: r.top + y, bubbles: true }));
    send('mousedown', 100, 100);
    for (let k = 1; k <= 40; ++k) send('mousemove', 100 + 8 * k, 100 + 5 * k);
    send('mouseup', 420, 300);
    const slider = document.querySelector('.sliders input');
    slider.value = slider.max;
    slider.dispatchEvent(new Event('input'));
    document.body.setAttribute('data-result', JSON.stringify({
      animation: ex.anim.name, frames: ex.anim.frames.length, playing: ex.player.playing,
      status: ex.status.textContent, rest: ex.rest, value: Number(slider.value), min: Number(slider.min),
      max: Number(slider.max)
    }));
  } catch (e) {
    document.body.setAttribute('data-error', String(e.stack));
  }
}, 500);
