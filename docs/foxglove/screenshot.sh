#!/usr/bin/env bash
# docs/foxglove/screenshot.sh — screenshot of Foxglove Studio 1.48.0's 3D panel (real app, from the npm
# package @foxglove/studio-base@1.48.0, whose assets/index.js is a prebuilt UMD bundle of the whole
# app) showing an MCAP recording, in headless Debian Chromium with SwiftShader (software WebGL).
#
# usage: docs/foxglove/screenshot.sh REC.mcap OUT.png [SEEK_SECONDS=8] [LAYOUT_JSON=logs/foxglove-layout.json]
#        env: PORT=8765 WIDTH=1920 HEIGHT=1080 WAIT=30 (seconds to let the panels render after load)
#             WORK=/tmp/foxglove-shot (downloads and scratch files; served on 127.0.0.1 only)
# outputs: OUT.png (whole window), OUT-3d.png (3D panel only), OUT.console.log (browser console)
set -euo pipefail
MCAP=$(readlink -f "$1"); OUT=$(readlink -f -m "$2"); SEEK=${3:-8}
LAYOUT_SRC=$(readlink -f "${4:-$(dirname "$0")/../../logs/foxglove-layout.json}")
PORT=${PORT:-8765}; WIDTH=${WIDTH:-1920}; HEIGHT=${HEIGHT:-1080}; WAIT=${WAIT:-30}
W=${WORK:-/tmp/foxglove-shot}; mkdir -p "$W"/{pkgs,web/vendor,driver,run}; cd "$W"
NICE="nice -n 19"

# ---- 1. dependencies (idempotent) -------------------------------------------------------------
if [ ! -x /usr/bin/chromium ]; then $NICE apt-get update; $NICE apt-get install -y chromium; fi
if [ ! -f pkgs/sb/package/assets/index.js ]; then
  (cd pkgs && $NICE npm pack @foxglove/studio-base@1.48.0 react@17.0.2 react-dom@17.0.2 >/dev/null &&
   mkdir -p sb && tar xzf foxglove-studio-base-1.48.0.tgz -C sb)
fi
[ -f web/vendor/react.production.min.js ] || tar xzf pkgs/react-17.0.2.tgz -O package/umd/react.production.min.js > web/vendor/react.production.min.js
[ -f web/vendor/react-dom.production.min.js ] || tar xzf pkgs/react-dom-17.0.2.tgz -O package/umd/react-dom.production.min.js > web/vendor/react-dom.production.min.js
ln -sfn "$W/pkgs/sb/package/assets" web/assets
if [ ! -d driver/node_modules/puppeteer-core ]; then
  (cd driver && { [ -f package.json ] || npm init -y >/dev/null; } && PUPPETEER_SKIP_DOWNLOAD=1 $NICE npm install puppeteer-core@24.43.1)
fi
if [ ! -x venv/bin/python ]; then python3 -m venv venv && venv/bin/pip install -q mcap==1.6.0; fi

# ---- 2. the page, server and browser driver ----------------------------------------------------
cat > web/server.js <<'EOF'
// Minimal static server with HTTP Range support, bound to 127.0.0.1 only.
// usage: node server.js PORT MCAP_PATH LAYOUT_JSON [URDF_PATH]
const http = require("http"), fs = require("fs"), path = require("path");
const [port, mcapPath, layoutPath, urdfPath] = process.argv.slice(2);
const root = __dirname;
const types = { ".html": "text/html", ".js": "application/javascript", ".wasm": "application/wasm",
  ".json": "application/json", ".png": "image/png", ".ttf": "font/ttf", ".mcap": "application/octet-stream",
  ".urdf": "application/xml" };
