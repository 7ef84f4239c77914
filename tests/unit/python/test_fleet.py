#!/usr/bin/env python3
"""Unit tests of kestrel.fleet (docs/swarm.md): the fleet file's checks (each refusal
names the field and its limit), the launch it becomes (a slot, a name, peers and one
/clock per vehicle) and the rviz configuration for several vehicles."""
import os
import unittest
import xml.dom.minidom

import yaml

from kestrel import fleet as fl
from kestrel.errors import InvalidArgument
from kestrel.swarm import parse_swarm_yaml

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))
CONFIG = os.path.join(ROOT, 'config')


class FleetFile(unittest.TestCase):
    def test_shipped_fleets_load(self):
        two = fl.load_fleet(os.path.join(CONFIG, 'swarms', 'two.yaml'), CONFIG)
        self.assertEqual([v.name for v in two], ['a', 'b'])
        self.assertEqual([v.slot for v in two], [0, 1])
        self.assertEqual([v.type for v in two], ['ardrone', 'ardrone'])
        four = fl.load_fleet(os.path.join(CONFIG, 'swarms', 'four.yaml'), CONFIG)
        self.assertEqual([v.name for v in four], ['a', 'b', 'c', 'd'])
        self.assertEqual(four[2].start, [0.5, 0.5, 0.0])

    def test_the_python_swarm_reads_the_same_file(self):
        with open(os.path.join(CONFIG, 'swarms', 'four.yaml')) as f:
            self.assertEqual(list(parse_swarm_yaml(f.read())), ['a', 'b', 'c', 'd'])

    def refusal(self, text):
        with self.assertRaises(InvalidArgument) as c:
            fl.parse_fleet(text, 'f.yaml', CONFIG)
        return c.exception.message if hasattr(c.exception, 'message') else str(c.exception)

    def test_refusals_name_the_field_and_the_limit(self):
        cases = [
            ('vehicles: {2a: {}}', 'vehicles.2a: the name must be a letter'),
            ('vehicles: {a: {type: nosuch}}', 'vehicles.a.type: nosuch has no'),
            ('vehicles: {a: {start: [0, 0]}}', 'vehicles.a.start: expected [x, y, z]'),
            ('vehicles: {a: {start: [0, .nan, 0]}}', 'vehicles.a.start: expected [x, y, z], three finite numbers'),
            ('vehicles: {a: {start_yaw_deg: 400}}', 'vehicles.a.start_yaw_deg: expected a number in [-360, 360]'),
            ('vehicles: {a: {start: [0, 0, 0]}, b: {start: [0.1, 0, 0]}}', 'are 0.1 m apart (at least 0.3 m)'),
            ('vehicles: {a: {scenario: nosuch.yaml}}', 'vehicles.a.scenario: no file'),
            ('vehicles: {}', 'vehicles: 0 given, expected 1 .. 64'),
            ('[a, b]', 'expected a mapping with one key, vehicles'),
            ('vehicles: {a: {}}\nextra: 1', 'expected a mapping with one key, vehicles'),
        ]
        for text, expected in cases:
            self.assertIn(expected, self.refusal(text), text)


class Launch(unittest.TestCase):
    def setUp(self):
        self.fleet = fl.load_fleet(os.path.join(CONFIG, 'swarms', 'four.yaml'), CONFIG)
        text = fl.launch_xml(self.fleet, '/x/chain.launch', 'lockstep', '/tmp/t', {'nodes_required': 'false'}, '',
                             [('swarm', 'kestrel_py', 'swarm_test.py', 'f.yaml', 900.0)])
        self.doc = xml.dom.minidom.parseString(text)

    def args(self):
        out = []
        for inc in self.doc.getElementsByTagName('include'):
            self.assertEqual(inc.getAttribute('file'), '/x/chain.launch')
            out.append({a.getAttribute('name'): a.getAttribute('value') for a in inc.getElementsByTagName('arg')})
        return out

    def test_one_chain_per_vehicle_each_in_its_own_slot(self):
        a = self.args()
        self.assertEqual([x['name'] for x in a], ['a', 'b', 'c', 'd'])
        self.assertEqual([x['slot'] for x in a], ['0', '1', '2', '3'])
        self.assertEqual([x['vehicle'] for x in a], ['ardrone'] * 4)
        self.assertEqual(a[1]['start_position'], '[0.5, -0.5, 0.0]')
        self.assertEqual([x['timing_dir'] for x in a], ['/tmp/t/a', '/tmp/t/b', '/tmp/t/c', '/tmp/t/d'])
        self.assertTrue(all(x['nodes_required'] == 'false' for x in a))

    def test_one_clock_and_every_other_vehicle_a_peer(self):
        a = self.args()
        self.assertEqual([x['publish_clock'] for x in a], ['true', 'false', 'false', 'false'])
        self.assertEqual(a[0]['peers'], 'b,c,d')
        self.assertEqual(a[2]['peers'], 'a,b,d')

    def test_the_test_element(self):
        t = self.doc.getElementsByTagName('test')
        self.assertEqual(len(t), 1)
        self.assertEqual(t[0].getAttribute('type'), 'swarm_test.py')
        self.assertEqual(t[0].getAttribute('args'), 'f.yaml')


class Rviz(unittest.TestCase):
    def test_every_vehicle_gets_its_displays_and_shared_ones_stay_single(self):
        with open(os.path.join(ROOT, 'rviz', 'demo.rviz')) as f:
            template = f.read()
        single = yaml.safe_load(template)['Visualization Manager']['Displays']
        per_vehicle = [d for d in single if fl._is_vehicle_display(d)]
        self.assertGreater(len(per_vehicle), 3)
        doc = yaml.safe_load(fl.rviz_config(template, ['a', 'b']))
        displays = doc['Visualization Manager']['Displays']
        self.assertEqual(len(displays), len(single) + len(per_vehicle))
        text = yaml.safe_dump(displays)
        self.assertNotIn('ardrone', text)
        for n in ('a', 'b'):
            self.assertIn('/%s/markers' % n, text)
            self.assertIn('%s/base_link' % n, text)
        tools = yaml.safe_dump(doc['Visualization Manager']['Tools'])
        self.assertIn('/a/move_base_simple/goal', tools)
        view = doc['Visualization Manager']['Views']['Current']
        self.assertEqual(view['Target Frame'], 'a/base_link',
                         'the camera should follow the first vehicle (got %r)' % view['Target Frame'])
        for n in ('a', 'b'):
            self.assertIn('/%s/rotor_markers' % n, text)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_fleet', '__main__')
