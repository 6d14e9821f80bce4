"""Table of bench/calibration_wall_scatter.sh: one row per case from the probe's output files."""
import math
import re
import sys

out, cases = sys.argv[1], sys.argv[2:]
deg = 180.0 / math.pi


def mean_sd(v):
    m = sum(v) / len(v)
    sd = (sum((x - m) ** 2 for x in v) / max(len(v) - 1, 1)) ** 0.5
    return m, sd


print("| case | args | phi_w steady per seed (deg) | mean +- sd | peak mean +- sd | within-curve se (deg) "
      "| lid sigma_n | strip sigma_n | strip tau/sigma_n | lid tau/sigma_n | strip contacts | sliding "
      "| band-0 slip | CPU (s) | load |")
print("|" + "---|" * 15)
for c in cases:
    txt = open(f"{out}/{c}.txt").read()
    args = re.search(r"args: (.*)", txt).group(1)
    steady = [float(x) for x in re.findall(r"phi_w steady ([\d.]+)", txt)]
    peak = [float(x) for x in re.findall(r"peak ([\d.]+) deg", txt)]
    held = re.findall(r"lid ([\d.]+) strip ([\d.]+);", txt)
    fr = re.findall(r"strip ([-\d.]+) \(chunk sd [\d.]+\) lid ([-\d.]+);", txt)
    nc = [float(x) for x in re.findall(r"strip contacts ([\d.]+)", txt)]
    sl = [float(x) for x in re.findall(r"sliding ([\d.]+)", txt)]
    band0 = [float(x) for x in re.findall(r"from the strip\): ([-\d.]+)", txt)]
    # Within-curve standard error of the steady window's mean (last 30 % of the travel), from
    # means over blocks of one diameter: what one seed's reading would scatter by if the seeds
    # differed only by the fluctuations of one long process.
    se = []
    for line in re.findall(r"curve \(displacement/d tau/sigma_n\):(.*)", txt):
        pts = [tuple(map(float, p.split())) for p in line.split(";") if p.strip()]
        d_end = pts[-1][0]
        win = [(d, t) for d, t in pts if d >= 0.7 * d_end]
        blocks = {}
        for d, t in win:
            blocks.setdefault(int(d - win[0][0]), []).append(t)
        bm = [sum(b) / len(b) for b in blocks.values() if len(b) >= 3]
        if len(bm) >= 2:
            m, sd = mean_sd(bm)
            se.append(sd / math.sqrt(len(bm)) / (1.0 + m * m) * deg)  # d(atan x) = dx / (1 + x^2)
    cpu = sum(float(w[5]) + float(w[8]) for w in (l.split() for l in txt.splitlines() if l.startswith("time:")))
    loads = re.findall(r"load average: ([\d.]+)", txt)
    m, sd = mean_sd(steady)
    pm, psd = mean_sd(peak)
    r2 = lambda v: f"{min(v):.3f}-{max(v):.3f}" if v else "-"
    print(f"| {c} | `{args}` | {' '.join(f'{x:.1f}' for x in steady)} | **{m:.2f} +- {sd:.2f}** | {pm:.2f} +- {psd:.2f} "
          f"| {sum(se) / max(len(se), 1):.2f} | {r2([float(h[0]) for h in held])} | {r2([float(h[1]) for h in held])} "
          f"| {r2([float(f[0]) for f in fr])} | {r2([float(f[1]) for f in fr])} | {sum(nc) / max(len(nc), 1):.1f} "
          f"| {r2(sl)} | {r2(band0)} | {cpu:.0f} | {loads[0] if loads else '-'}-{loads[-1] if loads else '-'} |")