function send(req, res, file) {
  fs.stat(file, (err, st) => {
    if (err || !st.isFile()) { res.writeHead(404); res.end("not found"); return; }
    const type = types[path.extname(file)] || "application/octet-stream";
    const range = req.headers.range;
    const base = { "Content-Type": type, "Accept-Ranges": "bytes", "Access-Control-Allow-Origin": "*",
      "Cache-Control": "no-store" };
    if (range) {
      const m = /bytes=(\d*)-(\d*)/.exec(range);
      let start = m[1] === "" ? st.size - Number(m[2]) : Number(m[1]);
      let end = m[1] === "" || m[2] === "" ? st.size - 1 : Math.min(Number(m[2]), st.size - 1);
      if (start > end || start >= st.size) { res.writeHead(416, { "Content-Range": `bytes */${st.size}` }); res.end(); return; }
      res.writeHead(206, { ...base, "Content-Range": `bytes ${start}-${end}/${st.size}`, "Content-Length": end - start + 1 });
      if (req.method === "HEAD") return res.end();
      fs.createReadStream(file, { start, end }).pipe(res);
    } else {
      res.writeHead(200, { ...base, "Content-Length": st.size });
      if (req.method === "HEAD") return res.end();
      fs.createReadStream(file).pipe(res);
    }
  });
}
http.createServer((req, res) => {
  const u = new URL(req.url, "http://127.0.0.1");
  let p = decodeURIComponent(u.pathname);
  if (p === "/" ) p = "/index.html";
  if (p.startsWith("/data/") && p.endsWith(".mcap")) return send(req, res, mcapPath);
  if (p === "/layout.json") return send(req, res, layoutPath);
  if (urdfPath && p.endsWith(".urdf")) return send(req, res, urdfPath);
  const f = path.join(root, path.normalize(p));
  if (!f.startsWith(root)) { res.writeHead(403); res.end(); return; }
  send(req, res, f);
}).listen(Number(port), "127.0.0.1", () => console.log(`listening on 127.0.0.1:${port}`));
EOF
cat > web/index.html <<'EOF'
<!doctype html>
<html>
<head>
<meta charset="utf-8">
<title>Foxglove Studio 1.48.0 (studio-base from npm)</title>
<style>html,body,#root{margin:0;height:100%;width:100%;}</style>
</head>
<body>
<div id="root"></div>
<script src="/vendor/react.production.min.js"></script>
<script src="/vendor/react-dom.production.min.js"></script>
<script>window["react"] = window.React; window["react-dom"] = window.ReactDOM;</script>
<script src="/assets/index.js"></script>
<script>
// Re-creation of packages/studio-web (WebRoot) from foxglove/studio v1.48.0 around the npm
// @foxglove/studio-base UMD bundle, which exports onto `self`.
(async function main() {
  const SB = self;
  // In-memory app configuration (studio-web uses LocalStorageAppConfiguration)
  const cfgValues = { colorScheme: "dark", "ui.open-dialog-startup": false, hideSignInPrompt: true,
    "telemetry.telemetryEnabled": false, "telemetry.crashReportingEnabled": false,
    launchPreference: "web", "updates.enabled": false };
  const listeners = new Map();
  const appConfiguration = {
    get: (k) => cfgValues[k],
    set: async (k, v) => { cfgValues[k] = v; for (const cb of listeners.get(k) ?? []) cb(v); },
    addChangeListener: (k, cb) => { if (!listeners.has(k)) listeners.set(k, new Set()); listeners.get(k).add(cb); },
    removeChangeListener: (k, cb) => { listeners.get(k)?.delete(cb); },
  };
  const layoutData = await (await fetch("/layout.json")).json();
  const now = new Date().toISOString();
  const store = new Map(); // namespace -> Map(id -> layout)
  const ns = (n) => { if (!store.has(n)) store.set(n, new Map()); return store.get(n); };
  ns("local").set("shot", { id: "shot", name: "foxglove-layout", permission: "CREATOR_WRITE",
    baseline: { data: layoutData, savedAt: now }, working: undefined, syncInfo: undefined });
  const layoutStorage = {
    list: async (n) => [...ns(n).values()],
    get: async (n, id) => ns(n).get(id),
    put: async (n, layout) => { ns(n).set(layout.id, layout); return layout; },
    delete: async (n, id) => { ns(n).delete(id); },
    migrateUnnamespacedLayouts: async () => {},
    importLayouts: async () => {},
  };
  SB.installDevtoolsFormatters();
  SB.overwriteFetch();
  await SB.waitForFonts();
  await SB.initI18n();
  const dataSources = [
    new SB.McapLocalDataSourceFactory(),
    new SB.RemoteDataSourceFactory(),
  ];
  const extensionLoaders = [new SB.IdbExtensionLoader("org"), new SB.IdbExtensionLoader("local")];
  ReactDOM.render(
    React.createElement(SB.App, {
      enableLaunchPreferenceScreen: false,
      deepLinks: [window.location.href],
      dataSources, appConfiguration, layoutStorage, extensionLoaders,
      enableGlobalCss: true,
    }),
    document.getElementById("root"));
  window.__appRendered = true;
})().catch((e) => { console.error("main failed", e); document.body.insertAdjacentText("afterbegin", "main failed: " + e); });
</script>
</body>
</html>
EOF
cat > driver/shoot.js <<'EOF'
// usage: node shoot.js URL OUT.png [waitSeconds] [width] [height]
const puppeteer = require("puppeteer-core");
const fs = require("fs");
const [url, out, waitS = "45", w = "1600", h = "900"] = process.argv.slice(2);
(async () => {
  const browser = await puppeteer.launch({
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
      "--ignore-gpu-blocklist", "--enable-webgl", `--window-size=${w},${h}`,
      "--no-first-run", "--no-default-browser-check", "--disable-extensions"],
    defaultViewport: { width: Number(w), height: Number(h) },
  });
  const page = await browser.newPage();
  const log = fs.createWriteStream(out.replace(/\.png$/, ".console.log"));
  // Pages keep logging while the browser closes: nothing is written once the log is ended.
  let ended = false;
  const note = (text) => { if (!ended) log.write(text); };
  page.on("console", (m) => note(`[${m.type()}] ${m.text().slice(0, 2000)}\n`));
  page.on("pageerror", (e) => note(`[pageerror] ${e.stack || e}\n`));
  page.on("response", (r) => { if (r.status() >= 400) note(`[http ${r.status()}] ${r.url().slice(0, 200)}\n`); });
  page.on("requestfailed", (r) => note(`[requestfailed] ${r.url().slice(0, 200)} ${r.failure()?.errorText}\n`));
  await page.goto(url, { waitUntil: "load", timeout: 120000 });
  const t0 = Date.now();
  // wait for a canvas (3D panel) then for the given time
  try { await page.waitForSelector("canvas", { timeout: 120000 }); log.write(`[shoot] canvas after ${(Date.now()-t0)/1000}s\n`); }
  catch (e) { log.write(`[shoot] no canvas: ${e}\n`); }
  await new Promise((r) => setTimeout(r, Number(waitS) * 1000));
  // dismiss the one-time "Open settings to configure topics and layers" hint if present
  await page.evaluate(() => {
    for (const b of document.querySelectorAll("button")) {
      const tip = b.closest("[role=tooltip], .MuiTooltip-popper, .MuiPopper-root");
      if (tip && /Open settings/.test(tip.textContent || "")) { b.click(); }
    }
  });
  await new Promise((r) => setTimeout(r, 1500));
  await page.screenshot({ path: out });
  // 3D panel only: the largest canvas on the page plus its panel toolbar
  const box = await page.evaluate(() => {
    let best; for (const c of document.querySelectorAll("canvas")) {
      const r = c.getBoundingClientRect(); if (!best || r.width * r.height > best.width * best.height) best = r; }
    return best && { x: best.x, y: Math.max(0, best.y - 28), width: best.width, height: best.height + Math.min(28, best.y) };
  });
  if (box) await page.screenshot({ path: out.replace(/\.png$/, "-3d.png"), clip: box });
  note(`[shoot] screenshot ${out}\n`);
  ended = true;
  log.end();
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
EOF

# ---- 3. derived layout + URDF + seek time -----------------------------------------------------
# Foxglove 1.48 (web) cannot load a URDF layer from "filePath", so the layer is switched to
# sourceType "url" served from the recording (attachment *.urdf, else the /robot_description
# message). 1.48 names the Log panel "RosOut", so "Log!…" panels are renamed to "RosOut!…".
# Nothing else in the layout is touched; the original file is only read.
TIME=$(venv/bin/python - "$MCAP" "$LAYOUT_SRC" "$SEEK" "$PORT" <<'EOF'
import json, sys, datetime
from mcap.reader import make_reader
mcap_path, layout_src, seek, port = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
urdf = None
with open(mcap_path, "rb") as f:
    r = make_reader(f)
    start = r.get_summary().statistics.message_start_time
    for a in r.iter_attachments():
        if a.name.endswith(".urdf"):
            urdf = a.data; break
if urdf is None:
    with open(mcap_path, "rb") as f:
        for _, _, m in make_reader(f).iter_messages(topics=["/robot_description"]):
            d = m.data; i = 1; n = 0; s = 0          # protobuf field 1 (string data)
            while True:
                b = d[i]; n |= (b & 0x7F) << s; s += 7; i += 1
                if b < 0x80: break
            urdf = d[i:i + n]; break
if urdf is not None:
    open("run/robot.urdf", "wb").write(urdf)
L = json.load(open(layout_src))
def rename(node):
    if isinstance(node, str): return "RosOut!" + node[4:] if node.startswith("Log!") else node
    if isinstance(node, dict): return {k: rename(v) if k in ("first", "second") else v for k, v in node.items()}
    return node
L["configById"] = {("RosOut!" + k[4:] if k.startswith("Log!") else k): v for k, v in L["configById"].items()}
L["layout"] = rename(L["layout"])
for cfg in L["configById"].values():
    for lay in (cfg.get("layers") or {}).values():
        if lay.get("layerId") == "foxglove.Urdf" and lay.get("sourceType") == "filePath" and urdf is not None:
            lay["sourceType"] = "url"; lay["url"] = f"http://127.0.0.1:{port}/robot/" + lay.get("filePath", "robot.urdf")
json.dump(L, open("run/layout.json", "w"), indent=2)
t = start + int(seek * 1e9)
dt = datetime.datetime.fromtimestamp(t // 10**9, datetime.timezone.utc)
print(dt.strftime("%Y-%m-%dT%H:%M:%S") + ".%09dZ" % (t % 10**9))
EOF
)

# ---- 4. serve on 127.0.0.1 only, load, seek, screenshot -----------------------------------------
URDF_ARG=""; [ -f run/robot.urdf ] && URDF_ARG="$W/run/robot.urdf"
node web/server.js "$PORT" "$MCAP" "$W/run/layout.json" $URDF_ARG > run/server.log 2>&1 &
SERVER_PID=$!
trap 'kill $SERVER_PID 2>/dev/null || true' EXIT
for i in $(seq 50); do curl -sf -o /dev/null "http://127.0.0.1:$PORT/index.html" && break; sleep 0.2; done
enc() { python3 -c 'import sys,urllib.parse; print(urllib.parse.quote(sys.argv[1], safe=""))' "$1"; }
URL="http://127.0.0.1:$PORT/?ds=remote-file&ds.url=$(enc "http://127.0.0.1:$PORT/data/$(basename "$MCAP")")&layoutId=shot&time=$(enc "$TIME")"
echo "opening $URL"
$NICE node driver/shoot.js "$URL" "$OUT" "$WAIT" "$WIDTH" "$HEIGHT"
echo "wrote $OUT and ${OUT%.png}-3d.png (console: ${OUT%.png}.console.log)"
