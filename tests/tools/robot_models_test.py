#!/usr/bin/env python3
"""The committed config/robots/*.toml are exactly what tools/gen_robot_models.py derives from the reference."""
import filecmp
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SHARED = os.environ.get("NOMO_SHARED_DIR", os.path.join(ROOT, "..", "shared"))


class RobotModelsTest(unittest.TestCase):
    def test_generated_models_match_committed(self):
        ref = os.path.join(SHARED, "reference", "rcssserver3d.md")
        self.assertTrue(os.path.exists(ref), f"reference not found at {ref}")
        with tempfile.TemporaryDirectory() as out:
            r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "gen_robot_models.py"), ref, out],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            for t in range(5):
                name = f"type{t}.toml"
                self.assertTrue(filecmp.cmp(os.path.join(out, name), os.path.join(ROOT, "config", "robots", name),
                                            shallow=False), f"{name} differs from the generator's output")


if __name__ == "__main__":
    unittest.main()
