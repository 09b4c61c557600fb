// grasp teach end to end in a real browser: Debian's chromium, headless with WebGL (SwiftShader),
// driven by puppeteer-core. The command serves a real capture (data/captures); the script
// names the object, captures the view, places the hand with real mouse drags of the gizmo and
// key presses, reads the fit check's verdict off the page, records three demonstrations (one
// undone and recorded again), reloads the page and opens a second tab (the same session), and
// checks that a second `grasp teach` on the folder is refused. After the command stops, the
// folder holds the view and the three demonstrations with the poses the page showed.
//
// usage: node teach_test.mjs GRASP_TOOL CAPTURE_DIR WORK_DIR [SCREENSHOT.png]
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import puppeteer from 'puppeteer-core';

const [tool, capture, work, screenshot] = process.argv.slice(2);
const CHROMIUM = process.env.GRASP_CHROMIUM || '/usr/bin/chromium';
const dataset = path.join(work, 'taught');
const failures = [];
const fail = (m) => { console.log('FAIL: ' + m); failures.push(m); };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// `grasp teach` on a free loopback port: its URL from its first line.
function startTeach(folder) {
  const child = spawn(tool, ['teach', '--dataset', folder, '--capture', capture], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '', err = '';
  child.stdout.on('data', (d) => { out += d; });
  child.stderr.on('data', (d) => { err += d; });
  const url = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('grasp teach printed no URL in 30 s: ' + err)), 30000);
    child.stdout.on('data', () => {
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve(m[0]); }
    });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`grasp teach exited ${code}: ${err}`)); });
  });
  return { child, url, log: () => err };
}

async function fitText(page, after) {
  // The verdict of the latest placement (its sequence number beyond `after`).
  await page.waitForFunction((n) => Number(document.getElementById('fit').dataset.seq || 0) > n, { timeout: 20000 }, after);
  return page.$eval('#fit', (e) => ({ text: e.textContent, cls: e.className, seq: Number(e.dataset.seq) }));
}

async function shownPose(page) {
  return page.$eval('#pose', (e) => JSON.parse(e.dataset.pose));
}

// Drags the gizmo's `axis` arrow by (dx, dy) CSS pixels with the mouse, in steps.
async function drag(page, axis, dx, dy) {
  const at = await page.evaluate((a) => window.teach.handleOnScreen(a), axis);
  await page.mouse.move(at.x, at.y);
  await sleep(100);  // the gizmo sees the pointer hover its handle
  await page.mouse.down();
  for (let k = 1; k <= 10; ++k) await page.mouse.move(at.x + (dx * k) / 10, at.y + (dy * k) / 10);
  await page.mouse.up();
}

