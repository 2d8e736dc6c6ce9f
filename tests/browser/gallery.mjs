// The figures' gallery built from hostile scene names, in headless Chromium driven by
// playwright-core:
//   node gallery.mjs INDEX.html SCENES_FOLDER
// Every scene file NAME.toml of the folder must have its section, found by the fragment
// "#" + NAME percent-encoded (RFC 3986); its image must be NAME.png beside the page, loaded;
// every link of the section must lead, clicked, to the file it names: the scene file, and for
// an animation its frames' folder NAME/, NAME/sheet.png and the still NAME.png. No dialog may
// open and no script run, on loading the page or on any click.
import { chromium } from 'playwright-core';
import { existsSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [index, scenes] = process.argv.slice(2);
const out = dirname(index);
let failures = 0;
const check = (ok, what) => {
  if (!ok) {
    console.error('FAIL: ' + what);
    failures++;
  }
};
// As renderer/io/html.cpp's percent_encode: every byte but A-Z a-z 0-9 - . _ ~ as %XX.
const encode = s => encodeURIComponent(s).replace(/[!'()*]/g, c => '%' + c.charCodeAt(0).toString(16).toUpperCase());
// The file a file: URL names, or what else it is.
const fileOf = url => {
  try {
    return fileURLToPath(url);
  } catch {
    return 'not a local file: ' + url;  // another scheme, or a host (\\example.com\x read as //example.com/x)
  }
};
const names = readdirSync(scenes).filter(f => f.endsWith('.toml')).map(f => f.slice(0, -5));

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
try {
  const page = await browser.newPage({ acceptDownloads: true });
  const dialogs = [], errors = [], downloads = [];
  page.on('dialog', d => { dialogs.push(d.type() + ': ' + d.message()); d.dismiss().catch(() => {}); });
  page.on('pageerror', e => errors.push(e.message));
  page.on('download', d => downloads.push(d.url()));
  const home = pathToFileURL(index).href;
  await page.goto(home);
  check(await page.locator('script').count() === 0, 'the gallery holds a script element');
  check(await page.evaluate(() => [...document.querySelectorAll('*')].every(e => ![...e.attributes].some(a => a.name.startsWith('on')))),
        'an element of the gallery has an event handler attribute');
  check(await page.locator('section').count() === names.length, `${await page.locator('section').count()} sections for ${names.length} scenes`);

  let clicked = 0;
  for (const name of names) {
    // The section, by its id: the fragment "#" + the name percent-encoded finds it.
    await page.goto(home + '#' + encode(name));
    const section = page.locator('section:target');
    if (!(await section.count())) {
      check(false, `no section is the target of #${encode(name)} (${name})`);
      continue;
    }
    check((await section.locator('p.scene a').first().textContent()) === name + '.toml', `#${encode(name)} finds another scene's section`);
    const img = section.locator('img');
    check(fileOf(await img.evaluate(e => e.src)) === join(out, name + '.png'), `${name}: the image is ${await img.evaluate(e => e.src)}`);
    check(await img.evaluate(e => e.complete && e.naturalWidth > 0), `${name}: the image did not load`);

    const animation = existsSync(join(out, name));
    const expect = [[name + '.toml', join(scenes, name + '.toml')]];
    if (animation)
      expect.push(['the frames', join(out, name) + '/'], ['contact sheet', join(out, name, 'sheet.png')], ['still', join(out, name + '.png')]);
    const links = section.locator('p.scene a');
    check((await links.count()) === expect.length, `${name}: ${await links.count()} links, not ${expect.length}`);
    for (const [text, file] of expect) {
      await page.goto(home + '#' + encode(name));
      const link = page.locator('section:target p.scene a', { hasText: text }).first();
      const href = await link.evaluate(a => a.href);
      check(fileOf(href) === file, `${name}: '${text}' is ${href}, not ${file}`);
      check(existsSync(file), `${name}: '${text}' names ${file}, which is not there`);
      // Clicked, it leads to that file: a page of it, or (a .toml Chromium does not show) its download.
      const before = downloads.length;
      await link.click();
      await page.waitForLoadState('load');
      await page.waitForTimeout(200);  // a javascript: link's dialog, or a download, has come by now
      const reached = downloads.length > before ? downloads[downloads.length - 1] : page.url();
      check(fileOf(reached) === file, `${name}: '${text}' clicked led to ${reached}, not ${file}`);
      if (file.endsWith('.png'))
        check(await page.evaluate(() => { const i = document.querySelector('img'); return !!i && i.naturalWidth > 0; }),
              `${name}: '${text}' clicked shows no image`);
      clicked++;
    }
  }
  check(dialogs.length === 0, 'dialogs opened: ' + dialogs.join('; '));
  check(errors.length === 0, 'script errors: ' + errors.join('; '));
  console.log(`${names.length} figures, ${clicked} links clicked, ${dialogs.length} dialogs`);
} finally {
  await browser.close();
}
process.exit(failures ? 1 : 0);
