"""One function per plot, and PLOTS: the table of plots, the signals each
needs (all of `required`, at least one of `any_of`), what it draws when it has
them (`optional`), and how many axes it makes for a given input.

Each function takes the FlightData and returns (figure, [axes]); the axes are
what save_png records in the PNG's text metadata, so a test can check that
every axes was drawn.
"""
import json

import matplotlib

matplotlib.use('Agg')  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES_HEIGHT_IN = 2.2
WIDTH_IN = 11.0
DPI = 100
SUPTITLE_IN = 0.25      # height kept for the figure's title [in]
BACKGROUND = '#ffffff'   # inside every axes: what the PNG test calls "not drawn"

# Where each signal comes from, for the index's "skipped: ..." lines.
SIGNAL_SOURCES = {
    'position': 'px, py, pz of a tick log',
    'reference_position': 'ref_px.. of a batch log (kestrel_batch --log), or the flight status in a recording\'s ros.bag',
    'attitude': 'qw.. of a tick log, or truth_attitude_* of imu.csv',
    'attitude_setpoint': 'attitude_* of attitude_setpoint.csv (LCM)',
    'reference_yaw': 'ref_yaw of a batch log',
    'angular_velocity': 'wx.. of a tick log, or truth_angular_velocity_* of imu.csv',
    'gyro': 'gyro_* of imu.csv (LCM)',
    'rate_feedforward': 'angular_velocity_* of attitude_setpoint.csv (LCM)',
    'thrust_setpoint': 'thrust_sp* of a batch log, thrust_* of rotor_thrust_setpoint.csv, or the ESC telemetry in ros.bag',
    'thrust_estimate': 'the ESC telemetry (esc/telemetry) in a recording\'s ros.bag',
    'rotor_speed': 'rotor_speed* of a tick log, or speed_* of rotor_feedback.csv',
    'speed_setpoint': 'speed_setpoint_* of motor_command.csv (LCM)',
    'motor_command': 'motor_command* of a tick log, or command_* of motor_command.csv',
    'horizon': 'horizon of state_estimate.csv (LCM)',
    'latency_estimate': 'est_latency of a batch log',
    'estimate_position': 'est_p* of a batch log, or position_* of state_estimate.csv',
    'timing': 'NODE.json files of timing_dir:=DIR (docs/realtime.md)',
    'intervals': 'log_utime of the link CSVs (kestrel_lcm_to_csv)',
}

TIMING_METRICS = ('period_jitter_us', 'compute_us', 'imu_to_motor_us', 'imu_to_motor_loop_us', 'setpoint_age_ticks')
QUANTILES = (('p50', 'p50'), ('p99', 'p99'), ('p999', 'p99.9'), ('max', 'max'))


