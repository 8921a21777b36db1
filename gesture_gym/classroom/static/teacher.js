// The projector's page: every lane drawn from the server's state, the leaderboard, the controls.
import { drawLane } from "/static/draw.js";

const $ = id => document.getElementById(id);
const key = new URLSearchParams(location.search).get("key");
const ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/teacher?key=${encodeURIComponent(key)}`);
const canvases = new Map();
window.gestureGym = { last: null };
$("address").textContent = `${location.host}`;
$("qr").src = `/join-qr.png?key=${encodeURIComponent(key)}`;
for (const kind of ["start", "pause", "resume"]) $(kind).onclick = () => ws.send(JSON.stringify({ type: kind }));
$("setup").onclick = () => ws.send(JSON.stringify({
  type: "setup", env: $("env").value, level: $("level").value === "" ? null : Number($("level").value) }));
$("env").onchange = () => levels(window.gestureGym.last.choices[$("env").value] || [], null);

function option(value, label) { const o = document.createElement("option"); o.value = value; o.textContent = label; return o; }
function levels(list, chosen) {  // the shipped agent, then the ladder's levels
  $("level").replaceChildren(option("", "the shipped agent"), ...list.map(n => option(n, `agent level ${n}`)));
  $("level").value = chosen === null ? "" : String(chosen);
}

function text(tag, value) { const e = document.createElement(tag); e.textContent = value; return e; }

ws.onmessage = ev => {
  const c = JSON.parse(ev.data);
  if (c.type === "refused") { $("said").textContent = c.reason; return; }
  if (c.type !== "class") return;
  const first = window.gestureGym.last === null, changed = !first && window.gestureGym.last.env + window.gestureGym.last.level !== c.env + c.level;
  window.gestureGym.last = c;
  if (first || changed) {  // the pickers show what the next round plays
    $("env").replaceChildren(...Object.keys(c.choices).map(e => option(e, e)));
    $("env").value = c.env; levels(c.choices[c.env] || [], c.level);
    if (changed) $("said").textContent = `next round: ${c.env} against ${c.agent}${c.level === null ? "" : ` (level ${c.level})`}`;
  }
  for (const id of ["env", "level", "setup"]) $(id).disabled = c.playing;
  $("code").textContent = c.code;
  $("agent").textContent = `${c.env} against ${c.agent}${c.level === null ? "" : ` (level ${c.level})`}`;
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
    drawLane(box.children[0], c.drawer, lane.obs, lane.agent_obs);
    box.children[1].textContent = `${lane.lane}. ${lane.name}`;
    box.children[2].textContent = lane.headline || "";
  }
  const body = $("board").tBodies[0]; body.replaceChildren();
  c.leaderboard.forEach((row, i) => {
    const tr = document.createElement("tr");
    tr.append(text("td", i + 1), text("td", row.name), text("td", row.points === null ? "-" : row.points.toFixed(1)),
              text("td", row.rounds), text("td", row.wins), text("td", row.rating == null ? "-" : row.rating.toFixed(1)));
    body.append(tr);
  });
};
ws.onclose = () => { $("round").textContent = "the server is gone"; };
