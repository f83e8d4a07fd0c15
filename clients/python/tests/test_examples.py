"""The examples in clients/python/examples, run against a live server started here."""

import xml.etree.ElementTree as ET

import pytest

import lift_vs_none
import paper_row
import push_heading


def test_push_and_its_fall_heading(server):
    out = push_heading.main(["--url", server.url, "--heading", "0", "--force", "40",
                             "--action", "none"])
    trial = out["trial"]
    assert trial.source == "live" and trial.fell
    assert abs(trial.fall_heading_deg) < 30  # a push from behind, no control: forward
    assert out["events"][0] == "push_started" and out["events"][-1] == "trial_done"
    assert "fallen" in out["events"]
    server.client.pause()


def test_lift_vs_none_svg(server, tmp_path):
    svg = tmp_path / "tracks.svg"
    out = lift_vs_none.main(["--url", server.url, "--out", str(svg)])
    none, lifted = out["results"]["no control"], out["results"]["lift right"]
    assert lifted.fall_heading_deg > none.fall_heading_deg + 10
    root = ET.parse(svg).getroot()
    assert root.tag.endswith("svg")
    text = svg.read_text()
    assert "no control" in text and "lift right" in text  # the legend
    assert text.count("<path") > 10


def test_paper_row_lift_right_falls_to_the_right(server, capsys):
    out = paper_row.main(["--url", server.url, "--seeds", "2"])
    h = out["headings"]
    assert len(h["none"]) == 2 and len(h["lift_right"]) == 2 and len(h["lift_left"]) == 2
    # The paper: forward without control, "almost to the right" (about 90 deg) lifting the
    # right foot. With a force push ours turns less (about 48 deg at 10 N, docs in the
    # example); the actuator push, where the server has it, is meant to come closer.
    assert all(abs(x) < 15 for x in h["none"])
    assert all(x > 30 for x in h["lift_right"])
    assert all(x < -30 for x in h["lift_left"])
    printed = capsys.readouterr()
    assert "lift_right" in printed.out and "almost to the right" in printed.out
    assert "6/6" in printed.err  # the progress bar reached the end


@pytest.mark.parametrize("script", [push_heading, lift_vs_none, paper_row])
def test_examples_have_help(script, capsys):
    with pytest.raises(SystemExit) as e:
        script.main(["--help"])
    assert e.value.code == 0 and "--url" in capsys.readouterr().out


@pytest.mark.parametrize("name", ["push_heading.py", "lift_vs_none.py", "paper_row.py"])
def test_examples_run_as_scripts(name):
    """Standalone, as a user runs them (their own sys.path set-up, no PYTHONPATH)."""
    import os
    import subprocess
    import sys
    path = os.path.join(os.path.dirname(__file__), "..", "examples", name)
    r = subprocess.run([sys.executable, "-I", "-B", path, "--help"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0 and "--url" in r.stdout, r.stderr
