// The lab in a real browser: load the page, pick Browser, change the
// trail, check the weave speed shown against `whipple analyze` of the
// edited file, load a bad file and see its error, run every figure, take
// screenshots, and see no console error. Run by .ci/run:
//
//   WHIPPLE_BIN=target/debug/whipple node whipple/tests/lab/lab.test.mjs
//
// Screenshots go to $SCREENSHOTS (default whipple/tests/lab/screenshots).
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdirSync, mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { WHIPPLE, analyses, analyzedCount, browser, startLab } from "./common.mjs";

const shots = process.env.SCREENSHOTS || new URL("./screenshots/", import.meta.url).pathname;
mkdirSync(shots, { recursive: true });
const scratch = mkdtempSync(join(tmpdir(), "whipple-lab-"));

const lab = await startLab();
const chrome = await browser();
const problems = [];
try {
  const page = await chrome.newPage({ viewport: { width: 1280, height: 1000 } });
  page.on("console", (m) => { if (m.type() === "error") problems.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => problems.push(`request failed: ${r.url()}`));
  await page.goto(lab.url);
  await analyses(page, 1);
  const benchmark = await page.textContent("#weave-speed");
  assert.equal(benchmark, "4.292383", "the benchmark's v_w on the first page");

  // Pick Browser.
  let n = await analyzedCount(page);
  await page.selectOption("#bicycle", { label: "Browser" });
  await analyses(page, n + 1);
  const browserWeave = Number(await page.getAttribute("#weave-speed", "data-value"));

  // Change the trail, as a user types it.
  n = await analyzedCount(page);
  await page.fill('input[aria-label="c"]', "0.1");
  await analyses(page, n + 1);
  const shown = await page.getAttribute("#weave-speed", "data-value");
  assert.notEqual(Number(shown), browserWeave, "the trail moved the weave speed");

  // The edited file, as the page downloads it, through the command.
  const download = page.waitForEvent("download");
  await page.click("#download-text");
  const file = join(scratch, "Browser-edited.txt");
  await (await download).saveAs(file);
  const report = JSON.parse(execFileSync(WHIPPLE, ["analyze", file, "--json"], { encoding: "utf8" }));
  assert.equal(Number(shown), report.weave_speed, `the page's v_w ${shown} is the command's ${report.weave_speed}`);
  await page.screenshot({ path: join(shots, "lab-top.png") });
  console.log(`Browser with c = 0.1 m: v_w = ${shown} m/s on the page and from \`whipple analyze\``);

  // A slider: the figure follows.
  n = await analyzedCount(page);
  const slider = page.locator('input[aria-label="lam slider"]');
  await slider.evaluate((s) => { s.value = String(Number(s.value) * 0.8); s.dispatchEvent(new Event("input")); });
  await analyses(page, n + 1);

  // The other figures.
  for (const [button, svg, error] of [["#simulate", "#figure4", "#simulate-error"], ["#handling", "#handling-diagram", "#handling-error"], ["#tornado", "#tornado-chart", "#tornado-error"]]) {
    await page.click(button);
    await page.waitForFunction((id) => document.querySelector(id).querySelectorAll("path, rect").length > 3, svg, { timeout: 20000 });
    assert.equal(await page.textContent(error), "", `${button}: ${await page.textContent(error)}`);
  }
  await page.screenshot({ path: join(shots, "lab.png"), fullPage: true });

  // A bad file: its error beside the field, naming the file and the rule.
  const bad = (await page.evaluate(async () => (await (await fetch("/api/file", {
    method: "POST", headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ bicycle: { model: "whipple", parameters: { ...window.lab.set.parameters } }, format: "text" }),
  })).json()).text)).replace(/^w = .*$/m, "w = -1.0");
  await page.setInputFiles("#file", { name: "bad-bike.txt", mimeType: "text/plain", buffer: Buffer.from(bad) });
  await page.waitForFunction(() => document.querySelector("#file-error").textContent.length > 0, null, { timeout: 20000 });
  const message = await page.textContent("#file-error");
  assert.match(message, /^bad-bike\.txt:\d+: w: the wheelbase must be positive/, message);
  console.log(`a bad file: ${message}`);
  await page.screenshot({ path: join(shots, "lab-bad-file.png") });

  // A bad value typed in: the error names the parameter and its row turns red.
  n = await analyzedCount(page);
  await page.fill('input[aria-label="mB"]', "-5");
  await page.waitForFunction(() => document.querySelector("#analysis-error").textContent.includes("mB"), null, { timeout: 20000 });
  assert.equal(await page.getAttribute('tr[data-name="mB"]', "class"), "bad");

  // Offline: every asset came from the binary (no request elsewhere).
  const { hosts, here } = await page.evaluate(() => ({
    hosts: performance.getEntriesByType("resource").map((e) => new URL(e.name).host),
    here: location.host,
  }));
  assert.ok(hosts.length > 0 && hosts.every((h) => h === here), hosts.join(" "));
  // Chromium logs every 4xx answer to a fetch as a console error: the two
  // refusals asked for above (the bad file, the negative mass) are the
  // only ones allowed.
  const refused = "console: Failed to load resource: the server responded with a status of 400 (Bad Request)";
  assert.equal(problems.filter((p) => p === refused).length, 2, problems.join("\n"));
  assert.deepEqual(problems.filter((p) => p !== refused), [], problems.join("\n"));
  console.log(`screenshots in ${shots}; no console errors`);
} finally {
  await chrome.close();
  lab.child.kill();
}
writeFileSync(join(scratch, "done"), "");
