"""runner.wait_for_exit: a child's exit code as it exits, or None at the time limit."""
import os
import subprocess
import sys
import unittest
from unittest import mock
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "deploy" / "experiment"))
from runner import wait_for_exit  # noqa: E402


class WaitForExit(unittest.TestCase):
    def test_gives_the_exit_code_of_a_child_that_ends(self):
        child = subprocess.Popen(["sh", "-c", "exit 3"])
        self.assertEqual(wait_for_exit(child, 60), 3)
        self.assertEqual(child.returncode, 3)

    def test_gives_the_code_of_a_child_that_ended_before_the_wait(self):
        child = subprocess.Popen(["true"])
        child.wait()
        self.assertEqual(wait_for_exit(child, 60), 0)

    def test_gives_none_at_the_limit_and_leaves_the_child_running(self):
        child = subprocess.Popen(["sleep", "60"])
        try:
            self.assertIsNone(wait_for_exit(child, 0.2))
            self.assertIsNone(child.poll())
        finally:
            child.kill()
            child.wait()

    def test_waits_on_the_pidfd_not_by_polling(self):
        child = subprocess.Popen(["sh", "-c", "exit 4"])
        with mock.patch("runner.os.pidfd_open", wraps=os.pidfd_open) as pidfd_open, \
                mock.patch.object(child, "wait", wraps=child.wait) as wait:
            self.assertEqual(wait_for_exit(child, 60), 4)
        pidfd_open.assert_called_once_with(child.pid)
        for call in wait.call_args_list:  # the child's own wait only reaps it, after the pidfd said so
            self.assertNotIn("timeout", call.kwargs)

    def test_a_killed_child_gives_minus_its_signal(self):
        child = subprocess.Popen(["sleep", "60"])
        child.kill()
        self.assertEqual(wait_for_exit(child, 60), -9)


if __name__ == "__main__":
    unittest.main()
