// Screenshot of the official Rerun web viewer showing a recording, in
// headless Chromium (Debian's chromium, driven by playwright-core).
// Usage: node scripts/screenshot.mjs URL OUT.png [WAIT_SECONDS]
import { chromium } from 'playwright-core';

const [url, out, wait = '45'] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: [
    '--no-sandbox', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--ignore-gpu-blocklist',
  ],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 900 } });
await page.goto(url);
// Software rendering: the viewer needs a while to load and draw.
await page.waitForTimeout(Number(wait) * 1000);
await page.screenshot({ path: out });
await browser.close();
