#!/usr/bin/python3
"""Report of the `esc` benchmark: markdown tables and an SVG plot (no
plotting library needed) from kestrel_esc_bench's JSON and step traces.

usage: esc_report.py ESC_JSON STEP_CSV OUT_MD OUT_SVG
"""
import csv
import json
import sys

MODES = ('open_loop', 'speed', 'thrust')
COLOURS = {'open_loop': '#888888', 'speed': '#1f77b4', 'thrust': '#d62728', 'setpoint': '#000000'}


def fmt(x, spec):
    return 'n/a' if x is None else format(x, spec)


def table(rows, first):
    out = ['| %s | rise time 10-90 %% | overshoot | steady error | error in 2 m/s updraft | error in 4 m/s updraft |' % first,
           '|---|---|---|---|---|---|']
    for name, f in rows:
        rise = 'n/a' if f['rise_time_s'] is None else '%.0f ms' % (1000 * f['rise_time_s'])
        out.append('| %s | %s | %s %% | %s %% | %s %% | %s %% |' % (
            name, rise, fmt(f['overshoot_pct'], '.1f'), fmt(f['steady_error_pct'], '.2f'),
            fmt(f['updraft_2ms_error_pct'], '.2f'), fmt(f['updraft_4ms_error_pct'], '.2f')))
    return '\n'.join(out)


def svg_plot(trace_csv, res, path):
    with open(trace_csv) as f:
        rows = list(csv.DictReader(f))
    t0, t1 = 1.95, 2.30  # around the step at t = 2 s
    rows = [r for r in rows if t0 <= float(r['t']) <= t1]
    W, H, L, R, T, B = 900, 380, 60, 20, 30, 45
    pw = 540  # width of the step panel
    ymin, ymax = 0.55, 1.0

    def x(t):
        return L + (t - t0) / (t1 - t0) * (pw - L - 10)

    def y(v):
        return T + (ymax - v) / (ymax - ymin) * (H - T - B)

    s = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
         '<rect width="100%" height="100%" fill="white"/>',
         '<text x="%d" y="18" font-size="14">Per-rotor thrust step 0.6 -> 0.9 N (AR.Drone electromechanical motor)</text>' % L]
    for v in (0.6, 0.7, 0.8, 0.9, 1.0):
        s.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/>' % (L, pw - 10, y(v), y(v)))
        s.append('<text x="%d" y="%.1f" text-anchor="end">%.1f</text>' % (L - 5, y(v) + 4, v))
    for k in range(0, 8):
        t = 1.95 + 0.05 * k
        s.append('<text x="%.1f" y="%d" text-anchor="middle">%.0f</text>' % (x(t), H - B + 15, (t - 2.0) * 1000))
    s.append('<text x="%d" y="%d" text-anchor="middle">time after the step [ms]</text>' % ((L + pw) // 2, H - 8))
    s.append('<text x="15" y="%d" transform="rotate(-90 15 %d)" text-anchor="middle">thrust [N]</text>' % (H // 2, H // 2))
    series = [('setpoint', 'thrust_setpoint')] + [(m, m + '_thrust') for m in MODES]
    for name, col in series:
        pts = ' '.join('%.1f,%.1f' % (x(float(r['t'])), y(float(r[col]))) for r in rows)
        dash = ' stroke-dasharray="4 3"' if name == 'setpoint' else ''
        s.append('<polyline fill="none" stroke="%s" stroke-width="1.6"%s points="%s"/>' % (COLOURS[name], dash, pts))
    for i, name in enumerate(('setpoint',) + MODES):
        yy = y(0.62) - 16 * (3 - i)
        s.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="%s" stroke-width="2"/>' % (pw - 150, pw - 125, yy, yy, COLOURS[name]))
        s.append('<text x="%d" y="%.1f">%s</text>' % (pw - 120, yy + 4, name))
    # Bar panel: steady thrust error in the updrafts.
    bx, bw = pw + 50, W - pw - 50 - R
    s.append('<text x="%d" y="18" font-size="14">Steady thrust error in an updraft</text>' % bx)
    emax = max(max(res[m]['updraft_4ms_error_pct'] or 0, res[m]['updraft_2ms_error_pct'] or 0) for m in MODES)
    emax = max(5.0, 5.0 * int(emax / 5.0 + 1))

    def by(v):
        return T + (emax - v) / emax * (H - T - B)
    for v in range(0, int(emax) + 1, 5 if emax <= 40 else 10):
        s.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/>' % (bx, bx + bw, by(v), by(v)))
        s.append('<text x="%d" y="%.1f" text-anchor="end">%d %%</text>' % (bx - 4, by(v) + 4, v))
    group = bw / 2.0
    for g, (key, label) in enumerate((('updraft_2ms_error_pct', '2 m/s'), ('updraft_4ms_error_pct', '4 m/s'))):
        for i, m in enumerate(MODES):
            v = res[m][key] or 0.0
            x0 = bx + g * group + 12 + i * (group - 24) / 3.0
            s.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s"/>' % (
                x0, by(v), (group - 24) / 3.0 - 4, by(0) - by(v), COLOURS[m]))
            s.append('<text x="%.1f" y="%.1f" text-anchor="middle" font-size="10">%.1f</text>' % (
                x0 + ((group - 24) / 3.0 - 4) / 2, by(v) - 3, v))
        s.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' % (bx + g * group + group / 2, H - B + 15, label))
    s.append('</svg>')
    with open(path, 'w') as f:
        f.write('\n'.join(s) + '\n')


def main():
    res_path, trace_csv, md_path, svg_path = sys.argv[1:5]
    with open(res_path) as f:
        res = json.load(f)
    idn = res['identification']
    md = ['## esc', '',
          'One rotor of the AR.Drone on a simulated thrust stand: electromechanical motor, blade-element/momentum',
          'rotor, speed and power readings with noise (2 rad/s, 0.1 W). The ESC is identified first by the static',
          'thrust test at zero airspeed: k_F %.5g (truth %.5g), k_M %.5g (truth %.5g), command map' % (
              idn['thrust_coefficient'], idn['truth_thrust_coefficient'], idn['torque_coefficient'], idn['truth_torque_coefficient']),
          'w = %.4f n + %.2f rad/s, motor lag %.1f ms.' % (idn['speed_per_command'], idn['speed_at_zero_command'],
                                                       1000 * idn['motor_time_constant_s']),
          'Step 0.6 -> 0.9 N at zero airspeed; updraft runs hold the hover thrust %.3f N for 3 s.' % res['hover_thrust_n'], '',
          table([(m, res[m]) for m in MODES], 'mode'), '',
          'With the ESC\'s thrust coefficient 10 % high (every mode converts thrust through it):', '',
          table([(m, res['thrust_coefficient_10pct_off'][m]) for m in MODES], 'mode'), '',
          'Thrust mode with one estimator constant 10 % high at a time:', '',
          table(list(res['thrust_mode_constant_10pct_off'].items()), 'constant 10 % high'), '',
          '![ESC modes](esc_step.svg)', '']
    with open(md_path, 'w') as f:
        f.write('\n'.join(md))
    svg_plot(trace_csv, res, svg_path)


if __name__ == '__main__':
    main()
