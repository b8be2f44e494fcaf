#!/usr/bin/env python3
"""Tests of bench/generalization (registered in tests/CMakeLists.txt; run alone: python3 THIS).

The orchestration (steps, resume, --force, --jobs, --recordings, CPU and memory, failures) runs
against tests/bench/fake_ctxmap, whose numbers follow from the seed; the report's reading of real
files runs on a metrics.json and a recording.yaml written by ctxmap itself (tests/bench/data).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SCRIPT = ROOT / "bench" / "generalization"
FAKE = HERE / "fake_ctxmap"
DATA = HERE / "data"


class Bench(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="ctxmap-bench-test-"))
        self.out = self.tmp / "out"
        self.log = self.tmp / "calls.log"

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def bench(self, *args, env=None, expect_rc=0):
        e = dict(os.environ, FAKE_CTXMAP_LOG=str(self.log), **(env or {}))
        p = subprocess.run([sys.executable, str(SCRIPT), "--ctxmap", str(FAKE), "--out", str(self.out), *args],
                           capture_output=True, text=True, env=e, timeout=120)
        self.assertEqual(p.returncode, expect_rc, p.stderr + p.stdout)
        return p.stdout

    def calls(self):
        if not self.log.exists():
            return []
        lines = [l.split()[0] for l in self.log.read_text().splitlines() if l != "--version"]
        self.log.unlink()
        return lines

    def results(self):
        return json.loads((self.out / "results.json").read_text())

    def test_numbers_per_hall_and_aggregate(self):
        md = self.bench("--seeds", "1-2", "--size", "14x10", "--jobs", "2")
        r = self.results()
        self.assertEqual([h["name"] for h in r["halls"]], ["seed_01", "seed_02"])
        h1, h2 = r["halls"]
        # The fake's square route has sides seed + 2; its objects.yaml holds seed + 10 objects.
        self.assertAlmostEqual(h1["route_m"], 12.0)
        self.assertAlmostEqual(h2["route_m"], 16.0)
        self.assertEqual(h1["objects"], 11)
        self.assertEqual(h1["size_m"], [14.0, 10.0])
        self.assertEqual(h1["robot"]["lasers"], 2)
        self.assertAlmostEqual(h1["robot"]["camera_pitch_deg"], 6.0, places=6)
        self.assertAlmostEqual(h1["robot"]["camera_hfov_deg"], 80.0, places=3)
        f1, o1 = h1["rows"]["full"], h1["rows"]["oracle"]
        self.assertAlmostEqual(f1["miou"], 0.79)
        self.assertAlmostEqual(o1["miou"], 0.89)
        self.assertEqual((f1["merged"], f1["split"]), (1, 2))
        self.assertAlmostEqual(f1["completeness_true_poses"], 0.98)
        self.assertEqual(f1["completeness_worst_class"]["name"], "pallet")
        # A class without ground-truth segments is not a class of the hall.
        self.assertEqual([c["name"] for c in f1["classes"]], ["box", "pallet"])
        # The fake burns 0.3 s of CPU and touches 64 MiB: the child's own figures, not the script's.
        self.assertGreaterEqual(f1["cpu_s"], 0.3)
        self.assertGreaterEqual(f1["peak_rss_kb"], 64 * 1024)
        self.assertAlmostEqual(f1["cpu_s_per_m"], f1["cpu_s"] / 12.0)
        agg = r["aggregate"]["full"]
        self.assertAlmostEqual(agg["miou"]["mean"], 0.785)
        self.assertAlmostEqual(agg["miou"]["worst"], 0.78)
        self.assertEqual(agg["split"]["worst"], 4)  # fewer is better: the worst is the largest
        self.assertAlmostEqual(agg["ate_max"]["worst"], 0.2)
        self.assertAlmostEqual(r["aggregate"]["oracle"]["classes"]["box"]["worst"], 0.68)
        self.assertAlmostEqual(agg["completeness_classes"]["pallet"]["mean"], 0.785)
        self.assertEqual(r["arguments"]["size"], "14x10")
        self.assertEqual(r["ctxmap"]["version"], "0.0.0-fake")
        self.assertIn("| seed_01 | 14x10 | 11 | 12 | 2 lasers @ 0.12/0.25 m, cam 1.00 m, pitch 6°, fov 80°, "
                      "k1 -0.05 | 79.00 | 84.00 | 69.00 | 89.00 | 94.00 | 79.00 | - | - | - | 1 | 2 | 0.890 | 0.980 | pallet 0.790 "
                      "| 0.010 | 0.100 |", md)
        self.assertIn("| **worst** |", md)
        self.assertIn("| pallet | 78.50 | 78.00 | 2 | 88.50 | 88.00 | 2 | 0.785 | 0.780 | 2 |", md)
        self.assertIn("oracle VLM", md)
        self.assertIn("Halls: generated from seeds 1-2 (`ctxmap generate-scene --size 14x10 --style mixed "
                      "--robot random`).", md)
        self.assertEqual(md, (self.out / "results.md").read_text())
        # The recordings go once a hall is done; what the report reads stays.
        self.assertFalse((self.out / "halls" / "seed_01" / "rec").exists())
        self.assertTrue((self.out / "halls" / "seed_01" / "rec_info" / "gt" / "poses.csv").is_file())

    def test_noisy_row_runs_the_noisy_stand_in_and_fills_its_columns(self):
        self.bench("--seeds", "1", "--rows", "full,noisy")
        self.assertEqual(self.calls(), ["generate-scene", "simulate", "run", "run"])
        self.assertIn("backend: noisy", (self.out / "config_noisy.yaml").read_text())
        h = self.results()["halls"][0]
        self.assertAlmostEqual(h["rows"]["noisy"]["miou"], 0.79)
        self.assertAlmostEqual(self.results()["aggregate"]["noisy"]["pq"]["mean"], 0.69)
        md = (self.out / "results.md").read_text()
        self.assertIn("| 79.00 | 84.00 | 69.00 | - | - | - | 79.00 | 84.00 | 69.00 | 1 | 2 |", md)

    def test_resume_skips_what_is_done_and_force_redoes_it(self):
        self.bench("--seeds", "1", "--rows", "full")
        self.assertEqual(self.calls(), ["generate-scene", "simulate", "run"])
        first = self.results()["halls"][0]["rows"]["full"]["cpu_s"]
        self.bench("--seeds", "1", "--rows", "full")
        self.assertEqual(self.calls(), [])
        self.assertEqual(self.results()["halls"][0]["rows"]["full"]["cpu_s"], first)
        # A new row needs the removed recording again, but not the finished row.
        self.bench("--seeds", "1", "--rows", "full,oracle", "--keep")
        self.assertEqual(self.calls(), ["simulate", "run"])
        self.assertTrue((self.out / "halls" / "seed_01" / "rec" / "recording.yaml").is_file())
        self.bench("--seeds", "1", "--force", "--keep")
        self.assertEqual(self.calls(), ["generate-scene", "simulate", "run", "run"])
        # Other generator options give another scene: everything after it is redone.
        self.bench("--seeds", "1", "--size", "20x20")
        self.assertEqual(self.calls(), ["generate-scene", "simulate", "run", "run"])
        self.assertEqual(self.results()["halls"][0]["size_m"], [20.0, 20.0])
        # A moved output directory resumes.
        moved = self.tmp / "moved"
        self.out.rename(moved)
        self.bench("--seeds", "1", "--size", "20x20", "--out", str(moved))
        self.assertEqual(self.calls(), [])
        self.out = moved
        # Another build is another measurement.
        other = self.tmp / "other_ctxmap"
        other.write_text(FAKE.read_text() + "# rebuilt\n")
        other.chmod(0o755)
        self.bench("--seeds", "1", "--size", "20x20", "--ctxmap", str(other))
        self.assertEqual(self.calls(), ["generate-scene", "simulate", "run", "run"])

    def test_interrupted_run_resumes_and_says_so(self):
        self.bench("--seeds", "1", "--rows", "full", "--keep")
        (self.out / "halls" / "seed_01" / "steps" / "run_full.json").unlink()
        self.calls()
        md = self.bench("--seeds", "1", "--rows", "full")
        self.assertEqual(self.calls(), ["run"])
        self.assertTrue(self.results()["halls"][0]["rows"]["full"]["resumed"])
        self.assertIn("(resumed)", md)

    def test_recordings_are_reused_read_only_when_the_scene_matches(self):
        shared = self.tmp / "devset"
        self.bench("--seeds", "1-2", "--rows", "full", "--keep", "--out", str(self.tmp / "first"))
        shared.mkdir()
        for s in ("01", "02"):
            shutil.copytree(self.tmp / "first" / "halls" / f"seed_{s}" / "rec", shared / f"rec_{s}")
            shutil.copy(self.tmp / "first" / "halls" / f"seed_{s}" / "scene.yaml", shared / f"scene_{s}.yaml")
        with open(shared / "scene_02.yaml", "a") as f:
            f.write("# another generator\n")
        self.calls()
        self.bench("--seeds", "1-2", "--rows", "full", "--recordings", str(shared))
        calls = self.calls()
        self.assertEqual(calls.count("simulate"), 1)  # seed 2's shared scene differs
        self.assertTrue((shared / "rec_01" / "recording.yaml").is_file())  # never removed
        h = self.results()["halls"][0]
        self.assertEqual(json.loads((self.out / "halls" / "seed_01" / "hall.json").read_text())["recording"],
                         str((shared / "rec_01").resolve()))
        self.assertAlmostEqual(h["route_m"], 12.0)

    def test_user_scene_and_a_failing_hall(self):
        scene = self.tmp / "my_hall.yaml"
        scene.write_text("name: my_hall\nseed: 5\nhall: {size_x: 30, size_y: 12}\n")
        broken = self.tmp / "broken_hall.yaml"
        broken.write_text("name: broken_hall\nseed: 6\n")
        md = self.bench("--seeds", "", "--rows", "full", "--scene", str(scene), str(broken), expect_rc=1)
        self.assertNotIn("generate-scene", self.calls())
        r = self.results()
        self.assertEqual([h["name"] for h in r["halls"] if h["rows"].get("full", {}).get("present")], ["my_hall"])
        self.assertEqual(r["failed"][0]["name"], "broken_hall")
        self.assertIn("## Failed", md)
        self.assertAlmostEqual(r["halls"][1]["route_m"], 28.0)

    def test_an_older_build_prints_dashes(self):
        md = self.bench("--seeds", "3", "--rows", "full", env={"FAKE_CTXMAP_OLD": "1"})
        f = self.results()["halls"][0]["rows"]["full"]
        self.assertIsNone(f["completeness"])
        self.assertIsNone(f["merged"])
        self.assertAlmostEqual(f["miou"], 0.77)
        self.assertIn("| 77.00 | 82.00 | 67.00 | - | - | - | - | - | - | - | - | - | - |", md)

    def demo_hall_dir(self, metrics):
        hall = self.out / "halls" / "demo_hall"
        (hall / "full").mkdir(parents=True)
        (hall / "rec_info" / "gt").mkdir(parents=True)
        shutil.copy(DATA / "demo_hall" / metrics, hall / "full" / "metrics.json")
        shutil.copy(DATA / "demo_hall" / "recording.yaml", hall / "rec_info" / "recording.yaml")
        shutil.copy(ROOT / "scenes" / "demo_hall.yaml", hall / "rec_info" / "gt" / "scene.yaml")
        (hall / "rec_info" / "gt" / "poses.csv").write_text(
            "index,stamp_ns,x,y,theta\n0,0,3.4,4.4,0\n1,1,6.4,8.4,0\n")  # 5 m
        (hall / "steps").mkdir()
        (hall / "steps" / "run_full.json").write_text(json.dumps({"rc": 0, "cpu_s": 40.0, "peak_rss_kb": 512000}))
        (hall / "hall.json").write_text(json.dumps({"name": "demo_hall"}))
        p = subprocess.run([sys.executable, str(SCRIPT), "--report-only", str(self.out)],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p

    def test_report_only_on_files_written_by_ctxmap(self):
        p = self.demo_hall_dir("metrics_old_build.json")
        self.assertIn("| demo_hall | 20x15 | - | 5 | 2 lasers @ 0.12 m, cam 1.00 m, pitch 6°, fov 80°, k1 -0.05 "
                      "| 92.60 | 97.27 | 84.35 | - | - | - | - | - |", p.stdout)
        self.assertIn("| 40.0 | 8.00 | 500 |", p.stdout)
        f = self.results()["halls"][0]["rows"]["full"]
        self.assertEqual(len(f["classes"]), 13)
        self.assertAlmostEqual({c["name"]: c["pq"] for c in f["classes"]}["box"], 0.7532467532467532)

    def test_report_on_the_keys_of_issue_14(self):
        # metrics.json of the demo hall's full run (oracle VLM) with map completeness, instance
        # counts and ATE, as ctxmap run wrote it.
        p = self.demo_hall_dir("metrics_issue14.json")
        self.assertIn("| 92.60 | 97.27 | 84.35 | - | - | - | - | - | - | 6 | 3 | 0.746 | 0.986 | transfer station 0.348 "
                      "| 0.007 | 0.023 | 40.0 | 8.00 | 500 |", p.stdout)
        self.assertIn("| tool cabinet | 100.00 | 100.00 | 1 | - | - | 0 | 0.424 | 0.424 | 1 |", p.stdout)

    def test_bad_arguments_fail_in_one_line(self):
        for args in (["--seeds", "5-2"], ["--size", "big"], ["--rows", "full,nope"], ["--seeds", ""]):
            p = subprocess.run([sys.executable, str(SCRIPT), "--ctxmap", str(FAKE), "--out", str(self.out), *args],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(p.returncode, 1, args)
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
            self.assertTrue(p.stderr.startswith("generalization: "), p.stderr)


@unittest.skipUnless(os.environ.get("CTXMAP_BINARY"), "needs CTXMAP_BINARY (the ctest entry sets it)")
class TinyHall(unittest.TestCase):
    """The real ctxmap on one small generated hall, full row: the interfaces the script relies on."""

    def test_one_generated_hall_end_to_end(self):
        with tempfile.TemporaryDirectory(prefix="ctxmap-bench-tiny-") as tmp:
            out = Path(tmp) / "out"
            p = subprocess.run([sys.executable, str(SCRIPT), "--ctxmap", os.environ["CTXMAP_BINARY"],
                                "--out", str(out), "--seeds", "1", "--size", "14x10", "--rows", "full"],
                               capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr + p.stdout)
            h = json.loads((out / "results.json").read_text())["halls"][0]
            self.assertEqual(h["size_m"], [14.0, 10.0])
            self.assertGreater(h["objects"], 0)
            self.assertGreater(h["route_m"], 5.0)
            self.assertIn(h["robot"]["lasers"], (1, 2))
            f = h["rows"]["full"]
            for key in ("miou", "macc", "pq", "completeness", "completeness_true_poses"):
                self.assertTrue(0.0 <= f[key] <= 1.0, key)
            for key in ("merged", "split"):
                self.assertGreaterEqual(f[key], 0, key)
            self.assertGreaterEqual(f["ate_max"], f["ate_rmse"])
            self.assertGreater(f["cpu_s"], 0.0)
            self.assertGreater(f["peak_rss_kb"], 10 * 1024)
            self.assertFalse((out / "halls" / "seed_01" / "rec").exists())


if __name__ == "__main__":
    unittest.main()
