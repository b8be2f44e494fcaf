#!/usr/bin/env python3
"""Tests of bench/map_sensitivity (registered in tests/CMakeLists.txt; run alone: python3 THIS).

A fake ctxmap, written per test, logs its calls and answers `completeness` with numbers that follow
from the hall's name and the variant's configuration, so the table's aggregates can be computed by
hand.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
SCRIPT = ROOT / "bench" / "map_sensitivity"

# seed_01 -> 0.99, seed_02 -> 0.98, other halls 1.0; keep_hit_fraction 0.2 takes 0.1 off the run's
# map and 0.05 off the true-pose map. The worst class is "box" at overall - 0.05.
FAKE = textwrap.dedent('''\
    #!/usr/bin/env python3
    import json, os, sys
    from pathlib import Path
    with open(os.environ["FAKE_LOG"], "a") as f:
        f.write(" ".join(sys.argv[1:]) + "\\n")
    args = sys.argv[1:]
    opt = lambda k: args[args.index(k) + 1]
    run = Path(opt("--out") if args[0] == "slam" else opt("--run"))
    if args[0] == "slam":
        (run / "poses.csv").write_text("index,stamp_ns,x,y,theta\\n")
        sys.exit(0)
    hall = Path(opt("--recording")).name
    base = {"seed_01": 0.99, "seed_02": 0.98}.get(hall, 1.0)
    low = "keep_hit_fraction: 0.2" in Path(opt("--config")).read_text()
    o, t = base - (0.1 if low else 0.0), base - (0.05 if low else 0.0)
    m = {"overall": o, "classes": [{"name": "box", "completeness": o - 0.05}],
         "true_pose_map": {"overall": t, "classes": [{"name": "box", "completeness": t - 0.05}]}}
    (run / "map_completeness.json").write_text(json.dumps(
        {"map_completeness": m, "ate_rmse": 0.01, "ate_max": 0.02 if hall == "seed_02" else 0.01}))
''')


class MapSensitivity(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="ctxmap-sensitivity-test-"))
        self.fake = self.tmp / "ctxmap"
        self.fake.write_text(FAKE)
        self.fake.chmod(0o755)
        self.log = self.tmp / "calls.log"
        for hall in ("seed_01", "seed_02", "demo"):
            (self.tmp / hall).mkdir()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def sweep(self, *args, expect_rc=0):
        p = subprocess.run([sys.executable, str(SCRIPT), "--ctxmap", str(self.fake), "--out",
                            str(self.tmp / "out"), *args], capture_output=True, text=True,
                           env=dict(os.environ, FAKE_LOG=str(self.log)), timeout=120)
        self.assertEqual(p.returncode, expect_rc, p.stderr + p.stdout)
        return p.stdout + p.stderr

    def halls(self):
        return [a for h in ("seed_01", "seed_02", "demo")
                for a in ("--recording", f"{h}={self.tmp / h}")]

    def calls(self):
        lines = self.log.read_text().splitlines() if self.log.exists() else []
        if self.log.exists():
            self.log.unlink()
        return lines

    def test_table_aggregates_the_development_set_and_lists_other_halls(self):
        out = self.sweep(*self.halls(), "--variants", "khf_0.2")
        rows = {l.split("|")[1].strip(): [c.strip() for c in l.split("|")[2:-1]]
                for l in out.splitlines() if l.startswith("| ") and "variant" not in l}
        self.assertEqual(list(rows), ["base", "khf_0.2"])  # base is added: khf reuses its poses
        base, low = rows["base"], rows["khf_0.2"]
        self.assertEqual(base[0], "0.9850 / 0.9850")  # mean of 0.99 and 0.98
        self.assertEqual(base[1], "0.980 / 0.980")
        self.assertEqual(base[2], "0.930 box (seed_02) / 0.930 box (seed_02)")
        self.assertEqual(base[3], "0 / 0")
        self.assertEqual(base[4], "0.0100 / 0.020")
        self.assertEqual(base[5], "1.000 / 1.000")  # demo is not a seed: its own column
        self.assertEqual(low[0], "0.8850 / 0.9350")
        self.assertEqual(low[3], "2 / 2")  # box 0.84 / 0.83 with SLAM poses, 0.89 / 0.88 true
        self.assertEqual(low[5], "0.900 / 0.950")

    def test_map_only_variants_reuse_the_default_poses_and_a_sweep_resumes(self):
        self.sweep(*self.halls(), "--variants", "base,khf_0.2,match_off")
        calls = self.calls()
        slam = [c for c in calls if c.startswith("slam")]
        self.assertEqual(len(slam), 9)
        for c in slam:
            if "khf_0.2.yaml" in c:
                self.assertIn("--poses", c)
                self.assertIn(str(Path("runs") / "base"), c)
            else:
                self.assertNotIn("--poses", c)
        self.assertEqual(sum(c.startswith("completeness") for c in calls), 9)
        self.sweep(*self.halls(), "--variants", "base,khf_0.2,match_off")
        self.assertEqual(self.calls(), [])

    def test_bad_arguments_are_one_line_errors(self):
        self.assertIn("expected NAME=DIR", self.sweep("--recording", "nodir", expect_rc=1))
        self.assertIn("unknown variant", self.sweep(*self.halls(), "--variants", "nope",
                                                    expect_rc=1))


if __name__ == "__main__":
    unittest.main()
