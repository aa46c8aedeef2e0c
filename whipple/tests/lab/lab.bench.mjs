// The lab's responsiveness, each figure beside an anchor measured in the
// same run (bench/README: ratios hold on a shared machine):
//
//   WHIPPLE_BIN=path/to/release/whipple node whipple/tests/lab/lab.bench.mjs
//
// 1. The API call alone: POST /api/analyze of the benchmark at 1001
//    speeds from Node on loopback, in the columns the page asks for and
//    in the command's points, beside GET /style.css (the server's floor:
//    routing and one small static answer) and a refused POST (a POST's
//    floor: Node's client sends a body).
// 2. A parameter change to a redrawn Figure 3 (1001 speeds) in headless
//    Chromium: a slider's input event to the next frame after the figure
//    is drawn, beside the drawing alone.
// 3. A load test: 100 concurrent clients, 20 analyses each, bounded in
//    count: throughput, p50 and p99 latency, errors.
import { analyses, analyzedCount, browser, startLab } from "./common.mjs";

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };

const lab = await startLab();
const bicycles = await (await fetch(`${lab.url}api/bicycles`)).json();
const request = { bicycle: bicycles[0], speeds: { from: 0, to: 10, count: 1001 } };
const columns = JSON.stringify({ ...request, sweep: "columns" });
const points = JSON.stringify(request);
/// One analysis: resolves with the server's own time for it (its
/// Server-Timing header: the analysis and its JSON), having read the whole
/// answer (not parsed: the client's JSON parsing is not the server's).
const analyze = async (body = columns) => {
  const r = await fetch(`${lab.url}api/analyze`, { method: "POST", headers: { "Content-Type": "application/json" }, body });
  if (!r.ok) throw new Error(`status ${r.status}`);
  const bytes = (await r.arrayBuffer()).byteLength;
  return { server: Number(/dur=([0-9.]+)/.exec(r.headers.get("server-timing"))[1]), bytes };
};
const time = async (f) => { const t = performance.now(); await f(); return performance.now() - t; };

// 1. The API call.
for (let i = 0; i < 20; i++) { await analyze(columns); await analyze(points); }
const api = { columns: [], points: [] }, server = { columns: [], points: [] }, bytes = {}, floor = [], postFloor = [];
for (let i = 0; i < 200; i++) {
  for (const [form, body] of [["columns", columns], ["points", points]]) {
    const t = performance.now();
    const answer = await analyze(body);
    api[form].push(performance.now() - t);
    server[form].push(answer.server);
    bytes[form] = answer.bytes;
  }
  floor.push(await time(async () => (await fetch(`${lab.url}style.css`)).text()));
  postFloor.push(await time(async () => {
    const r = await fetch(`${lab.url}api/analyze`, { method: "POST", headers: { "Content-Type": "application/json" }, body: "{}" });
    if (r.ok) throw new Error("an empty analysis request was accepted");
    await r.arrayBuffer();
  }));
}
for (const form of ["columns", "points"]) {
  const note = form === "columns" ? "(the page's)" : "(the command's)";
  console.log(`API: /api/analyze, 1001 speeds, sweep as ${form} ${note}, ${(bytes[form] / 1000).toFixed(0)} kB   round trip ${median(api[form]).toFixed(2)} ms   server's work (Server-Timing) ${median(server[form]).toFixed(2)} ms`);
}
console.log(`API: anchor GET /style.css ${median(floor).toFixed(2)} ms   ratio (columns) ${(median(api.columns) / median(floor)).toFixed(1)}x   target ≤ 2 ms`);
console.log(`API: a POST's floor, /api/analyze refusing "{}" (Node's client sending a body, the server's routing and refusal) ${median(postFloor).toFixed(2)} ms`);

// 2. A parameter change to a redrawn Figure 3.
const chrome = await browser();
try {
  const page = await chrome.newPage({ viewport: { width: 1280, height: 1000 } });
  await page.goto(lab.url);
  await analyses(page, 1);
  const measured = await page.evaluate(async () => {
    const slider = document.querySelector('input[aria-label="c slider"]');
    const frame = () => new Promise((r) => requestAnimationFrame(() => r()));
    const analysed = (n) => new Promise((resolve) => {
      const check = () => (Number(document.body.dataset.analyzed) >= n ? resolve() : setTimeout(check, 0));
      check();
    });
    const changes = [], draws = [];
    const base = Number(slider.value);
    for (let i = 0; i < 60; i++) {
      const n = Number(document.body.dataset.analyzed) + 1;
      const t0 = performance.now();
      slider.value = String(base * (0.8 + 0.4 * ((i * 7) % 60) / 60));
      slider.dispatchEvent(new Event("input"));
      await analysed(n);
      await frame();
      changes.push(performance.now() - t0);
      const t1 = performance.now();
      window.lab.redraw();
      await frame();
      draws.push(performance.now() - t1);
    }
    return { changes: changes.slice(10), draws: draws.slice(10) };
  });
  console.log(`page: a slider change to a redrawn Figure 3   ${median(measured.changes).toFixed(1)} ms (p90 ${quantile(measured.changes, 0.9).toFixed(1)} ms)   anchor the redraw alone ${median(measured.draws).toFixed(1)} ms   target ≤ 50 ms`);
} finally {
  await chrome.close();
}

// 3. 100 concurrent clients.
const clients = 100, each = 20;
const latencies = [];
let errors = 0;
const t0 = performance.now();
await Promise.all(Array.from({ length: clients }, async () => {
  for (let i = 0; i < each; i++) {
    try { latencies.push(await time(analyze)); } catch { errors += 1; }
  }
}));
const seconds = (performance.now() - t0) / 1000;
console.log(`load: ${clients} clients x ${each} analyses   ${(clients * each / seconds).toFixed(0)} requests/s   p50 ${median(latencies).toFixed(1)} ms   p99 ${quantile(latencies, 0.99).toFixed(1)} ms   errors ${errors}`);
lab.child.kill();
if (errors > 0) process.exit(1);