def quaternion_to_euler(q):
    """Roll, pitch, yaw [rad] of (w, x, y, z) body -> world quaternions (N, 4):
    the Z-Y-X (yaw, pitch, roll) sequence; yaw unwrapped for plotting."""
    with np.errstate(invalid='ignore', divide='ignore'):   # an all-zero row (no setpoint yet) becomes NaN
        q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.unwrap(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    return np.column_stack([roll, pitch, yaw])


def _figure(n_axes, title, sharex=True):
    fig, axes = plt.subplots(n_axes, 1, figsize=(WIDTH_IN, 1.0 + AXES_HEIGHT_IN * n_axes), dpi=DPI, sharex=sharex,
                             squeeze=False)
    axes = list(axes[:, 0])
    for ax in axes:
        ax.set_facecolor(BACKGROUND)
    fig.suptitle(title)
    return fig, axes


def _readable_y(ax):
    """Plain tick labels, and a constant signal shown as a flat line in a
    visible span rather than as the rounding noise of its last digits."""
    ax.ticklabel_format(axis='y', useOffset=False, style='plain')
    lo, hi = ax.get_ylim()
    mid = 0.5 * (lo + hi)
    if hi - lo < 1e-6 * max(1.0, abs(mid)):
        pad = 0.05 * abs(mid) if mid != 0 else 1.0
        ax.set_ylim(mid - pad, mid + pad)


def _finish(fig, axes, xlabel='sim time [s]'):
    axes[-1].set_xlabel(xlabel)
    for ax in axes:
        if ax.get_yscale() == 'linear':
            _readable_y(ax)
        handles = ax.get_legend_handles_labels()[0]
        if handles:
            # Beside the axes, not over the data.
            ax.legend(loc='upper left', bbox_to_anchor=(1.005, 1.0), fontsize='small', borderaxespad=0.0)
    fig.tight_layout(rect=(0, 0, 1, 1 - SUPTITLE_IN / fig.get_figheight()))   # the title's strip kept free
    return fig, axes


def plot_position(d):
    p = d.signals['position']
    ref = d.signals.get('reference_position')
    est = d.signals.get('estimate_position')
    fig, axes = _figure(3, 'Position against reference')
    for i, (ax, name) in enumerate(zip(axes, 'xyz')):
        ax.plot(p.t, p.values[:, i], color='C0', label='true')
        if est is not None:
            ax.plot(est.t, est.values[:, i], color='C2', linewidth=0.8, label='predicted')
        if ref is not None:
            ax.plot(ref.t, ref.values[:, i], color='C1', linestyle='--', label='reference')
        ax.set_ylabel('%s [m]' % name)
    return _finish(fig, axes)


def tracking_error(d):
    """Position minus reference at the position's times (reference interpolated
    where they come from different files), (N, 3), and those times."""
    p, ref = d.signals['position'], d.signals['reference_position']
    r = np.column_stack([np.interp(p.t, ref.t, ref.values[:, i], left=np.nan, right=np.nan) for i in range(3)])
    return p.t, p.values - r


def plot_tracking_error(d):
    t, e = tracking_error(d)
    norm = np.linalg.norm(e, axis=1)
    fig, axes = _figure(2, 'Tracking error (true position - reference)')
    if np.isfinite(norm).any():
        label = '|e|, RMS %.3f m, max %.3f m' % (np.sqrt(np.nanmean(norm ** 2)), np.nanmax(norm))
    else:
        label = '|e|: the reference does not overlap the position in time'
    axes[0].plot(t, norm, color='C3', label=label)
    axes[0].set_ylabel('|e| [m]')
    for i, name in enumerate('xyz'):
        axes[1].plot(t, e[:, i], color='C%d' % i, label='e_%s' % name)
    axes[1].set_ylabel('e [m]')
    return _finish(fig, axes)


def plot_attitude(d):
    a = d.signals['attitude']
    sp = d.signals.get('attitude_setpoint')
    euler = np.degrees(quaternion_to_euler(a.values))
    fig, axes = _figure(3, 'Attitude against setpoint (Z-Y-X Euler angles)')
    sp_euler = np.degrees(quaternion_to_euler(sp.values)) if sp is not None else None
    ref_yaw = d.signals.get('reference_yaw')
    for i, (ax, name) in enumerate(zip(axes, ('roll', 'pitch', 'yaw'))):
        ax.plot(a.t, euler[:, i], color='C0', label='true')
        if sp_euler is not None:
            ax.plot(sp.t, sp_euler[:, i], color='C1', linestyle='--', label='setpoint')
        if name == 'yaw' and ref_yaw is not None:
            ax.plot(ref_yaw.t, np.degrees(ref_yaw.values[:, 0]), color='C2', linestyle=':', label='reference yaw')
        ax.set_ylabel('%s [deg]' % name)
    return _finish(fig, axes)


def plot_body_rates(d):
    w = d.signals['angular_velocity']
    gyro = d.signals.get('gyro')
    ff = d.signals.get('rate_feedforward')
    fig, axes = _figure(3, 'Body rates (body FLU)')
    for i, (ax, name) in enumerate(zip(axes, ('p (x)', 'q (y)', 'r (z)'))):
        if gyro is not None:
            ax.plot(gyro.t, gyro.values[:, i], color='C7', linewidth=0.6, label='gyro')
        ax.plot(w.t, w.values[:, i], color='C0', label='true')
        if ff is not None:
            ax.plot(ff.t, ff.values[:, i], color='C1', linestyle='--', label='feed-forward')
        ax.set_ylabel('%s [rad/s]' % name)
    return _finish(fig, axes)


def plot_rotor_thrust(d):
    sp = d.signals['thrust_setpoint']
    est = d.signals.get('thrust_estimate')
    fig, axes = _figure(sp.width(), 'Per-rotor thrust: setpoint against the ESC\'s estimate')
    for i, ax in enumerate(axes):
        ax.plot(sp.t, sp.values[:, i], color='C1', linestyle='--', label='setpoint')
        if est is not None and i < est.width():
            ax.plot(est.t, est.values[:, i], color='C0', label='ESC estimate')
        ax.set_ylabel('rotor %d [N]' % i)
    return _finish(fig, axes)


def plot_rotor_speeds(d):
    s = d.signals['rotor_speed']
    sp = d.signals.get('speed_setpoint')
    fig, axes = _figure(1, 'Rotor speeds')
    for i in range(s.width()):
        axes[0].plot(s.t, s.values[:, i], color='C%d' % i, label='rotor %d' % i)
        if sp is not None and i < sp.width():
            axes[0].plot(sp.t, sp.values[:, i], color='C%d' % i, linestyle=':', label='rotor %d setpoint' % i)
    axes[0].set_ylabel('speed [rad/s]')
    return _finish(fig, axes)


def plot_motor_commands(d):
    c = d.signals['motor_command']
    fig, axes = _figure(1, 'Motor commands (ESC -> motors)')
    for i in range(c.width()):
        axes[0].plot(c.t, c.values[:, i], color='C%d' % i, label='rotor %d' % i)
    axes[0].set_ylabel('command [vehicle units]')
    return _finish(fig, axes)


PREDICTOR_SIGNALS = (('horizon', 'prediction horizon [ms]'), ('latency_estimate', 'latency estimate [ms]'))


def plot_predictor(d):
    present = [(n, label) for n, label in PREDICTOR_SIGNALS if d.has(n)]
    fig, axes = _figure(len(present), 'Predictor: horizon and latency estimate')
    for ax, (name, label) in zip(axes, present):
        s = d.signals[name]
        ax.plot(s.t, 1e3 * s.values[:, 0], color='C4', linewidth=0.5, label='%s, every sample' % name)
        # The horizon saws between motion-capture samples (5 ms at 200 Hz):
        # over a whole flight that is a band; its window mean shows the trend.
        t_mean, v_mean = window_mean(s.t, s.values[:, 0], MEAN_WINDOW_S)
        if t_mean.size > 1:
            ax.plot(t_mean, 1e3 * v_mean, color='k', linewidth=1.2, label='mean over %.1f s' % MEAN_WINDOW_S)
        ax.set_ylabel(label)
    return _finish(fig, axes)


MEAN_WINDOW_S = 0.1


def window_mean(t, v, window):
    """(window centres, mean of the finite values in each) over consecutive windows of `window` seconds."""
    ok = np.isfinite(t) & np.isfinite(v)
    t, v = t[ok], v[ok]
    if t.size == 0:
        return t, v
    k = np.floor((t - t[0]) / window).astype(int)
    counts = np.bincount(k)
    sums = np.bincount(k, weights=v)
    used = counts > 0
    return t[0] + (np.nonzero(used)[0] + 0.5) * window, sums[used] / counts[used]


def timing_nodes(d, metric):
    """The nodes that measured `metric` (a histogram with samples in it)."""
    return sorted(n for n, j in d.timing.items() if isinstance(j.get(metric), dict) and j[metric].get('count', 0) > 0)


def timing_metrics(d):
    return [m for m in TIMING_METRICS if timing_nodes(d, m)]


def plot_loop_timing(d):
    """Grouped bars, one group per node, of the quantiles the timing JSON keeps
    (its histogram is summarised there as p50, p99, p99.9 and max)."""
    metrics = timing_metrics(d)
    fig, axes = _figure(len(metrics), 'Loop timing (quantiles of each node\'s histogram)', sharex=False)
    for ax, metric in zip(axes, metrics):
        nodes = timing_nodes(d, metric)
        width = 0.8 / len(QUANTILES)
        top = 1.0
        for k, (key, label) in enumerate(QUANTILES):
            values = [max(float(d.timing[n][metric][key]), 0.0) for n in nodes]
            top = max([top] + values)
            ax.bar(np.arange(len(nodes)) + (k - 1.5) * width, values, width, color='C%d' % k, label=label)
        ax.set_xticks(np.arange(len(nodes)))
        ax.set_xticklabels(['%s\n(n %d)' % (n, d.timing[n][metric]['count']) for n in nodes], fontsize='small')
        ax.set_xlim(-0.5, len(nodes) - 0.5)
        ax.set_yscale('symlog', linthresh=1.0)
        ax.set_ylim(0.0, top * 3.0)
        ax.set_ylabel(metric)
    return _finish(fig, axes, xlabel='node')


def interval_links(d):
    return sorted(n[len('interval_'):] for n in d.signals if n.startswith('interval_'))


def plot_link_intervals(d):
    """Histograms of the time between two messages of each link as the recorder
    received them (log_utime): the 1 kHz links' period jitter at a listener."""
    links = interval_links(d)
    fig, axes = _figure(len(links), 'LCM link arrival intervals at the recorder (log_utime)', sharex=False)
    for ax, link in zip(axes, links):
        dt = d.signals['interval_' + link].values[:, 0]
        dt = dt[np.isfinite(dt)] if np.isfinite(dt).any() else np.zeros(1)
        ax.hist(dt, bins=100, color='C0', label='%s: p50 %.0f us, max %.0f us' % (link, np.median(dt), dt.max()))
        ax.set_yscale('log')
        ax.set_ylabel('messages')
    return _finish(fig, axes, xlabel='interval [us]')


class PlotSpec:
    """A plot: its file name, what it needs, its one-line caption, how many axes it makes."""

    def __init__(self, name, draw, caption, required=(), any_of=(), optional=(), axes=None):
        self.name = name
        self.draw = draw
        self.caption = caption
        self.required = tuple(required)
        self.any_of = tuple(any_of)
        self.optional = tuple(optional)
        self.axes = axes

    def missing(self, d):
        """The signals this input lacks for the plot, or [] when it can be drawn."""
        lacks = [s for s in self.required if not d.has(s)]
        if self.any_of and not any(d.has(s) for s in self.any_of):
            lacks.append(' or '.join(self.any_of))
        return lacks

    def expected_axes(self, d):
        return self.axes(d)


PLOTS = [
    PlotSpec('position', plot_position, 'True position per axis against the reference (and the predicted position).',
             required=['position'], optional=['reference_position', 'estimate_position'], axes=lambda d: 3),
    PlotSpec('tracking_error', plot_tracking_error, 'Distance from the reference, and its x, y, z components.',
             required=['position', 'reference_position'], axes=lambda d: 2),
    PlotSpec('attitude', plot_attitude, 'Roll, pitch, yaw (Z-Y-X) against the attitude setpoint.',
             required=['attitude'], optional=['attitude_setpoint', 'reference_yaw'], axes=lambda d: 3),
    PlotSpec('body_rates', plot_body_rates, 'Body rates p, q, r: truth, gyro and the setpoint\'s feed-forward.',
             required=['angular_velocity'], optional=['gyro', 'rate_feedforward'], axes=lambda d: 3),
    PlotSpec('rotor_thrust', plot_rotor_thrust, 'Per-rotor thrust setpoint against the ESC\'s thrust estimate.',
             required=['thrust_setpoint'], optional=['thrust_estimate'],
             axes=lambda d: d.signals['thrust_setpoint'].width()),
    PlotSpec('rotor_speeds', plot_rotor_speeds, 'Measured rotor speeds (and the ESC\'s speed setpoints).',
             required=['rotor_speed'], optional=['speed_setpoint'], axes=lambda d: 1),
    PlotSpec('motor_commands', plot_motor_commands, 'Motor commands the ESC sent, per rotor.',
             required=['motor_command'], axes=lambda d: 1),
    PlotSpec('predictor', plot_predictor, 'The predictor\'s prediction horizon and its latency estimate.',
             any_of=['horizon', 'latency_estimate'],
             axes=lambda d: sum(1 for n, _ in PREDICTOR_SIGNALS if d.has(n))),
    PlotSpec('loop_timing', plot_loop_timing, 'Loop timing quantiles per node: period jitter, compute, IMU to motor.',
             required=['timing'], axes=lambda d: len(timing_metrics(d))),
    PlotSpec('link_intervals', plot_link_intervals, 'Histogram of the arrival interval of each LCM link at the recorder.',
             required=['intervals'], axes=lambda d: len(interval_links(d))),
]


def pixel_box(extent, height):
    """A display-space box (origin bottom left) as PNG pixels [x0, y0, x1, y1] (origin top left)."""
    return [int(round(extent.x0)), int(round(height - extent.y1)), int(round(extent.x1)), int(round(height - extent.y0))]


def save_png(fig, axes, path, name):
    """Writes the PNG with, in its text metadata, the number of axes and each
    one's pixel box and its legend's (kestrel_axes, JSON), so a reader can check
    every axes has something drawn in it."""
    fig.canvas.draw()
    height = fig.canvas.get_width_height()[1]
    boxes = []
    for ax in axes:
        legend = ax.get_legend()
        boxes.append({'box': pixel_box(ax.get_window_extent(), height),
                      'legend': pixel_box(legend.get_window_extent(), height) if legend is not None else None,
                      'background': BACKGROUND})
    fig.savefig(path, dpi=DPI, metadata={'kestrel_plot': name, 'kestrel_axes_count': str(len(axes)),
                                         'kestrel_axes': json.dumps(boxes)})
    plt.close(fig)
    return len(axes)
