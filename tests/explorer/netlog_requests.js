// Lists the network requests a page made, from a Chromium NetLog (--log-net-log): the URL
// requests whose network isolation key is the page's file:// site, i.e. the ones the page
// itself started, not the browser's own background traffic (update checks and the like).
// Prints one URL per line; file: and data: URLs are not network requests and are left out.
//   node netlog_requests.js netlog.json
'use strict';
const fs = require('fs');

const file = process.argv[2];
if (!file) {
  process.stderr.write('usage: node netlog_requests.js NETLOG.json\n');
  process.exit(2);
}
let text = fs.readFileSync(file, 'utf8').trim();
// A log cut short when the browser exits lacks its closing brackets.
if (!text.endsWith('}')) text = text.replace(/,\s*$/, '') + ']}';
let log;
try {
  log = JSON.parse(text);
} catch (e) {
  process.stderr.write(file + ': not a NetLog JSON file (' + e.message + ')\n');
  process.exit(2);
}
const urls = new Set();
for (const e of log.events || []) {
  const p = e.params || {};
  if (typeof p.url !== 'string' || typeof p.network_isolation_key !== 'string') continue;
  if (!p.network_isolation_key.includes('file://')) continue;
  if (/^(file|data|blob):/.test(p.url)) continue;
  urls.add(p.url);
}
for (const u of urls) process.stdout.write(u + '\n');
