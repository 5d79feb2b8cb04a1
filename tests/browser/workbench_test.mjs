// The real-browser test of `pushgrasp serve` (ctest Serve.Browser, label slow): headless Chromium
// (/usr/bin/chromium) driven over the DevTools protocol by puppeteer-core. It starts the server on a
// free loopback port, uploads a DXF drawing, waits for the candidate map, clicks a candidate and checks
// the live quality against `pushgrasp evaluate` on the same grasp, seed and samples, moves a slider
// and sees the quality change, runs plan and downloads plan.json and report.html, runs a sensing study
// of two sensors and reads its recommendation, checks a field's unit and range, and submits bad values
// and sees the messages next to their fields. Screenshots go to --out (the build folder).
//
//   node tests/browser/workbench_test.mjs --pushgrasp build/bin/pushgrasp --source . --out build/browser
import { execFileSync, spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import readline from "node:readline";

// Installed by scripts/install-deps.sh (npm ci in tests/browser, pinned by its package-lock.json).
const puppeteer = await import("puppeteer-core").then((m) => m.default, () => {
  console.error("workbench_test.mjs: puppeteer-core is not installed; run scripts/install-deps.sh (npm ci in tests/browser)");
  process.exit(1);
});

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith("--") ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
for (const required of ["pushgrasp", "source", "out"])
  if (!args[required]) throw new Error(`usage: workbench_test.mjs --pushgrasp BIN --source DIR --out DIR (missing --${required})`);
const out = path.resolve(args.out);
fs.rmSync(out, { recursive: true, force: true });
fs.mkdirSync(out, { recursive: true });
const fixture = path.join(args.source, "tests/fixtures/cad/tape_dispenser.dxf");

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}

