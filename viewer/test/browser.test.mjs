// The viewer in a real browser (Debian's headless Chromium through playwright-core): nomo-view opens a
// short recorded monitor log; the page must show the log's score, time and play mode, draw each robot
// where the log says (pixels of a top-down screenshot), move them when the timeline is scrubbed, and log
// no error. Then a log cut short: the page shows what it read and where it stopped. Last, the match
// report of the game (nomo-view report) opened from its file. Last, `nomo-view live`: RoboViz drawing
// datagrams drawn over the field and switched off by their agent's box.
// Usage: node test/browser.test.mjs NOMO_VIEW MONITOR_LOG [OUT_DIR]
import { spawn } from 'node:child_process';
import { createSocket } from 'node:dgram';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const [viewBin, logFile, outDir = '/tmp/nomo-view-browser-test'] = process.argv.slice(2);
if (!viewBin || !logFile) {
  console.error('usage: node test/browser.test.mjs NOMO_VIEW MONITOR_LOG [OUT_DIR]');
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });

const failures = [];
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}

// Starts `nomo-view open FILE --port 0` (or other arguments) and resolves with its URL once it prints it.
function startView(file, args = ['open', file, '--port', '0']) {
  return new Promise((resolve, reject) => {
    const p = spawn(viewBin, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => reject(new Error(`nomo-view did not start: ${out}${err}`)), 15000);
    p.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve({ proc: p, url: m[0], stderr: () => err }); }
    });
    p.stderr.on('data', (d) => { err += d; });
    p.on('exit', (code) => reject(new Error(`nomo-view exited ${code}: ${err}`)));
  });
}

async function getJson(url) {
  const r = await fetch(url);
  return r.json();
}

// A pixel's colour in a PNG screenshot: decoded by the page itself (an <img> on a canvas).
async function pixelsAt(page, png, points) {
  return page.evaluate(async ({ b64, points }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    return points.map(([x, y]) => Array.from(ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data));
  }, { b64: png.toString('base64'), points });
}

