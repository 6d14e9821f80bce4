"""Opens a pipeline's report.html in headless Chromium, as a reader's browser would, and checks
that the page loads, that every image decodes (an <img> whose data is broken has no natural
width), and that no table cell reads NaN or n/a (the report writes n/a where a result holds NaN).

Usage: python3 report_in_chromium.py SILO PIPELINE.toml SCRATCH_DIR
Runs the pipeline into SCRATCH_DIR, then loads a copy of its report with a small probe script
appended, and reads the probe's findings from the DOM Chromium dumps (--dump-dom runs the page's
scripts first)."""
import json
import os
import re
import shutil
import subprocess
import sys

PROBE = """<script>
window.addEventListener('load', () => {
  const images = [...document.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.alt || i.src.slice(0, 40));
  const bad = [...document.querySelectorAll('td')].map(c => c.textContent.trim())
      .filter(t => /^(nan|n\\/a)$/i.test(t) || /\\bnan\\b/i.test(t));
  const out = document.createElement('pre');
  out.id = 'probe';
  out.textContent = JSON.stringify({images: images.length, broken: broken, bad_cells: bad,
                                    sections: document.querySelectorAll('h2').length});
  document.body.appendChild(out);
});
</script>"""


def browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("no Chromium found (Debian package chromium, listed in .ci/debian-packages.txt)")


def main():
    silo, pipeline, scratch = sys.argv[1:4]
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    run = subprocess.run([silo, "pipeline", pipeline, "-o", os.path.join(scratch, "run")], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"silo pipeline failed ({run.returncode}):\n{run.stdout}\n{run.stderr}")
    with open(os.path.join(scratch, "run", "report.html")) as f:
        page = f.read()
    if "</body>" not in page:
        sys.exit("report.html has no </body>: the page is cut short")
    probe_page = os.path.join(scratch, "probe.html")
    with open(probe_page, "w") as f:
        f.write(page.replace("</body>", PROBE + "</body>"))
    # --no-sandbox: the tests run as root under CI, where Chromium's sandbox refuses to start.
    dom = subprocess.run([browser(), "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=20000",
                          f"--user-data-dir={os.path.join(scratch, 'profile')}", "--dump-dom",
                          "file://" + os.path.abspath(probe_page)], capture_output=True, text=True, timeout=180)
    m = re.search(r'<pre id="probe">(.*?)</pre>', dom.stdout, re.S)
    if not m:
        sys.exit(f"Chromium did not finish loading the report (exit {dom.returncode}):\n{dom.stderr[-3000:]}")
    found = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    print(json.dumps(found))
    failures = []
    if found["images"] < 4:
        failures.append(f"{found['images']} images; a pipeline with every stage draws at least 4")
    if found["broken"]:
        failures.append(f"images that do not decode: {found['broken']}")
    if found["bad_cells"]:
        failures.append(f"cells that read NaN or n/a: {found['bad_cells'][:20]}")
    if found["sections"] < 7:
        failures.append(f"{found['sections']} sections; expected at least 7")
    if failures:
        sys.exit("report check failed:\n  " + "\n  ".join(failures))
    return 0


if __name__ == "__main__":
    sys.exit(main())
