// The projector's page: every lane drawn from the server's state, the leaderboard, the controls.
import { drawLane } from "/static/draw.js";

const $ = id => document.getElementById(id);
const key = new URLSearchParams(location.search).get("key");
const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/teacher?key=${encodeURIComponent(key)}`);
const canvases = new Map();
window.gestureGym = { last: null };
$("address").textContent = `${location.host}`;
for (const kind of ["start", "pause", "resume"]) $(kind).onclick = () => ws.send(JSON.stringify({ type: kind }));

function text(tag, value) { const e = document.createElement(tag); e.textContent = value; return e; }

ws.onmessage = ev => {
  const c = JSON.parse(ev.data);
  if (c.type !== "class") return;
  window.gestureGym.last = c;
  $("code").textContent = c.code;
  $("agent").textContent = `${c.env} against ${c.agent}`;
  $("round").textContent = c.round ? `Round ${c.round}${c.playing ? (c.paused ? " (paused)" : " playing") : " over"}` : "no round yet";
  for (const lane of c.lanes) {
    if (!canvases.has(lane.lane)) {
      const box = document.createElement("div"); box.className = "lane";
      const cv = document.createElement("canvas"); cv.width = 150; cv.height = 150;
      box.append(cv, text("div", ""), text("div", "")); $("lanes").append(box);
      canvases.set(lane.lane, box);
    }
    const box = canvases.get(lane.lane);
    box.classList.toggle("off", !lane.online);
    drawLane(box.children[0], c.family, lane.obs, lane.agent_obs);
    box.children[1].textContent = `${lane.lane}. ${lane.name}`;
    box.children[2].textContent = lane.headline || "";
  }
  const body = $("board").tBodies[0]; body.replaceChildren();
  c.leaderboard.forEach((row, i) => {
    const tr = document.createElement("tr");
    tr.append(text("td", i + 1), text("td", row.name), text("td", row.points === null ? "-" : row.points.toFixed(1)),
              text("td", row.rounds), text("td", row.wins));
    body.append(tr);
  });
};
ws.onclose = () => { $("round").textContent = "the server is gone"; };
