#!/usr/bin/python3
"""compare --report's page, opened in headless Chromium: it renders (the screenshot is not blank,
the page's figures all have a size, nothing on the console), and the page holds what it promises.

    report_render_test.py COMPARE DATA_DIR [--keep DIR]

Fits the two committed LAMMPS profiles (tests/data/lammps) with --report, then screenshots the
page. --keep DIR leaves report.html and screenshot.png there to look at.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

WIDTH, HEIGHT = 1200, 2400


def fail(message):
    sys.exit(f"report_render_test: FAILED: {message}")


def chromium(binary, profile_dir, *args):
    # --no-sandbox: CI runs as root, where Chromium's sandbox refuses to start.
    command = [binary, "--headless", "--disable-gpu", "--no-sandbox", "--hide-scrollbars",
               f"--user-data-dir={profile_dir}", "--enable-logging=stderr", "--v=0", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("compare")
    parser.add_argument("data_dir")
    parser.add_argument("--keep")
    args = parser.parse_args()
    binary = shutil.which("chromium")
    if binary is None:
        fail("chromium not found in PATH (scripts/setup.sh installs Debian's chromium)")

    with tempfile.TemporaryDirectory(prefix="siloscope-report-") as scratch:
        results = os.path.join(scratch, "results")
        lammps = os.path.join(args.data_dir, "lammps")
        command = [args.compare, "--profile", os.path.join(lammps, "silo_seed1.profile"),
                   os.path.join(lammps, "silo_seed2.profile"), "--radius", "10",
                   "--profile-mu-w", "0.5", "--stress-column", "v_szz", "--results", results,
                   "--no-plots", "--report", "--resamples", "200"]
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            fail(f"compare exited {run.returncode}: {run.stderr.strip()}")
        page = os.path.join(results, "report.html")
        html = open(page, encoding="utf-8").read()

        # Self-contained: no external script, style sheet, image or font.
        external = re.findall(r'(?:src|href)\s*=\s*"(?!#)[^"]*"', html)
        if external:
            fail(f"the page loads external resources: {external}")
        svgs = html.count("<svg ")
        if svgs != 1:
            fail(f"expected one figure for the one point, found {svgs} <svg> elements")

        shot = os.path.join(scratch, "screenshot.png")
        url = "file://" + page
        r = chromium(binary, os.path.join(scratch, "profile"), f"--screenshot={shot}",
                     f"--window-size={WIDTH},{HEIGHT}", url)
        if not os.path.exists(shot):
            fail(f"chromium wrote no screenshot (exit {r.returncode}): {r.stderr[-2000:]}")
        console = [line for line in r.stderr.splitlines() if ":CONSOLE" in line]
        dom = chromium(binary, os.path.join(scratch, "profile"), "--dump-dom", url)
        console += [line for line in dom.stderr.splitlines() if ":CONSOLE" in line]
        if console:
            fail("console messages while loading the page:\n" + "\n".join(console))

        # The page's script counts its <svg> figures and those laid out with a non-zero size.
        body = re.search(r'<body data-figures="(\d+)" data-figures-sized="(\d+)"', dom.stdout)
        if body is None:
            fail("the page's script did not run (no data-figures on <body> in the rendered DOM)")
        figures, sized = int(body.group(1)), int(body.group(2))
        if figures != svgs or sized != figures:
            fail(f"{sized} of {figures} figures have a size after layout ({svgs} in the file)")

        image = np.asarray(Image.open(shot).convert("L"), dtype=float)
        if image.shape != (HEIGHT, WIDTH):
            fail(f"screenshot is {image.shape[1]}x{image.shape[0]}, not {WIDTH}x{HEIGHT}")
        inked = np.mean(image < 200)  # share of pixels darker than light grey: text, lines, points
        if image.std() < 10 or inked < 0.01:
            fail(f"screenshot looks blank: grey-level std {image.std():.1f}, {100 * inked:.2f}% inked")
        # The figure is drawn: the lower part of the page (where the figure is) has ink too.
        lower = np.mean(image[HEIGHT // 2:] < 200)
        if lower < 0.005:
            fail(f"the lower half of the screenshot is empty ({100 * lower:.2f}% inked)")
        print(f"report_render_test: {figures} figure(s) sized, screenshot {WIDTH}x{HEIGHT}, "
              f"grey-level std {image.std():.1f}, {100 * inked:.1f}% inked "
              f"({100 * lower:.1f}% in the lower half), no console messages")
        if args.keep:
            os.makedirs(args.keep, exist_ok=True)
            shutil.copy(page, args.keep)
            shutil.copy(shot, args.keep)


if __name__ == "__main__":
    main()
