"""The command line of shared/contract.md: verbs, exit codes, outputs."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from addon.core import presets, reference
from addon.core.camera import Camera
from addon.core.png import read_png
from addon.core.surface import Surface

ROOT = Path(__file__).resolve().parent.parent


def cli(*args, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "addon", *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout
    )


def test_presets_lists_name_degree_title_per_line():
    run = cli("presets")
    assert run.returncode == 0
    lines = run.stdout.strip().splitlines()
    assert len(lines) == len(presets.all_presets()) >= 30
    rows = {line.split("\t")[0]: line.split("\t") for line in lines}
    assert rows["dervish"][1] == "5" and rows["sarti_dodecic"][1] == "12"


def test_presets_json_has_the_contract_fields():
    data = json.loads(cli("presets", "--json").stdout)
    entry = next(p for p in data if p["name"] == "kummer")
    assert set(entry) >= {"name", "title", "degree", "equation", "params", "radius", "clip"}
    assert entry["params"] == {"mu": 1.5} and entry["degree"] == 4


def test_render_writes_png_depth_and_stats_matching_the_reference(tmp_path):
    run = cli(
        "render", "--equation", "x^2+y^2+z^2-r^2", "--param", "r=0.8", "--radius", "1.2",
        "--size", "64x48", "--eye", "3,-2,1", "--out", str(tmp_path / "a.png"),
        "--depth", str(tmp_path / "a.npy"), "--stats", str(tmp_path / "a.json"), "--frames", "3",
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert "a.png" in run.stdout
    image = read_png(tmp_path / "a.png")
    assert image.shape == (48, 64, 4)
    depth = np.load(tmp_path / "a.npy")
    assert depth.dtype == np.float32 and depth.shape == (48, 64)
    cam = Camera((3.0, -2.0, 1.0), width=64, height=48)
    truth = reference.render(Surface("x^2+y^2+z^2-0.64").monomials, cam, 1.2)
    assert np.array_equal(np.isfinite(depth), truth.hit | (truth.ambiguous & np.isfinite(depth)))
    assert np.nanmax(np.abs(depth - truth.depth)) < 1e-4
    stats = json.loads((tmp_path / "a.json").read_text())
    assert stats["degree"] == 2 and stats["frames"] == 3 and stats["size"] == [64, 48]
    assert stats["engine"] == "moderngl" and stats["root_finder"] == "isolate"
    assert stats["frame_ms_median"] > 0 and stats["compile_ms"] >= 0
    assert isinstance(stats["effects"], list)


def test_orthographic_view_and_box_clip(tmp_path):
    run = cli(
        "render", "--equation", "x+y+z", "--clip", "box", "--ortho", "3", "--size", "32x32",
        "--out", str(tmp_path / "b.png"), "--depth", str(tmp_path / "b.npy"),
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    depth = np.load(tmp_path / "b.npy")
    cam = Camera((3.0, -2.0, 2.0), ortho_height=3.0, width=32, height=32)
    truth = reference.render(Surface("x+y+z").monomials, cam, 1.0, "box")
    ok = ~truth.ambiguous
    assert np.array_equal(np.isfinite(depth)[ok], truth.hit[ok])


def test_equation_starting_with_minus_is_accepted(tmp_path):
    run = cli("render", "--equation", "-x^2-y^2-z^2+1", "--size", "16x16", "--out", str(tmp_path / "c.png"))
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["render", "--equation", "x^2+", "--out", "x.png"], "equation: column"),
        (["render", "--equation", "x^2+a", "--out", "x.png"], "unknown parameter"),
        (["render", "--equation", "x^2-a", "--param", "b=1", "--out", "x.png"], "--param b: not a parameter"),
        (["render", "--preset", "kummer", "--param", "nu=1", "--out", "x.png"], "(its parameters: mu)"),
        (["render", "--preset", "nope", "--out", "x.png"], "unknown preset"),
        (["render", "--equation", "x^2-1", "--size", "0x3", "--out", "x.png"], "size"),
        (["render", "--equation", "x^2-1", "--eye", "1,2", "--out", "x.png"], "X,Y,Z"),
        (["render", "--equation", "x^2-1", "--root-finder", "magic", "--out", "x.png"], "root finder"),
        (["render", "--equation", "x^2-1", "--fov", "180", "--out", "x.png"], "between 0 and 180"),
        (["render", "--equation", "x^2-1", "--fov", "0", "--out", "x.png"], "positive"),
        (["render", "--equation", "x^2-1", "--effects", "glitter", "--out", "x.png"], "effect"),
        (["render", "--equation", "x^2-1"], "--out"),
        (["render", "--jsurf", "/no/such/file.jsurf", "--out", "x.png"], "--jsurf"),
        (["shader", "--equation", "(x+y+z)^400"], "exceeds the maximum"),
        (["frobnicate"], "invalid choice"),
        (["shader", "--preset", "kummer", "--set", "NO_SUCH_KNOB=3"], "no setting"),
        (["shader", "--preset", "kummer", "--set", "ISOLATE_MAX_LEVEL=2.5"], "whole number"),
        (["shader", "--preset", "kummer", "--set", "ISOLATE_MAX_LEVEL"], "NAME=VALUE"),
        (
            [
                "render",
                "--preset",
                "kummer",
                "--engine",
                "blender",
                "--set",
                "ISOLATE_CUBE=1",
                "--out",
                "x.png",
            ],
            "quality setting",
        ),
    ],
)
def test_bad_input_exits_2_with_one_error_line(args, fragment):
    run = cli(*args)
    assert run.returncode == 2, (run.stdout, run.stderr)
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and fragment in lines[0], lines
    assert "Traceback" not in run.stderr


def test_set_changes_a_root_finder_knob_in_the_generated_source():
    run = cli("shader", "--preset", "kummer", "--root-finder", "march", "--set", "MARCH_STEPS=200")
    assert run.returncode == 0, run.stderr
    assert "#define MARCH_STEPS 200\n" in run.stdout


def test_shader_prints_the_generated_source_with_its_header():
    run = cli("shader", "--preset", "dervish")
    assert run.returncode == 0
    assert "degree 5" in run.stdout and "root finder isolate" in run.stdout
    assert "void main()" in run.stdout
    blender = cli("shader", "--preset", "dervish", "--target", "blender")
    assert "#version" not in blender.stdout and "frag_color" in blender.stdout


def test_jsurf_file_renders_with_its_radius_and_parameters(tmp_path):
    (tmp_path / "s.jsurf").write_text(
        "surface_equation=x^2+y^2+z^2-a^2\nsurface_parameter_a=0.5\nscale_factor=0.0\n"
        "camera_type=ORTHOGRAPHIC_CAMERA\ncamera_height=2.0\n"
    )
    run = cli("render", "--jsurf", str(tmp_path / "s.jsurf"), "--size", "32x32", "--out",
              str(tmp_path / "s.png"), "--depth", str(tmp_path / "s.npy"))  # fmt: skip
    assert run.returncode == 0, run.stderr
    depth = np.load(tmp_path / "s.npy")
    # jsurf's default camera sits one view radius from the centre (camera_transform translates
    # by -1): the ball of radius 0.5 begins 0.5 away (pixel centres miss its pole a little)
    assert np.nanmin(depth) == pytest.approx(1.0 - 0.5, abs=5e-3)


def test_jsurf_render_warns_of_unknown_keys_and_paints_the_files_background(tmp_path):
    (tmp_path / "s.jsurf").write_text(
        "surface_equation=x^2+y^2+z^2-0.25\nbackground_color=0.0 0.5 1.0\nfoo=1\n"
    )
    run = cli(
        "render", "--jsurf", str(tmp_path / "s.jsurf"), "--size", "16x16", "--out", str(tmp_path / "s.png")
    )
    assert run.returncode == 0, run.stderr
    assert "warning:" in run.stderr and "'foo'" in run.stderr
    from addon.core.png import read_png

    corner = read_png(str(tmp_path / "s.png"))[0, 0]
    assert tuple(corner) == (0, 128, 255, 255)  # jsurf paints its background colour as given


def test_bake_writes_a_binary_stl_with_the_stats_it_reports(tmp_path):
    out, stats = tmp_path / "kummer.stl", tmp_path / "kummer.json"
    run = cli(
        "bake",
        "--preset",
        "kummer",
        "--resolution",
        "40",
        "--solid",
        "--out",
        str(out),
        "--stats",
        str(stats),
    )
    assert run.returncode == 0, run.stderr
    data = json.loads(stats.read_text())
    assert {"vertices", "faces", "seconds"} <= set(data) and data["solid"] is True
    # one line of its own, Blender's exporter's "Info:" and timers kept out
    assert run.stdout.splitlines() == [
        f"wrote {out} ({data['vertices']} vertices, {data['faces']} triangles, solid, N = 40; "
        f"16 of 16 singular points made vertices); baked in {data['seconds']:.2f} s"
    ]
    raw = out.read_bytes()
    faces = int.from_bytes(raw[80:84], "little")  # binary STL: 80-byte header, count, 50 bytes a face
    assert faces == data["faces"] and len(raw) == 84 + 50 * faces
    corners = np.frombuffer(raw[84:], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))[
        "v"
    ]
    surface = presets.get("kummer").surface()
    assert np.max(np.linalg.norm(corners.reshape(-1, 3), axis=1)) <= surface.radius * (1 + 1e-6)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--preset", "kummer", "--resolution", "2", "--out", "x.obj"], "--resolution"),
        (["--preset", "kummer", "--resolution", "16", "--out", "x.fbx"], ".obj, .stl or .ply"),
        (
            ["--equation", "x^2+y^2+z^2-100", "--resolution", "16", "--out", "x.obj"],
            "does not meet the view volume",
        ),
        (["--equation", "(x^2+y^2-0.2)^2", "--resolution", "16", "--out", "x.obj"], "repeated factor"),
        (["--preset", "kummer", "--resolution", "16", "--out", "/no/such/dir/x.obj"], "no such folder"),
        (
            ["--equation", "x^2+y^2+z^2-1", "--param", "q=1", "--resolution", "16", "--out", "x.obj"],
            "(its parameters: none)",
        ),
    ],
)
def test_bake_refuses_bad_requests_with_one_error_line(tmp_path, args, message):
    run = cli("bake", *args)
    assert run.returncode == 2
    assert message in run.stderr and run.stderr.startswith("error:")


@pytest.mark.parametrize("verb", ["render", "shader", "bake", "presets"])
def test_every_option_of_every_verb_says_what_it_does(verb):
    """`--help` describes each option, not just its name."""
    from addon.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "verb").choices[verb]
    for action in sub._actions:
        assert action.help, f"{verb} {action.option_strings}: no description"


def test_presets_piped_into_head_stops_quietly():
    """`presets | head -1`: the reader closes the pipe after a line; no traceback, status 0."""
    listing = subprocess.Popen(
        [sys.executable, "-m", "addon", "presets"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    head = subprocess.run(["head", "-c", "1"], stdin=listing.stdout, capture_output=True, timeout=60)
    listing.stdout.close()
    _, err = listing.communicate(timeout=60)
    assert head.stdout and listing.returncode == 0 and b"Traceback" not in err, err.decode()
