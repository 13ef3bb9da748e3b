"""A process's first bake and glibc's malloc (core/heap.py): its numpy temporaries come back from
freed memory instead of fresh pages, so each page the process grows by faults about once. The
truth is the kernel's own count of the process's page faults and its peak resident size."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc and /proc")

FIRST_BAKE = """
import json, os, resource, sys
from addon.core import heap, presets
from addon.core.mesh import bake
if sys.argv[1] == "off":
    heap._done.append(True)  # as if already raised: the threshold left where glibc starts it
bake(presets.get("sphere").surface(), 8)  # the imports' and the pool's pages, before counting
def peak_kb():  # this process's own peak (ru_maxrss keeps the parent's across exec)
    line = next(x for x in open("/proc/self/status") if x.startswith("VmHWM:"))
    return int(line.split()[1])
before, peak = resource.getrusage(resource.RUSAGE_SELF).ru_minflt, peak_kb()
bake(presets.get(sys.argv[2]).surface(), 128)
faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
print(json.dumps([faults, (peak_kb() - peak) * 1024 // os.sysconf("SC_PAGE_SIZE")]))
"""


def faults_and_growth(name, threshold="on"):
    run = subprocess.run(
        [sys.executable, "-c", FIRST_BAKE, threshold, name], capture_output=True, text=True, cwd=ROOT,
        env=os.environ | {"PYTHONPATH": str(ROOT)}, timeout=300, check=True,
    )  # fmt: skip
    return tuple(json.loads(run.stdout.splitlines()[-1]))


@pytest.mark.parametrize("name", ["cayley_cubic", "barth_sextic"])
def test_a_first_bake_faults_each_page_it_grows_by_about_once(name):
    faults, grown = faults_and_growth(name)
    assert grown > 2000  # the bake's own memory, tens of MB
    assert faults <= 1.5 * grown, (faults, grown)  # 0.99 measured; 2.9 with glibc's own threshold


def test_without_the_raised_threshold_a_first_bake_faults_its_pages_again_and_again():
    """The count above can fail: glibc's own threshold makes the same bake fault about three
    times as often (Cayley's cubic, marched whole: a surface even in x, y or z is marched in a
    part of the lattice, mirror.py, with fewer temporaries)."""
    faults, grown = faults_and_growth("cayley_cubic", "off")
    assert faults > 2 * grown, (faults, grown)