// Team colours under the scene's lighting: a torso turned from the light is darker, so the checks are
// by which channel dominates, not by brightness.
const isBlue = ([r, g, b]) => b > 100 && b > r + 50 && b > g + 30;
const isRed = ([r, g, b]) => r > 100 && r > g + 60 && r > b + 60;
const isGrass = ([r, g, b]) => g > r + 20 && g > b + 20;

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
});
const views = [];
try {
  const view = await startView(logFile);
  views.push(view);
  const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(view.url);
  await page.waitForFunction(() => document.body.dataset.loaded === 'done', null, { timeout: 20000 });
  const status = (await getJson(`${view.url}api/status`)).status;
  check(status.frames > 20, `the log was read: ${status.frames} frames`);
  check((await page.textContent('#team-left')) === status.teams[0], `left team name shown (${status.teams[0]})`);

  // A frame in play with every robot on the field: the last one.
  const last = status.frames - 1;
  const frame = (await getJson(`${view.url}api/frames?from=${last}&count=1`)).frames[0];
  await page.evaluate((i) => window.nomoView.seek(i), last);
  await page.waitForFunction((i) => window.nomoView.shown() === i, last, { timeout: 10000 });
  const time = frame.t;
  const tenths = Math.round(time * 10);
  const mm = Math.floor(tenths / 600), ss = ((tenths % 600) / 10).toFixed(1).padStart(4, '0');
  check((await page.textContent('#time')) === `${mm}:${ss}`, `time shown ${mm}:${ss}`);
  check((await page.textContent('#mode')) === frame.mode, `play mode shown: ${frame.mode}`);
  check((await page.textContent('#score')) === `${frame.score[0]} : ${frame.score[1]}`, `score shown ${frame.score.join(':')}`);
  check((await page.textContent('#frame')) === `frame ${last} / ${last}`, 'frame counter');

  // Pixels: the top-down camera frames the field and a margin, centred (docs/viewer.md); the
  // screenshot is of the canvas only.
  const canvas = await page.$('#view');
  const box = await canvas.boundingBox();
  const toPixel = (x, y) => {
    const vw = status.field.length + 3, vh = status.field.width + 3;
    const s = Math.min(box.width / vw, box.height / vh);
    return [box.width / 2 + x * s, box.height / 2 - y * s];
  };
  await page.waitForTimeout(300);
  let png = await canvas.screenshot();
  writeFileSync(join(outDir, 'last-frame.png'), png);
  const torsoOf = (f, side, unum) => {
    const r = f.robots.find((q) => q[0] === side && q[1] === unum);
    const t = r && r[4].find((p) => p[0] === 0);
    return t ? [t[1], t[2]] : null;
  };
  const robots = frame.robots.filter((r) => !r[3]);
  check(robots.length >= 2, `${robots.length} standing robots in the frame`);
  const points = robots.map((r) => toPixel(...torsoOf(frame, r[0], r[1])));
  const colors = await pixelsAt(page, png, points);
  robots.forEach((r, k) => {
    const ok = r[0] === 0 ? isBlue(colors[k]) : isRed(colors[k]);
    check(ok, `robot ${r[0] === 0 ? 'left' : 'right'} ${r[1]} drawn at its torso (${points[k].map(Math.round)}: rgb ${colors[k].slice(0, 3)})`);
  });
  // An empty spot of grass far from every robot and line.
  const [empty] = await pixelsAt(page, png, [toPixel(-7.5, -6.5)]);
  check(isGrass(empty), `grass where no robot is (rgb ${empty.slice(0, 3)})`);

  // Scrub back to a frame where a robot stood elsewhere: its old spot shows it, its new one does not.
  let moved = null;
  for (let i = 0; i < last && !moved; i += 5) {
    const f = (await getJson(`${view.url}api/frames?from=${i}&count=1`)).frames[0];
    for (const r of robots) {
      const a = torsoOf(f, r[0], r[1]), b = torsoOf(frame, r[0], r[1]);
      if (a && b && Math.hypot(a[0] - b[0], a[1] - b[1]) > 1.0) {
        const clear = frame.robots.every((q) => { const t = torsoOf(frame, q[0], q[1]); return !t || Math.hypot(t[0] - a[0], t[1] - a[1]) > 0.5; })
          && f.robots.every((q) => { const t = torsoOf(f, q[0], q[1]); return !t || (q[0] === r[0] && q[1] === r[1]) || Math.hypot(t[0] - b[0], t[1] - b[1]) > 0.5; });
        if (clear) { moved = { index: i, robot: r, from: a, to: b }; break; }
      }
    }
  }
  check(moved !== null, 'a frame where a robot stood more than 1 m from its last spot');
  if (moved) {
    await page.fill('#timeline', String(moved.index));  // the slider, as a user drags it
    await page.waitForFunction((i) => window.nomoView.shown() === i, moved.index, { timeout: 10000 });
    await page.waitForTimeout(300);
    png = await canvas.screenshot();
    writeFileSync(join(outDir, 'scrubbed.png'), png);
    const [then, now] = await pixelsAt(page, png, [toPixel(...moved.from), toPixel(...moved.to)]);
    const team = moved.robot[0] === 0 ? isBlue : isRed;
    check(team(then), `after scrubbing to frame ${moved.index} the robot is at its old spot (rgb ${then.slice(0, 3)})`);
    check(!team(now), `and no longer at its last spot (rgb ${now.slice(0, 3)})`);
    check((await page.textContent('#frame')).startsWith(`frame ${moved.index} /`), 'the frame counter followed the slider');
  }

  // Play: the frame advances by itself.
  await page.evaluate(() => window.nomoView.seek(0));
  await page.click('#play');
  await page.waitForFunction(() => window.nomoView.shown() > 5, null, { timeout: 10000 });
  check(true, 'playing advances the frames');
  check(errors.length === 0, `no error in the page's console${errors.length ? ': ' + errors.join(' | ') : ''}`);
  await page.close();

  // A log cut short in the middle of a line.
  const text = readFileSync(logFile, 'utf8');
  const lines = text.split('\n');
  const keep = Math.floor(lines.length / 2);
  const cut = lines.slice(0, keep).join('\n') + '\n' + lines[keep].slice(0, Math.floor(lines[keep].length / 2));
  const cutFile = join(outDir, 'cut.log');
  writeFileSync(cutFile, cut);
  const cutView = await startView(cutFile);
  views.push(cutView);
  const page2 = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  const errors2 = [];
  page2.on('pageerror', (e) => errors2.push(String(e)));
  await page2.goto(cutView.url);
  await page2.waitForFunction(() => document.body.dataset.loaded === 'done', null, { timeout: 20000 });
  const banner = await page2.textContent('#banner');
  check(await page2.isVisible('#banner'), 'a cut-short log shows a banner');
  check(new RegExp(`stopped at line ${keep + 1}:`).test(banner), `the banner says where it stopped: "${banner}"`);
  const cutStatus = (await getJson(`${cutView.url}api/status`)).status;
  check(cutStatus.frames > 5 && cutStatus.frames < status.frames, `what was read before is shown (${cutStatus.frames} of ${status.frames} frames)`);
  await page2.waitForFunction(() => window.nomoView.shown() === 0, null, { timeout: 10000 });
  check(errors2.length === 0, 'no page error on the cut-short log');
  writeFileSync(join(outDir, 'cut.png'), await page2.screenshot());
  await page2.close();

  // The match report of the same game: one page that opens from a file, shows the score and every
  // section, draws its charts, and fetches nothing.
  const reportFile = join(outDir, 'report.html');
  await new Promise((resolve, reject) => {
    const p = spawn(viewBin, ['report', logFile, '--out', reportFile], { stdio: 'inherit' });
    p.on('exit', (code) => (code === 0 ? resolve() : reject(new Error(`nomo-view report exited ${code}`))));
  });
  const page3 = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const errors3 = [], requests = [];
  page3.on('console', (m) => { if (m.type() === 'error') errors3.push(m.text()); });
  page3.on('pageerror', (e) => errors3.push(String(e)));
  page3.on('request', (r) => { if (!r.url().startsWith('file:')) requests.push(r.url()); });
  await page3.goto(`file://${reportFile}`);
  const heading = (await page3.textContent('#score')).replace(/\s+/g, ' ').trim();
  const want = `${status.teams[0]} ${frame.score[0]} : ${frame.score[1]} ${status.teams[1]}`;
  check(heading === want, `the report's score: "${heading}"`);
  for (const id of ['goals', 'possession', 'heatmap', 'passes', 'shots', 'players', 'fouls']) {
    check(await page3.isVisible(`#${id}`), `the report shows its ${id} section`);
  }
  const fields = await page3.$$eval('svg.field', (els) => els.map((e) => e.getBoundingClientRect().width));
  check(fields.length === 4 && fields.every((w) => w > 300), `its field charts are drawn (${fields.map(Math.round).join(', ')} px wide)`);
  const rows = await page3.$$eval('#players tbody tr', (els) => els.length);
  check(rows === 4, `a row for each of the game's ${rows} players`);
  check(errors3.length === 0 && requests.length === 0, `the report logs no error and fetches nothing${requests.length ? ': ' + requests.join(' ') : ''}`);
  writeFileSync(join(outDir, 'report.png'), await page3.screenshot({ fullPage: true }));
  await page3.close();

  // Live drawings: RoboViz datagrams (a filled square 2 m wide at (5, 5) from agent A.1, a buffer swap)
  // sent to `nomo-view live`'s drawing port are drawn over the field, and its box switches them off.
  // No server is running: the page says so and still draws.
  // A UDP port that was free a moment ago.
  const drawPort = await new Promise((res) => {
    const probe = createSocket('udp4');
    probe.bind(0, '127.0.0.1', () => {
      const { port } = probe.address();
      probe.close(() => res(port));
    });
  });
  const live = await startView(null, ['live', '--monitor', '127.0.0.1:1', '--draw-port', String(drawPort), '--port', '0']);
  views.push(live);
  const six = (v) => v.toFixed(6).slice(0, 6);
  const square = [[4, 4], [6, 4], [6, 6], [4, 6]];
  const polygon = Buffer.concat([
    Buffer.from([1, 4, square.length, 255, 0, 255, 255]),
    Buffer.from(square.map(([x, y]) => six(x) + six(y) + six(0.05)).join(''), 'ascii'),
    Buffer.from('A.1.area\0', 'ascii'),
  ]);
  const swap = Buffer.concat([Buffer.from([0, 0]), Buffer.from('A.1.\0', 'ascii')]);
  const udp = createSocket('udp4');
  const send = (b) => new Promise((res) => udp.send(b, drawPort, '127.0.0.1', () => res()));
  const page4 = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  const errors4 = [];
  page4.on('pageerror', (e) => errors4.push(String(e)));
  await page4.goto(live.url);
  await page4.waitForFunction(() => window.nomoView.state.status !== null, null, { timeout: 10000 });
  await send(Buffer.concat([polygon, swap]));
  await page4.waitForFunction(() => Object.keys(window.nomoView.state.drawings.sets || {}).includes('A.1.area'), null, { timeout: 10000 });
  await page4.waitForTimeout(300);
  const canvas4 = await page4.$('#view');
  const box4 = await canvas4.boundingBox();
  const toPixel4 = (x, y) => {
    const s4 = Math.min(box4.width / 33, box4.height / 23);
    return [box4.width / 2 + x * s4, box4.height / 2 - y * s4];
  };
  const isMagenta = ([r, g, b]) => r > 200 && b > 200 && g < 80;
  let png4 = await canvas4.screenshot();
  writeFileSync(join(outDir, 'drawings.png'), png4);
  let [inside] = await pixelsAt(page4, png4, [toPixel4(5, 5)]);
  check(isMagenta(inside), `an agent's drawing is drawn where it says (rgb ${inside.slice(0, 3)})`);
  check(await page4.isVisible('#drawings') && (await page4.textContent('#drawing-sets')).includes('A.1'), 'the drawings panel lists the agent');
  await page4.click('#drawing-sets input[value="A.1"]');
  await page4.waitForTimeout(300);
  png4 = await canvas4.screenshot();
  [inside] = await pixelsAt(page4, png4, [toPixel4(5, 5)]);
  check(isGrass(inside), `switched off, it is gone (rgb ${inside.slice(0, 3)})`);
  // The monitor connection is retried for a few seconds before the viewer gives up on it.
  const said = await page4.waitForFunction(() => !document.getElementById('banner').hidden, null, { timeout: 20000 }).then(() => true, () => false);
  check(said, `with no server, the live page says so ("${await page4.textContent('#banner')}")`);
  check(errors4.length === 0, 'no page error in the live page');
  udp.close();
} catch (e) {
  failures.push(String(e && e.stack || e));
  console.log(`FAIL ${e && e.stack || e}`);
} finally {
  await browser.close();
  for (const v of views) v.proc.kill('SIGINT');
}
if (failures.length) {
  console.log(`${failures.length} check(s) failed; screenshots in ${outDir}`);
  process.exit(1);
}
console.log(`all checks passed; screenshots in ${outDir}`);
