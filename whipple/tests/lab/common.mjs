// What the lab's browser test and benchmark share: `whipple lab` started
// on a free port, and Debian's Chromium driven by playwright-core.
import { spawn } from "node:child_process";
import { chromium } from "playwright-core";

export const WHIPPLE = process.env.WHIPPLE_BIN || "whipple";
export const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";

/// Starts `whipple lab --port 0 ARGS…` and resolves with its address and
/// the child, once it has printed where it listens.
export function startLab(args = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(WHIPPLE, ["lab", "--port", "0", ...args], { stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    let err = "";
    const timer = setTimeout(() => reject(new Error(`whipple lab did not start in 20 s:\n${out}${err}`)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/http:\/\/[0-9.:]+\//);
      if (m) {
        clearTimeout(timer);
        resolve({ url: m[0], child, stderr: () => err });
      }
    });
    child.stderr.on("data", (d) => { err += d; });
    child.on("exit", (code) => {
      clearTimeout(timer);
      reject(new Error(`whipple lab exited with ${code}:\n${out}${err}`));
    });
  });
}

export async function browser() {
  return chromium.launch({
    executablePath: CHROMIUM,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
      "--disable-quic", "--no-first-run", "--disable-component-update", "--disable-sync"],
  });
}

/// Resolves once the page has finished `count` analyses in all.
export async function analyses(page, count) {
  await page.waitForFunction((n) => Number(document.body.dataset.analyzed || 0) >= n, count, { timeout: 20000 });
}

export async function analyzedCount(page) {
  return page.evaluate(() => Number(document.body.dataset.analyzed || 0));
}
