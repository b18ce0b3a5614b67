// The cost over time on a 2-D canvas: every trajectory's cost in grey, the shown one in colour,
// and a cursor at the current time. A click or drag on the plot seeks.

const COLOURS = ['#d9480f', '#1971c2', '#2f9e44', '#ae3ec9'];

export class CostPlot {
  constructor(canvas, onSeek) {
    this.canvas = canvas;
    this.context = canvas.getContext('2d');
    this.trajectories = [];
    this.current = 0;
    this.time = 0;
    const seek = (event) => {
      if (event.buttons === 0 && event.type !== 'click') return;
      const rect = canvas.getBoundingClientRect();
      const x = (event.clientX - rect.left) * (canvas.width / rect.width);
      onSeek(this.timeAt(x));
    };
    canvas.addEventListener('click', seek);
    canvas.addEventListener('mousemove', seek);
  }

  setTrajectories(trajectories) {
    this.trajectories = trajectories;
    let t0 = Infinity;
    let t1 = -Infinity;
    let top = 0;
    for (const trajectory of trajectories) {
      t0 = Math.min(t0, trajectory.samples[0].t);
      t1 = Math.max(t1, trajectory.samples[trajectory.samples.length - 1].t);
      for (const s of trajectory.samples)
        for (const name of trajectory.costs)
          if (s.costs && typeof s.costs[name] === 'number') top = Math.max(top, s.costs[name]);
    }
    this.t0 = t0;
    this.t1 = t1 > t0 ? t1 : t0 + 1;
    this.top = top > 0 ? top * 1.1 : 1;
  }

  margins() {
    return {left: 44, right: 10, top: 10, bottom: 22};
  }

  timeAt(x) {
    const m = this.margins();
    const fraction = (x - m.left) / (this.canvas.width - m.left - m.right);
    return this.t0 + Math.min(1, Math.max(0, fraction)) * (this.t1 - this.t0);
  }

  draw(current, time) {
    this.current = current;
    this.time = time;
    const c = this.context;
    const {width, height} = this.canvas;
    const m = this.margins();
    const w = width - m.left - m.right;
    const h = height - m.top - m.bottom;
    const x = (t) => m.left + ((t - this.t0) / (this.t1 - this.t0)) * w;
    const y = (v) => m.top + h - (v / this.top) * h;
    c.clearRect(0, 0, width, height);
    c.font = '11px sans-serif';
    c.fillStyle = '#555';
    c.strokeStyle = '#ccc';
    c.lineWidth = 1;
    c.strokeRect(m.left, m.top, w, h);
    for (let k = 0; k <= 4; ++k) {
      const v = (this.top * k) / 4;
      c.fillText(v.toFixed(2), 4, y(v) + 4);
    }
    const step = this.t1 - this.t0 > 20 ? 5 : 1;
    for (let t = Math.ceil(this.t0); t <= this.t1; t += step) c.fillText(`${t}`, x(t) - 3, height - 6);
    const drawLine = (trajectory, name, colour, lineWidth) => {
      c.strokeStyle = colour;
      c.lineWidth = lineWidth;
      c.beginPath();
      let started = false;
      for (const s of trajectory.samples) {
        const v = s.costs ? s.costs[name] : null;
        if (typeof v !== 'number') {
          started = false;
          continue;
        }
        if (started) c.lineTo(x(s.t), y(v));
        else c.moveTo(x(s.t), y(v));
        started = true;
      }
      c.stroke();
    };
    this.trajectories.forEach((trajectory, i) => {
      if (i !== current) for (const name of trajectory.costs) drawLine(trajectory, name, '#d0d0d0', 1);
    });
    const shown = this.trajectories[current];
    if (shown) {
      shown.costs.forEach((name, k) => {
        const colour = COLOURS[k % COLOURS.length];
        drawLine(shown, name, colour, 2);
        c.fillStyle = colour;
        c.fillText(`${name} (${shown.name})`, m.left + 8, m.top + 14 + 14 * k);
      });
    }
    c.strokeStyle = '#000';
    c.lineWidth = 1;
    c.beginPath();
    c.moveTo(x(time), m.top);
    c.lineTo(x(time), m.top + h);
    c.stroke();
  }
}
