#!/usr/bin/env python3
"""Proves the layering check catches planted violations and passes the real tree."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "tools", "check_layering.py")


def run(root):
    return subprocess.run([sys.executable, SCRIPT, root], capture_output=True, text=True)


def plant(root, rel, text):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as fh:
        fh.write(text)


class LayeringTest(unittest.TestCase):
    def test_real_tree_is_clean(self):
        r = run(ROOT)
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_core_including_locomotion_is_caught(self):
        with tempfile.TemporaryDirectory() as d:
            plant(d, "core/src/pose2.cc", '#include "nomo/core/pose2.h"\n#include "nomo/locomotion/walk.h"\n')
            r = run(d)
            self.assertEqual(r.returncode, 1)
            self.assertIn("core/src/pose2.cc:2", r.stderr)
            self.assertIn("may not include locomotion", r.stderr)

    def test_sideways_include_in_same_layer_is_caught(self):
        with tempfile.TemporaryDirectory() as d:
            plant(d, "field2d/include/nomo/field2d/world.h", "#include <nomo/bus/bus.h>\n")
            self.assertEqual(run(d).returncode, 1)

    def test_test_may_not_include_above_folder_under_test(self):
        with tempfile.TemporaryDirectory() as d:
            plant(d, "tests/strategy/roles_test.cc", '#include "nomo/agent/pipeline.h"\n')
            self.assertEqual(run(d).returncode, 1)
            plant(d, "tests/strategy/roles_test.cc", '#include "nomo/field2d/world.h"\n')
            self.assertEqual(run(d).returncode, 0)

    def test_simulator_using_the_clients_connections_is_caught(self):
        with tempfile.TemporaryDirectory() as d:
            plant(d, "simserver/src/s.cc", '#include "nomo/simserver_client/action_codec.h"\n')
            self.assertEqual(run(d).returncode, 0, run(d).stderr)
            plant(d, "simserver/src/s.cc", '#include "nomo/simserver_client/agent_link.h"\n')
            r = run(d)
            self.assertEqual(r.returncode, 1)
            self.assertIn("codec only", r.stderr)

    def test_relative_escape_is_caught(self):
        with tempfile.TemporaryDirectory() as d:
            plant(d, "bus/src/x.cc", '#include "../../agent/src/y.h"\n')
            self.assertEqual(run(d).returncode, 1)

    def test_downward_includes_pass(self):
        with tempfile.TemporaryDirectory() as d:
            plant(d, "agent/src/a.cc", '#include "nomo/core/pose2.h"\n#include "nomo/strategy/roles.h"\n')
            plant(d, "tools/nomo_agent_main.cc", '#include "nomo/agent/pipeline.h"\n#include "nomo/simserver_client/connection.h"\n')
            self.assertEqual(run(d).returncode, 0, run(d).stderr)


if __name__ == "__main__":
    unittest.main()
