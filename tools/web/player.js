// Play, pause, scrub and speed controls for an animation of `duration` seconds: calls
// onTime(seconds) whenever the shown time changes (every animation frame while playing).
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.Player = (function () {
  'use strict';
  const SPEEDS = [0.25, 0.5, 1, 2, 4];

  function Player(container, onTime) {
    this.onTime = onTime;
    this.duration = 0;
    this.time = 0;
    this.playing = false;
    this.speed = 1;
    const bar = document.createElement('div');
    bar.className = 'player';
    this.button = document.createElement('button');
    this.button.textContent = 'play';
    this.button.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    this.slider = document.createElement('input');
    this.slider.type = 'range';
    this.slider.min = 0;
    this.slider.max = 1000;
    this.slider.value = 0;
    this.slider.addEventListener('input', () => {
      this.pause();
      this.seek(this.duration * this.slider.value / 1000);
    });
    this.speedSelect = document.createElement('select');
    for (const s of SPEEDS) {
      const o = document.createElement('option');
      o.value = s;
      o.textContent = s + 'x';
      if (s === 1) o.selected = true;
      this.speedSelect.appendChild(o);
    }
    this.speedSelect.addEventListener('change', () => { this.speed = Number(this.speedSelect.value); });
    this.label = document.createElement('span');
    this.label.className = 'time';
    bar.append(this.button, this.slider, this.speedSelect, this.label);
    container.appendChild(bar);
  }

  Player.prototype.setDuration = function (seconds) {
    this.duration = seconds;
    this.seek(Math.min(this.time, seconds));
  };

  Player.prototype.seek = function (t) {
    this.time = t;
    this.slider.value = this.duration > 0 ? Math.round(1000 * t / this.duration) : 0;
    this.label.textContent = t.toFixed(2) + ' / ' + this.duration.toFixed(2) + ' s';
    this.onTime(t);
  };

  Player.prototype.play = function () {
    if (this.playing || this.duration <= 0) return;
    if (this.time >= this.duration) this.time = 0;
    this.playing = true;
    this.button.textContent = 'pause';
    let last = null;
    const step = (now) => {
      if (!this.playing) return;
      if (last !== null) {
        const t = this.time + this.speed * (now - last) / 1000;
        this.seek(t >= this.duration ? t % this.duration : t);  // loops
      }
      last = now;
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  };

  Player.prototype.pause = function () {
    this.playing = false;
    this.button.textContent = 'play';
  };

  return Player;
})();
