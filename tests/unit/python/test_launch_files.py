#!/usr/bin/env python3
"""The launch files as a ROS user reaches them (issue 17, packaging): every
launch/*.launch is found by `roslaunch kestrel_nodes FILE`, and every argument it
declares carries doc=, so that `roslaunch kestrel_nodes FILE --ros-args` explains it."""
import glob
import os
import subprocess
import unittest
import xml.dom.minidom

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))
LAUNCH = sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch')))


class LaunchFiles(unittest.TestCase):
    def test_there_are_launch_files(self):
        self.assertGreaterEqual(len(LAUNCH), 3, LAUNCH)

    def test_every_declared_argument_has_a_doc(self):
        for path in LAUNCH:
            doc = xml.dom.minidom.parse(path)
            for arg in doc.documentElement.getElementsByTagName('arg'):
                if arg.parentNode is not doc.documentElement or arg.hasAttribute('value'):
                    continue  # an <include>'s <arg value=...> (passed on), or one the file computes
                self.assertTrue(arg.getAttribute('doc').strip(), '%s: argument %s has no doc='
                                % (os.path.basename(path), arg.getAttribute('name')))

    def test_roslaunch_finds_them_in_the_package_and_lists_every_argument(self):
        for path in LAUNCH:
            name = os.path.basename(path)
            out = subprocess.run(['roslaunch', 'kestrel_nodes', name, '--ros-args'], capture_output=True, text=True,
                                 timeout=60)
            self.assertEqual(out.returncode, 0, 'roslaunch kestrel_nodes %s --ros-args: %s' % (name, out.stderr))
            self.assertNotIn('undocumented', out.stdout, name)
            declared = [a.getAttribute('name') for a in xml.dom.minidom.parse(path).documentElement.getElementsByTagName('arg')
                        if a.parentNode.tagName == 'launch' and not a.hasAttribute('value')]
            for a in declared:
                self.assertIn('  %s' % a, out.stdout, '%s: --ros-args does not list %s' % (name, a))


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_launch_files', '__main__')
