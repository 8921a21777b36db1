// The student's page: the camera and MediaPipe's hand tracking run here; only landmarks are sent.
import { FilesetResolver, HandLandmarker } from "/static/vendor/vision_bundle.mjs";
import { drawLane } from "/static/draw.js";

const $ = id => document.getElementById(id);
const params = new URLSearchParams(location.search);
let ws = null, drawer = "numbers", inFlight = false, landmarker = null, sent = 0;
window.gestureGym = { sent: () => sent, last: null, joined: false };  // what a test may read

function say(text) { $("status").textContent = text; }

async function startTracking() {
  const video = $("video");
  video.srcObject = await navigator.mediaDevices.getUserMedia({ video: { width: 640, height: 480 }, audio: false });
  await video.play();
  const files = await FilesetResolver.forVisionTasks("/static/vendor/wasm");
  landmarker = await HandLandmarker.createFromOptions(files, {
    baseOptions: { modelAssetPath: "/model/hand_landmarker.task", delegate: "CPU" },
    runningMode: "VIDEO", numHands: 2 });
  let lastTime = -1;
  const step = () => {
    if (video.currentTime !== lastTime && ws && ws.readyState === WebSocket.OPEN && !inFlight) {
      lastTime = video.currentTime;
      const now = performance.now();
      const found = landmarker.detectForVideo(video, now);
      // the picture as the student sees it (a mirror), hands left to right, as the desktop game does
      const hands = found.landmarks.map(h => h.map(p => [1 - p.x, p.y, p.z]))
        .sort((a, b) => a[0][0] - b[0][0]);
      inFlight = true; sent += 1;
      ws.send(JSON.stringify({ type: "hand", t: now / 1000, hands }));
    }
    requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
}

function connect(code, name) {
  const token = localStorage.getItem(`gesture-gym:${code}:${name}`);
  ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/student`);
  ws.onopen = () => ws.send(JSON.stringify({ type: "join", code, name, token, aspect: 640 / 480 }));
  ws.onmessage = ev => {
    const msg = JSON.parse(ev.data);
    if (msg.type === "joined") {
      localStorage.setItem(`gesture-gym:${code}:${name}`, msg.token);
      drawer = msg.drawer; window.gestureGym.joined = true;
      $("goal").textContent = msg.goal; say(`Lane ${msg.lane}: wait for the teacher to start a round.`);
      if (!landmarker) startTracking().catch(err => say(`camera or tracking failed: ${err}`));
    } else if (msg.type === "lane") {
      inFlight = false; window.gestureGym.last = msg;
      if (msg.drawer) { drawer = msg.drawer; $("goal").textContent = msg.goal; }  // the teacher may change the env
      drawLane($("lane"), drawer, msg.obs, msg.agent_obs);
      $("score").textContent = msg.headline || "";
      $("rating").textContent = msg.rating == null ? "" : `your rating ${msg.rating.toFixed(1)}`;
      if (msg.playing) say(`Lane ${msg.lane}, round ${msg.round}: push with your hand, keep it upright.`);
      else if (msg.round) say(`Lane ${msg.lane}: round ${msg.round} is over; wait for the next one.`);
      $("clock").textContent = msg.playing ? `${msg.time_left.toFixed(1)} s left${msg.paused ? " (paused)" : ""}`
                                           : "waiting for the next round";
      $("torque").textContent = `your push ${msg.value.toFixed(2)} (${msg.state})`;
    } else if (msg.type === "refused") {
      say(`refused: ${msg.reason}`);
    }
  };
  ws.onclose = () => { inFlight = false; if (window.gestureGym.joined) say("connection lost: press Join to rejoin your lane"); };
}

$("join").addEventListener("submit", ev => {
  ev.preventDefault();
  connect($("joincode").value.trim().toUpperCase(), $("name").value.trim());
});
if (params.get("code")) $("joincode").value = params.get("code");
if (params.get("name")) $("name").value = params.get("name");
if (params.get("code") && params.get("name")) connect(params.get("code").toUpperCase(), params.get("name"));
