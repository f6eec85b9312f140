// nomo-view's page: the status and frames from nomo-view (HTTP for ranges, a WebSocket for what
// changes), playback by game time, the timeline, cameras and the drawings panel.
import { Scene } from './scene.js';

const $ = (id) => document.getElementById(id);
const CHUNK = 250;        // frames fetched at once
const TRAIL_FRAMES = 50;  // the ball's trail: this many frames back

const state = {
  status: null,
  timeline: [],
  total: 0,
  index: 0,          // the frame shown
  progress: 0,       // fraction of the way to the next frame
  playing: false,
  speed: 1,
  live: false,
  followLive: true,
  cache: new Map(),  // frame index -> frame
  pending: new Set(),// chunk starts being fetched
  drawings: { sets: {} },
  hiddenAgents: new Set(),
  errors: [],
  lastShown: -1,
  beliefs: null,        // the beliefs at beliefsT (a bus recording given to nomo-view open --bus)
  beliefsT: null,
  beliefsPending: false,
  showBeliefs: true,
};

const canvas = $('view');
const scene = new Scene(canvas);

function fmtTime(t) {
  // To the tenth first, so that 59.96 s is 1:00.0 and not 0:60.0.
  const tenths = Math.round(Math.max(0, t) * 10);
  const m = Math.floor(tenths / 600), s = (tenths % 600) / 10;
  return `${m}:${s.toFixed(1).padStart(4, '0')}`;
}

function setStatus(status, timeline) {
  state.status = status;
  if (timeline) state.timeline = timeline;
  state.total = status.frames;
  state.live = status.live;
  scene.setStatus(status);
  $('team-left').textContent = status.teams[0] || 'left';
  $('team-right').textContent = status.teams[1] || 'right';
  const slider = $('timeline');
  slider.min = String(status.first || 0);  // a long live game keeps only its newest frames
  slider.max = String(Math.max(0, state.total - 1));
  let text = status.live ? (status.done ? 'live game ended' : 'live') : status.done ? 'loaded' : 'loading';
  text += ` · ${state.total} frames`;
  $('status').textContent = text;
  const banner = $('banner');
  if (status.stopped) {
    banner.hidden = false;
    banner.textContent = status.live ? status.stopped : `Read ${state.total} frames; stopped at ${status.stopped}`;
  } else {
    banner.hidden = true;
  }
  document.body.dataset.loaded = status.done ? 'done' : 'loading';
  $('follow-live').parentElement.hidden = !status.live;
  $('show-beliefs').parentElement.hidden = !(status.beliefs > 0);
}

async function fetchJson(url) {
  const r = await fetch(url, { cache: 'no-store' });
  if (!r.ok) throw new Error(`${url}: ${r.status}`);
  return r.json();
}

async function ensureFrames(index) {
  const start = Math.floor(index / CHUNK) * CHUNK;
  if (start >= state.total || index < 0) return;  // nothing there yet (the live edge) or before the start
  if (state.pending.has(start) || (state.cache.has(start) && state.cache.has(Math.min(start + CHUNK, state.total) - 1))) return;
  state.pending.add(start);
  try {
    const got = await fetchJson(`api/frames?from=${start}&count=${CHUNK}`);
    got.frames.forEach((f, i) => state.cache.set(got.from + i, f));
    // Keep the memory of a long game bounded: drop chunks far from the playhead.
    if (state.cache.size > 20 * CHUNK) {
      for (const k of state.cache.keys()) if (Math.abs(k - state.index) > 8 * CHUNK) state.cache.delete(k);
    }
  } finally {
    state.pending.delete(start);
  }
}

function frameAt(i) { return state.cache.get(i); }

function seek(i) {
  state.index = Math.max(0, Math.min(i, Math.max(0, state.total - 1)));
  state.progress = 0;
  state.lastShown = -1;
  ensureFrames(state.index);
  ensureFrames(state.index + CHUNK);
  if (state.index > TRAIL_FRAMES) ensureFrames(state.index - TRAIL_FRAMES);
}

function show() {
  const f = frameAt(state.index);
  $('timeline').value = String(state.index);
  $('frame').textContent = `frame ${state.index} / ${Math.max(0, state.total - 1)}`;
  if (!f) return false;
  const trail = [];
  for (let i = Math.max(0, state.index - TRAIL_FRAMES); i <= state.index; i++) {
    const g = frameAt(i);
    if (g) trail.push(g);
  }
  scene.showFrame(f, trail);
  updateBeliefs(f);
  $('score').textContent = `${f.score[0]} : ${f.score[1]}`;
  $('time').textContent = fmtTime(f.t);
  $('half').textContent = f.half === 2 ? '2nd half' : '1st half';
  $('mode').textContent = f.mode;
  document.body.dataset.frame = String(state.index);
  state.lastShown = state.index;
  return true;
}

// The beliefs at the shown frame's time: one request at a time, the newest time wins.
async function updateBeliefs(f) {
  if (!(state.status && state.status.beliefs > 0) || !state.showBeliefs) { scene.showBeliefs(null); return; }
  if (state.beliefsT === f.t) { scene.showBeliefs(state.beliefs, f); return; }
  if (state.beliefsPending) return;
  state.beliefsPending = true;
  try {
    const got = await fetchJson(`api/beliefs?t=${f.t}`);
    state.beliefs = got.beliefs;
    state.beliefsT = got.t;
  } finally {
    state.beliefsPending = false;
  }
  const now = frameAt(state.index);
  if (now) scene.showBeliefs(state.beliefs, now);
  if (now && now.t !== state.beliefsT) state.lastShown = -1;  // ask again for the frame shown now
}