// The server, on a port the system picks; its first line says which.
const server = spawn(args.pushgrasp, ["serve", "--port", "0", "--threads", "2"], { stdio: ["ignore", "pipe", "inherit"] });
const exited = new Promise((resolve) => server.on("exit", (code, signal) => resolve({ code, signal })));
const url = await new Promise((resolve, reject) => {
  readline.createInterface({ input: server.stdout }).once("line", (line) => {
    const match = line.match(/http:\/\/127\.0\.0\.1:\d+\//);
    match ? resolve(match[0]) : reject(new Error(`unexpected first line: ${line}`));
  });
  server.on("exit", () => reject(new Error("pushgrasp serve exited before it listened")));
});
console.log(`server at ${url}`);

const browser = await puppeteer.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
});
try {
  const page = await browser.newPage();
  page.setDefaultTimeout(60000);
  await page.setViewport({ width: 1400, height: 1000 });
  page.on("pageerror", (e) => check(false, `no script error on the page (${e.message})`));
  const cdp = await page.createCDPSession();
  await cdp.send("Browser.setDownloadBehavior", { behavior: "allow", downloadPath: out });
  const shot = (name) => page.screenshot({ path: path.join(out, `${name}.png`) });
  const download = async (selector, name) => {
    fs.rmSync(path.join(out, name), { force: true });
    await page.click(selector);
    for (let i = 0; i < 200 && !fs.existsSync(path.join(out, name)); i++) await new Promise((r) => setTimeout(r, 50));
    check(fs.existsSync(path.join(out, name)), `${name} downloaded`);
    return fs.existsSync(path.join(out, name)) ? fs.readFileSync(path.join(out, name), "utf8") : "";
  };
  const setField = async (key, value) => {
    await page.$eval(`#settings input[name="${key}"]`, (input, v) => {
      input.value = v;
      input.dispatchEvent(new Event("change"));
    }, value);
  };

  await page.goto(url);
  await page.waitForSelector("body[data-ready=yes]");
  // Small budgets keep the test short; each is checked by the server as --set would be.
  for (const [key, value] of [["planner.budget", "1500"], ["refine.max_evaluations", "6"], ["refine.samples", "200"],
    ["plan.robustness_samples", "200"]]) {
    await setField(key, value);
    await page.waitForFunction((k) => document.querySelector(`#settings tr.edited input[name="${k}"]`) ||
      document.querySelector(`#settings [data-error-for="${k}"]`).textContent !== "", {}, key);
    const refused = await page.$eval(`#settings [data-error-for="${key}"]`, (e) => e.textContent);
    check(refused === "", `${key}=${value} is taken${refused ? ` (${refused})` : ""}`);
  }

  // The form shows each key's unit and declared range (from its one declaration).
  const positionRow = await page.$eval('#settings input[name="uncertainty.position_std"]', (input) =>
    ({ unit: input.parentElement.querySelector(".unit")?.textContent, range: input.parentElement.querySelector(".range").textContent,
      min: input.min, title: input.title }));
  check(positionRow.unit === "mm" && positionRow.range === ">= 0" && positionRow.min === "0" && positionRow.title.includes("across the closing axis"),
    `uncertainty.position_std shows its unit ${positionRow.unit}, range ${positionRow.range} and doc`);

  // Upload the drawing: the page opens it and ranks its candidates.
  const input = await page.$("#file-input");
  await input.uploadFile(fixture);
  await page.waitForFunction(() => document.querySelector("#opened").textContent.startsWith("tape_dispenser.dxf"));
  await page.waitForFunction(() => document.querySelector("#rank-state").textContent.startsWith("done"));
  const coloured = await page.$$eval("line.candidate", (lines) => lines.filter((l) => l.getAttribute("stroke") !== "#b8b8b8").length);
  const all = await page.$$eval("line.candidate", (lines) => lines.length);
  check(all > 50 && coloured > 0, `the candidate map: ${all} grip lines, ${coloured} coloured by their estimates`);
  await shot("1_candidates");

  // Click the recommended candidate where it is drawn (whichever line is on top there is the one picked).
  const recommended = await page.$eval("#rank-state", (e) => e.textContent.match(/recommended (\S+),/)[1]);
  const box = await (await page.$(`line[data-id="${recommended}"]`)).boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await page.waitForSelector("#quality[data-final=yes]");
  // The nominal push-grasp replayed to its outcome, and the strip of sampled outcomes.
  await page.waitForFunction(() => document.querySelectorAll("#strip .chip").length === 16);
  await page.waitForFunction(() => document.querySelector("#replay-caption").textContent.includes("→"));
  check(await page.$$eval("#replay path.part", (p) => p.length === 1), "the push-grasp is replayed to its outcome");
  const live = await page.$eval("#quality", (e) => ({ quality: +e.dataset.quality, samples: +e.dataset.samples, grasp: JSON.parse(e.dataset.grasp) }));
  await shot("2_evaluated");

  // `pushgrasp evaluate` on the same grasp, seed and samples: the drawing with the same gripper (the
  // bundled default's, which the upload kept) and uncertainty, and the scenario the page downloads.
  const gripper = path.join(out, "gripper.yaml");
  fs.writeFileSync(gripper, "units: mm\njaw_length: 60\njaw_thickness: 10\nmax_opening: 200\nfriction: 0.5\ntip_radius: 1\n");
  const grasp = [`grasp.center=[${live.grasp.center.join(", ")}]`, `grasp.angle_deg=${live.grasp.angle_deg}`, `grasp.opening=${live.grasp.opening}`];
  const evaluate = (config, extra) => JSON.parse(execFileSync(args.pushgrasp,
    ["evaluate", config, ...extra, "--samples", String(live.samples), "--json"], { encoding: "utf8" }));
  const sets = (list) => list.flatMap((s) => ["--set", s]);
  const cli = evaluate(fixture, ["--gripper", gripper, ...sets(["uncertainty.position_std=10", "uncertainty.orientation_std_deg=10", ...grasp])]);
  check(cli.quality === live.quality, `the live quality ${live.quality} over ${live.samples} samples is pushgrasp evaluate's (${cli.quality})`);
  const yaml = await download("#download-scenario", "scenario.yaml");
  const again = evaluate(path.join(out, "scenario.yaml"), []);
  check(again.quality === live.quality && yaml.includes("planner:"), `the downloaded scenario.yaml evaluates to the same ${again.quality}`);

  // A slider re-evaluates the selected grasp under the new uncertainty.
  await page.$eval("#quality", (e) => (e.dataset.final = "stale"));
  await page.$eval("#slider-position", (slider) => {
    slider.value = "45";
    slider.dispatchEvent(new Event("change"));
  });
  await page.waitForSelector("#quality[data-final=yes]");
  const wider = await page.$eval("#quality", (e) => +e.dataset.quality);
  check(wider !== live.quality, `position std 45 ${"mm"} changes the quality (${live.quality} → ${wider})`);
  await shot("3_slider");

  // Dragging the jaws moves the grasp, which is evaluated in turn.
  await page.$eval("#quality", (e) => (e.dataset.final = "stale"));
  const jaw = await (await page.$("#map .jaws rect")).boundingBox();
  await page.mouse.move(jaw.x + jaw.width / 2, jaw.y + jaw.height / 2);
  await page.mouse.down();
  await page.mouse.move(jaw.x + jaw.width / 2 + 15, jaw.y + jaw.height / 2 + 10, { steps: 5 });
  await page.mouse.up();
  await page.waitForSelector("#quality[data-final=yes]");
  const dragged = await page.$eval("#quality", (e) => JSON.parse(e.dataset.grasp));
  const info = await page.$eval("#grasp-info", (e) => e.textContent);
  check(info.startsWith("dragged") && dragged.center[0] !== live.grasp.center[0] && dragged.angle_deg === live.grasp.angle_deg,
    `dragging the jaws evaluates the moved grasp (center ${dragged.center.join(", ")})`);

  // Plan, with progress, its result and the robot terms, and plan.json.
  await page.click("#plan-button");
  await page.waitForSelector("#plan-best");
  const planned = await page.$eval("#plan-best", (e) => +e.dataset.quality);
  const robotRows = await page.$$eval("#robot-terms tr", (rows) => rows.length);
  check(robotRows > 0, `the plan shows the grasp in robot terms (${robotRows} rows)`);
  const plan = JSON.parse((await download("#download-plan", "plan.json")) || "{}");
  check(plan.best && plan.best.quality === planned, `plan.json's best quality is the one shown (${planned})`);
  const report = await download("#download-report", "report.html");
  check(report.includes("<h2>Settings</h2>") && report.includes("tape_dispenser.dxf"), "report.html downloaded after the plan");
  await shot("4_plan");

  // The sensing study: two sensors (the page's defaults, edited), a small budget, the recommendation.
  await page.click("#study-tab-button");
  await page.$eval('#sensors tbody tr:nth-child(1) input[data-key="position_std"]', (e) => (e.value = "8"));
  for (const [name, value] of [["budget", "600"], ["validation_samples", "100"]])
    await page.$eval(`.study-options input[name="${name}"]`, (e, v) => (e.value = v), value);
  await page.click("#tradeoff-button");
  await page.waitForFunction(() => document.querySelector("#tradeoff-recommendation").textContent !== "");
  const recommendation = await page.$eval("#tradeoff-recommendation", (e) => e.textContent);
  check(/^Choose (camera|probe): its expected time per successful pick/.test(recommendation), `the study recommends: ${recommendation}`);
  await page.waitForFunction(() => document.querySelector("#tradeoff-frontier").complete &&
    document.querySelector("#tradeoff-frontier").naturalWidth > 0);
  const study = JSON.parse((await download("#download-tradeoff-json", "tradeoff.json")) || "{}");
  check(study.levels && study.levels.length === 2 && study.levels[0].position_std === 8, "tradeoff.json has the two sensors as edited");
  await shot("6_study");
  // A bad sensor: the sensors file's message beside its field.
  await page.$eval('#sensors tbody tr:nth-child(2) input[data-key="orientation_std_deg"]', (e) => (e.value = "-2"));
  await page.click("#tradeoff-button");
  await page.waitForFunction(() => document.querySelector('[data-error-for="sensors[1].orientation_std_deg"]').textContent !== "");
  const sensorMessage = await page.$eval('[data-error-for="sensors[1].orientation_std_deg"]', (e) => e.textContent);
  check(sensorMessage.includes("sensors[1].orientation_std_deg") && sensorMessage.includes(">= 0"), `the bad sensor's message is by its field: ${sensorMessage}`);
  await page.click('.tab[data-tab="grasp-tab"]');

  // A bad value: the CLI's message, next to the field it names.
  await setField("gripper.friction", "-1");
  await page.waitForFunction(() => document.querySelector('#settings [data-error-for="gripper.friction"]').textContent !== "");
  const message = await page.$eval('#settings [data-error-for="gripper.friction"]', (e) => e.textContent);
  check(message.includes("gripper.friction") && message.includes("must be"), `the bad value's message is shown by its field: ${message}`);
  // An out-of-range value: the declared range in the message beside the field.
  await setField("uncertainty.position_std", "-3");
  await page.waitForFunction(() => document.querySelector('#settings [data-error-for="uncertainty.position_std"]').textContent !== "");
  const range = await page.$eval('#settings [data-error-for="uncertainty.position_std"]', (e) => e.textContent);
  check(range.includes(">= 0"), `the out-of-range value's message states the declared range: ${range}`);
  await page.$eval('#settings input[name="gripper.friction"]', (e) => e.scrollIntoView());
  await shot("5_bad_value");
} catch (error) {
  check(false, `the test ran through (${error.stack})`);
} finally {
  await browser.close();
  server.kill("SIGTERM");
  const { code } = await exited;
  check(code === 0, `pushgrasp serve ends cleanly on SIGTERM (exit ${code})`);
}
console.log(failures === 0 ? "all passed" : `${failures} failed`);
process.exit(failures === 0 ? 0 : 1);