async function main() {
  fs.mkdirSync(work, { recursive: true });
  const teach = startTeach(dataset);
  const url = await teach.url;
  if (!url.startsWith('http://127.0.0.1:')) fail('the page is served on ' + url + ', not loopback');
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless=new', '--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1280,800'],
    defaultViewport: { width: 1280, height: 800 },
  });
  try {
    const page = await browser.newPage();
    const offHost = [];
    page.on('request', (r) => { if (!r.url().startsWith(url)) offHost.push(r.url()); });
    page.on('pageerror', (e) => fail('page error: ' + e.message));
    await page.goto(url);
    await page.waitForFunction(() => window.teach && window.teach.ready, { timeout: 30000 });
    const webgl = await page.evaluate(() => !!document.createElement('canvas').getContext('webgl2'));
    if (!webgl) fail('no WebGL 2 in the browser');

    // 1. The view: name it and capture it (real clicks and typing).
    await page.click('#class', { clickCount: 3 });
    await page.keyboard.type('025_mug');
    await page.click('#alpha', { clickCount: 3 });
    await page.keyboard.type('0');
    await page.click('#capture');
    await page.waitForFunction(() => window.teach.state().captured, { timeout: 10000 });

    // 2. Three placements, each by mouse and keyboard, each judged and recorded.
    const recorded = [];
    let seq = (await fitText(page, 0)).seq;
    const start = await shownPose(page);
    await page.click('#view canvas', { offset: { x: 5, y: 5 } });  // focus off the inputs
    const placements = [
      async () => { // turned 90° about the approach (the plates across the mug's handle), 1 cm lower
        for (let k = 0; k < 18; ++k) await page.keyboard.press(']');
        for (let k = 0; k < 2; ++k) await page.keyboard.press('PageDown');
      },
      async () => { // dragged along x by the gizmo's X arrow: a plate comes down on the mug
        await drag(page, 'X', 60, 0);
      },
      async () => { // dragged back, and tilted 10° about the closing axis
        await drag(page, 'X', -60, 0);
        for (let k = 0; k < 2; ++k) await page.keyboard.press(',');
      },
    ];
    const verdicts = [];
    for (let i = 0; i < placements.length; ++i) {
      const before = await shownPose(page);
      await placements[i]();
      const fit = await fitText(page, seq);
      seq = fit.seq;
      const pose = await shownPose(page);
      const moved = Math.max(...pose.map((v, k) => Math.abs(v - before[k])));
      if (moved < 0.005) fail(`placement ${i + 1} did not move the hand (${moved})`);
      if (!/fits|does not fit|no object/.test(fit.text)) fail(`placement ${i + 1}: no verdict on the page: ${fit.text}`);
      console.log(`placement ${i + 1}: ${fit.text}`);
      verdicts.push(fit.cls);
      if (i === 2 && screenshot) await page.screenshot({ path: screenshot });
      await page.keyboard.press('Enter');
      await page.waitForFunction((n) => window.teach.state().demonstrations === n, { timeout: 10000 }, i + 1);
      recorded.push(pose);
      if (i === 1) {  // undone and recorded again: the folder keeps one
        await page.click('#undo');
        await page.waitForFunction(() => window.teach.state().demonstrations === 1, { timeout: 10000 });
        await page.click('#record');
        await page.waitForFunction(() => window.teach.state().demonstrations === 2, { timeout: 10000 });
      }
    }
    if (Math.max(...start.map((v, k) => Math.abs(v - recorded[2][k]))) < 0.005) fail('the hand never left its start');
    // The fit check told the placements apart: some fit, some do not.
    if (!verdicts.includes('fits') || !verdicts.includes('misses')) fail('the fit check said ' + verdicts + ' of every placement');

    // 3. A reload and a second tab show the same session.
    await page.reload();
    await page.waitForFunction(() => window.teach && window.teach.ready, { timeout: 30000 });
    const afterReload = await page.evaluate(() => window.teach.state());
    if (afterReload.demonstrations !== 3 || !afterReload.captured || afterReload.current_poses.length !== 3)
      fail('after a reload: ' + JSON.stringify({ d: afterReload.demonstrations, c: afterReload.captured }));
    const tab = await browser.newPage();
    await tab.goto(url);
    await tab.waitForFunction(() => window.teach && window.teach.ready, { timeout: 30000 });
    const rows = await tab.$$eval('#views tbody tr', (r) => r.map((x) => x.textContent));
    if (rows.length !== 1 || !rows[0].includes('025_mug') || !rows[0].endsWith('3')) fail('the second tab lists ' + rows);
    await tab.click('#save');
    await tab.waitForFunction(() => document.getElementById('message').textContent.startsWith('on disk'), { timeout: 10000 });
    if (offHost.length) fail('the page loaded from another host: ' + offHost.join(', '));

    // 4. A second grasp teach on the folder is refused by the session's lock.
    const second = spawnSync(tool, ['teach', '--dataset', dataset, '--capture', capture], { encoding: 'utf8', timeout: 30000 });
    if (second.status === 0 || !/being taught/.test(second.stderr)) fail('a second grasp teach: ' + second.status + ' ' + second.stderr);

    // 5. Stopped, the folder holds the view and the poses the page showed.
    teach.child.kill('SIGINT');
    const code = await new Promise((r) => teach.child.on('exit', r));
    if (code !== 0) fail('grasp teach exited ' + code + ': ' + teach.log());
    const index = JSON.parse(fs.readFileSync(path.join(dataset, 'dataset.json'), 'utf8'));
    if (index.views.length !== 1 || index.views[0].class !== '025_mug' || index.views[0].alpha !== 0)
      fail('views on disk: ' + JSON.stringify(index.views));
    if (index.demonstrations.length !== 3) fail(index.demonstrations.length + ' demonstrations on disk');
    index.demonstrations.forEach((d, i) => {
      const err = Math.max(...d.pose.map((v, k) => Math.abs(v - recorded[i][k])));
      if (err > 1e-12) fail(`demonstration ${i}: on disk ${err} from the pose the page showed`);
      if (d.class !== '025_mug' || d.reference !== 'view') fail(`demonstration ${i}: ${d.class}, ${d.reference}`);
    });
  } finally {
    await browser.close();
    if (teach.child.exitCode === null) teach.child.kill('SIGKILL');
  }
  if (failures.length) {
    console.log(`${failures.length} check(s) failed`);
    process.exit(1);
  }
  console.log('PASS');
}

main().catch((e) => { console.log('FAIL: ' + (e.stack || e)); process.exit(1); });
