// Draws a lane's env from the state the server sent (nothing is simulated in the browser). The server
// names the drawer (its env family's `drawer`, gesture_gym/game/families/): a new one is one entry here.
export const DRAWERS = {
  pendulum(g, obs, w, h) {  // obs = cos, sin, speed; angle 0 is upright
    const a = Math.atan2(obs[1], obs[0]), r = Math.min(w, h) * 0.38, cx = w / 2, cy = h / 2;
    g.beginPath(); g.moveTo(cx, cy); g.lineTo(cx + r * Math.sin(a), cy - r * Math.cos(a)); g.stroke();
    g.beginPath(); g.arc(cx, cy, g.lineWidth, 0, 2 * Math.PI); g.fill();
  },
  cartpole(g, obs, w, h) {  // obs = x, speed, angle, angular speed
    const x = w / 2 + obs[0] / 2.4 * (w * 0.45), y = h * 0.75, len = h * 0.55;
    g.fillRect(x - w / 12, y - h / 20, w / 6, h / 10);
    g.beginPath(); g.moveTo(x, y); g.lineTo(x + len * Math.sin(obs[2]), y - len * Math.cos(obs[2])); g.stroke();
  },
  numbers(g, obs, w, h) {  // any other env: its first three state values
    g.font = `${Math.round(h / 8)}px sans-serif`;
    g.fillText(obs.slice(0, 3).map(v => v.toFixed(2)).join("  "), 8, h / 2);
  },
};

export function drawLane(canvas, drawer, obs, agentObs) {
  const g = canvas.getContext("2d"), w = canvas.width, h = canvas.height;
  g.clearRect(0, 0, w, h);
  if (!obs) return;
  const draw = DRAWERS[drawer] || DRAWERS.numbers;
  if (agentObs) drawOne(g, draw, agentObs, w, h, "rgba(120,160,255,0.35)");
  drawOne(g, draw, obs, w, h, "#fc6");
}

function drawOne(g, draw, obs, w, h, colour) {
  g.strokeStyle = colour; g.fillStyle = colour; g.lineWidth = Math.max(3, w / 40);
  draw(g, obs, w, h);
}