let lastTick = performance.now();
function tick(now) {
  const dt = Math.min(0.25, (now - lastTick) / 1000);
  lastTick = now;
  if (state.live && state.followLive) {
    if (state.total > 0 && state.index !== state.total - 1) seek(state.total - 1);
  } else if (state.playing && state.total > 0) {
    const f = frameAt(state.index), g = frameAt(state.index + 1);
    if (f && g) {
      // Frames advance by game time; while the clock stands, at the frames' usual pace.
      const step = Math.max(g.t - f.t, 0.04);
      state.progress += (dt * state.speed) / step;
      while (state.progress >= 1 && frameAt(state.index + 1)) {
        state.progress -= 1;
        state.index += 1;
        if (state.index % 50 === 0) { ensureFrames(state.index + CHUNK); }
      }
    } else if (state.index >= state.total - 1) {
      if (state.status && state.status.done) setPlaying(false);
    } else {
      ensureFrames(state.index + 1);
    }
  }
  if (state.lastShown !== state.index) show();
  const ball = frameAt(state.index)?.ball;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  scene.render(w, h, ball ? { x: ball[0], y: ball[1], z: ball[2] } : null);
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  state.playing = on;
  $('play').textContent = on ? 'Pause' : 'Play';
}

function agentOf(setName) {
  const parts = setName.split('.');
  return parts.length > 1 ? parts.slice(0, 2).join('.') : setName;
}

function updateDrawingPanel() {
  const agents = [...new Set(Object.keys(state.drawings.sets).map(agentOf))].sort();
  const panel = $('drawings');
  panel.hidden = agents.length === 0;
  const box = $('drawing-sets');
  const have = new Set([...box.querySelectorAll('input')].map((i) => i.value));
  if (agents.length === have.size && agents.every((a) => have.has(a))) return;
  box.textContent = '';
  for (const a of agents) {
    const label = document.createElement('label');
    const input = document.createElement('input');
    input.type = 'checkbox';
    input.value = a;
    input.checked = !state.hiddenAgents.has(a);
    input.addEventListener('change', () => {
      if (input.checked) state.hiddenAgents.delete(a); else state.hiddenAgents.add(a);
      redrawDrawings();
    });
    label.append(input, ' ', a);
    box.append(label);
  }
}

function redrawDrawings() {
  scene.showDrawings(state.drawings.sets, (name) => state.hiddenAgents.has(agentOf(name)));
}

function connectSocket() {
  const url = new URL('ws', location.href);
  url.protocol = location.protocol === 'https:' ? 'wss:' : 'ws:';
  const ws = new WebSocket(url);
  ws.onmessage = (ev) => {
    const m = JSON.parse(ev.data);
    if (m.type === 'status') setStatus(m.status, m.timeline);
    else if (m.type === 'frames') {
      m.frames.forEach((f, i) => state.cache.set(m.from + i, f));
      state.total = Math.max(state.total, m.from + m.frames.length);
      $('timeline').max = String(Math.max(0, state.total - 1));
    } else if (m.type === 'draw') {
      state.drawings = m;
      updateDrawingPanel();
      redrawDrawings();
    }
  };
  ws.onclose = () => { if (!(state.status && state.status.done)) setTimeout(connectSocket, 1000); };
}

async function start() {
  const s = await fetchJson('api/status');
  setStatus(s.status, s.timeline);
  seek(state.live ? Math.max(0, state.total - 1) : 0);
  connectSocket();
  // A replay still loading: ask again until it is read, so the timeline grows.
  const poll = setInterval(async () => {
    if (state.status.done) { clearInterval(poll); return; }
    if (!state.live) {
      const t = await fetchJson('api/status');
      setStatus(t.status, t.timeline);
    }
  }, 500);
  requestAnimationFrame(tick);
}

$('play').addEventListener('click', () => { state.followLive = false; $('follow-live').checked = false; setPlaying(!state.playing); });
$('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
$('timeline').addEventListener('input', (e) => { state.followLive = false; $('follow-live').checked = false; seek(Number(e.target.value)); });
$('camera').addEventListener('change', (e) => { scene.cameraMode = e.target.value; });
$('follow-live').addEventListener('change', (e) => { state.followLive = e.target.checked; });
$('show-beliefs').addEventListener('change', (e) => { state.showBeliefs = e.target.checked; state.lastShown = -1; });
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
  if (e.code === 'Space') { e.preventDefault(); setPlaying(!state.playing); }
  if (e.code === 'ArrowRight') seek(state.index + (e.shiftKey ? 250 : 25));
  if (e.code === 'ArrowLeft') seek(state.index - (e.shiftKey ? 250 : 25));
});

// For scripts and tests: where the page is, and a way to move it.
window.nomoView = {
  state,
  seek: (i) => { state.followLive = false; $('follow-live').checked = false; seek(i); },
  shown: () => state.lastShown,
  topDownBounds: () => scene.topDownBounds(canvas.clientWidth, canvas.clientHeight),
  setCamera: (m) => { scene.cameraMode = m; $('camera').value = m; },
};

start().catch((e) => {
  $('banner').hidden = false;
  $('banner').textContent = `nomo-view: ${e.message}`;
});
