// Draws the home-screen PNG icons from web/app-icon.svg in the system's headless Chromium:
// `node scripts/make-icons.mjs`. Run it after changing the SVG and commit the PNGs (the
// build copies them; it never draws them).

import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

const root = path.resolve(import.meta.dirname, '..');
const svg = fs.readFileSync(path.join(root, 'web/app-icon.svg'), 'utf8');
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', args: ['--no-sandbox'] });
try {
  for (const size of [192, 512]) {
    const page = await browser.newPage({ viewport: { width: size, height: size } });
    await page.setContent(`<body style="margin:0">${svg.replace('<svg ', `<svg width="${size}" height="${size}" `)}</body>`);
    const out = path.join(root, `web/icon-${size}.png`);
    fs.writeFileSync(out, await page.screenshot({ clip: { x: 0, y: 0, width: size, height: size } }));
    console.log(`wrote ${path.relative(root, out)}`);
    await page.close();
  }
} finally {
  await browser.close();
}
