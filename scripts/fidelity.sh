#!/usr/bin/env bash
# The fidelity table of docs/simulator.md ("Fidelity against the thesis (Ch. 7)", issue 17 item 4):
# the thesis's experiments of Ch. 7 re-run on the simulator, each quantity measured the way the
# thesis measured it, then the table (markdown) and the evidence behind each row.
#   1. the moves of Eq. 7.1, 7.3 and 7.4 (`move --csv`: set-point x_d, forward kinematics x̂ and
#      the plant's inertial pose, which is what the thesis's IR cameras see), Eq. 7.4 with no
#      shaper, the notch and ZV (Fig. 7.8), and a few more unshaped moves for the standstill error
#      — with the thesis's PD+ (a copy of the configuration in OUT without controller.yaml's
#      friction_compensation, which the thesis did not have);
#   2. `simulate --log` (200 amateur throws at T20, seed 1) in four variants: the shipped
#      configuration and the thesis's catch configuration (Table A.3: no input shaping), each with
#      the shipped thrower (release at z 1.9–2.1 m) and with the release moved to z 2.1–2.3 m
#      (what the thesis's own timeline of Sect. 7.4 implies; a copy of the configuration in OUT
#      with thrower.yaml's amateur `release.z` changed, nothing else). Each throw log is exported
#      (`export --csv`) and read: detection against the true dart's crossing of ẑ_D = 1.8 m, the
#      estimate at the detecting frame, and when the board (set-point, forward kinematics,
#      inertial pose) was last farther than runtime.yaml's settle tolerances (1 mm / 5 mrad) from
#      where it was at the impact.
# Usage: scripts/fidelity.sh [OUT=/tmp/fidelity]; DARTCATCH_CLI (binary), CONFIG (configuration
# folder, default resources/config), THROWS (200), KEEP_LOGS=1 keeps the throw logs (≈ 2.5 MB
# each). Takes ≈ 16–20 min on the 2-core VM (the throw logs are written and read single-threaded).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-/tmp/fidelity}
cli=${DARTCATCH_CLI:-build/release/app/dartcatch-cli}
cfg=${CONFIG:-resources/config}
throws=${THROWS:-200}
mkdir -p "$out"
run() { "$cli" --config "$cfg" "$@"; }

# 1. The moves (Sect. 7.2, 7.3), with the thesis's controller.
thesis="$out/config_thesis"
rm -rf "$thesis" && mkdir -p "$thesis" && cp "$cfg"/*.yaml "$thesis"/
sed -i '/^friction_compensation:/,/^$/d' "$thesis/controller.yaml"
! grep -q friction_compensation "$thesis/controller.yaml"
thesis_run() { "$cli" --config "$thesis" "$@"; }
for s in none notch zv; do
  thesis_run move --shaper "$s" --to 0.1,0,0 --time 1.5 --csv "$out/move74_$s.csv" >/dev/null
done
thesis_run move --shaper none --to 0.2,0.2,0 --time 1.5 --csv "$out/move71.csv" >/dev/null
thesis_run move --shaper none --to 0,0,1.5707963267948966 --time 1.5 --csv "$out/move73.csv" >/dev/null
thesis_run move --shaper none --json - >"$out/moves_none.json"
still="0,0.1,0 0,-0.1,0 0.1,0,0 -0.1,0.1,0 0.1,-0.2,0 0,-0.0005,0 0,-0.002,0 0,0,0.5 0,0,-0.5 0.1,0.1,0.3"
for to in $still; do
  thesis_run move --shaper none --to "$to" --time 1.5 --csv "$out/still_$to.csv" >/dev/null
done

# 2. The catches (Sect. 7.4), with the configuration itself.
far="$out/config_far"
rm -rf "$far" && mkdir -p "$far" && cp "$cfg"/*.yaml "$far"/
sed -i '0,/z: \[1.9, 2.1\]/s//z: [2.1, 2.3]/' "$far/thrower.yaml"
grep -q 'z: \[2.1, 2.3\]' "$far/thrower.yaml"

cat >"$out/throws.py" <<'EOF'
# One `simulate --log DIR` set: per throw the Sect. 7.4 timeline, from the exported throw logs.
import csv, json, math, os, subprocess, sys
cli, d, keep = sys.argv[1], sys.argv[2], sys.argv[3] == '1'
TOL, ATOL = 1e-3, 5e-3  # runtime.yaml settle_tolerance, settle_angle_tolerance [m, rad]
CYCLE = 125e-6          # controller.yaml rate 8 kHz
res = []
for s in csv.DictReader(open(os.path.join(d, 'session.csv'))):
    h5 = os.path.join(d, s['file']); stem = h5[:-3]
    subprocess.run([cli, 'export', '--csv', '--force', h5, '--out', d], check=True, capture_output=True)
    t0 = float(s['start_time_s'])  # session.csv times are relative to the episode's start
    rel, imp = float(s['release_s']) + t0, float(s['impact_s']) + t0
    det, fvp = float(s['detected_s']) + t0, float(s['first_valid_prediction_s']) + t0
    sp_done = float(s['board_settled_s']) + t0  # the engine's "board at rest": shaped x_d
    cyc = []
    with open(stem + '_cycles.csv') as fh:
        r = csv.reader(fh); ix = {k: i for i, k in enumerate(next(r))}
        cols = [ix['true_pose/%d' % i] for i in range(3)] + [ix['measured_pose/%d' % i] for i in range(3)]
        for row in r:
            t = float(row[ix['time']])
            if t > imp: break
            if t >= rel - 0.2: cyc.append((t, [float(row[i]) for i in cols]))
    def done(k):  # last cycle the pose (k = 0: inertial truth, 3: forward kinematics) was off
        end, last = cyc[-1][1][k:k + 3], cyc[0][0]
        for t, p in cyc:
            if math.hypot(p[k] - end[0], p[k + 1] - end[1]) > TOL or abs(p[k + 2] - end[2]) > ATOL: last = t
        return last
    # Frames: the estimate is at the capture time; the frame's truth is the dart at the control
    # cycle that took the frame in (SimWorld::fill_truth), i.e. ceil(arrival / T_s) T_s.
    fr = []
    with open(stem + '_frames.csv') as fh:
        r = csv.reader(fh); ix = {k: i for i, k in enumerate(next(r))}
        for row in r:
            if row[ix['has_truth']] != '1': continue
            ta = math.ceil(int(row[ix['arrival_time_ns']]) * 1e-9 / CYCLE - 1e-6) * CYCLE
            fr.append((float(row[ix['time']]), ta, int(row[ix['throw_state']]), float(row[ix['state/2']]),
                       float(row[ix['state/5']]), float(row[ix['true_state/2']]), float(row[ix['true_state/5']])))
    truth = sorted((f[1], f[5], f[6]) for f in fr)
    def at(t, k):
        for a, b in zip(truth, truth[1:]):
            if a[0] <= t <= b[0]:
                return a[k] + (b[k] - a[k]) * (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else a[k]
        return float('nan')
    cross = next(a[0] + (a[1] - 1.8) * (b[0] - a[0]) / (a[1] - b[1])
                 for a, b in zip(truth, truth[1:]) if a[0] > rel - 0.01 and a[1] >= 1.8 > b[1])
    f = next(f for f in fr if f[2] >= 2 and f[0] >= rel - 0.01)  # first frame airborne (ThrowState)
    res.append(dict(index=int(s['index']), release_z=at(rel, 1), release_vz=at(rel, 2),
                    detection=det - rel, crossing=cross - rel, detecting_capture=f[0] - rel,
                    z_at_detecting=at(f[0], 1), vz_at_detecting=at(f[0], 2),
                    zhat_minus_z=f[3] - at(f[0], 1), vzhat_over_vz=f[4] / at(f[0], 2),
                    first_prediction=fvp - rel, impact=imp - rel, setpoint_done=sp_done - rel,
                    true_done=done(0) - rel, fk_done=done(3) - rel))
    for ext in ('_cycles.csv', '_frames.csv', '_events.csv'): os.remove(stem + ext)
    if not keep: os.remove(h5)
json.dump(res, open(d + '.analysis.json', 'w'), indent=0)
EOF

for world in nominal far; do
  for shaper in zv none; do
    set_dir="$out/throws_${world}_$shaper"
    rm -rf "$set_dir"
    c="$cfg"; [ "$world" = far ] && c="$far"
    "$cli" --config "$c" simulate --seed 1 --target T20 --throws "$throws" --shaper "$shaper" \
      --detail --json - --log "$set_dir" >"$set_dir.json"
    python3 "$out/throws.py" "$cli" "$set_dir" "${KEEP_LOGS:-0}"
  done
done

# 3. The table.
python3 - "$out" "$still" <<'EOF'
import cmath, csv, json, math, statistics as st, sys
out, still = sys.argv[1], sys.argv[2].split()
def load(p):
    with open(p) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
def rest_time(R, key, goal):  # the set-point's last move: from here on within 10 µm of the goal
    t = None
    for r in R:
        if abs(r[key] - goal) > 1e-5: t = None
        elif t is None: t = r['t']
    return t
def first_within(R, key, goal, tol):
    return next((r['t'] for r in R if abs(r[key] - goal) <= tol), float('nan'))
rows, ev = [], []
def row(q, thesis, src, sim, how, bound=False):
    if thesis is None: ratio = verdict = '—'
    else:
        ratio = '%.2f' % (sim / thesis)
        verdict = 'yes' if 0.8 <= sim / thesis <= 1.2 else 'no'
        if bound: verdict = 'below the bound' if sim < thesis else 'no'
    rows.append((q, src, sim, how, ratio, verdict))

# Eq. 7.1: tracking error (Eq. 3.12: x from the forward kinematics) and the standstill error.
R = load(out + '/move71.csv')
e_fk = max(math.hypot(r['x_hat'] - r['xd'], r['y_hat'] - r['yd']) for r in R)
e_true = json.load(open(out + '/moves_none.json'))['moves'][0]['max_position_error_mm']
ev.append('Eq. 7.1 unshaped: max ‖e‖ (Eq. 3.12, x̂ of the forward kinematics) %.3f mm; the plant '
          'relative to the frame %.3f mm' % (e_fk * 1e3, e_true))
ey_fk, ey_true = (R[-1]['y_hat'] - 0.2) * 1e3, (R[-1]['y_true'] - 0.2) * 1e3
R3 = load(out + '/move73.csv')
ephi_fk, ephi_true = (R3[-1]['phi_hat'] - math.pi / 2) * 1e3, (R3[-1]['phi_true'] - math.pi / 2) * 1e3
ev.append('standstill after Eq. 7.1 (1.5 s): e_y %+.3f mm (FK), %+.3f mm (plant); after Eq. 7.3: '
          'e_φ %+.2f mrad (FK), %+.2f mrad (plant)' % (ey_fk, ey_true, ephi_fk, ephi_true))
for to in still:
    goal = [float(v) for v in to.split(',')]; r = load(out + '/still_%s.csv' % to)[-1]
    ev.append('  standstill after the unshaped move to (%s): e_xy (FK) %.3f mm, e_φ (FK) %+.2f mrad' % (
        to, 1e3 * math.hypot(r['x_hat'] - goal[0], r['y_hat'] - goal[1]), 1e3 * (r['phi_hat'] - goal[2])))

# Eq. 7.4: frame mode from camera − forward kinematics (x_true − x̂ ≈ the frame's displacement).
R = load(out + '/move74_none.csv'); rest = rest_time(R, 'xd', 0.1)
xf = [(r['t'], r['x_true'] - r['x_hat']) for r in R if r['t'] >= rest]
tail = [v for t, v in xf if t > xf[-1][0] - 0.5]; off = sum(tail) / len(tail)
y = [(t, v - off) for t, v in xf]
zc = []
for i in range(1, len(y)):
    if y[i - 1][1] * y[i][1] < 0:
        (t0, y0), (t1, y1) = y[i - 1], y[i]
        if not zc or t0 - zc[-1][0] > 0.02: zc.append((t0 - y0 * (t1 - t0) / (y1 - y0), i))
ext = [max(y[a[1]:b[1]], key=lambda p: abs(p[1])) for a, b in zip(zc, zc[1:])]
fd = (len(zc) - 1) / (2 * (zc[-1][0] - zc[0][0]))
ts, ls = [t for t, v in ext], [math.log(abs(v)) for t, v in ext]
mt, ml = st.mean(ts), st.mean(ls)
sigma = -sum((a - mt) * (b - ml) for a, b in zip(ts, ls)) / sum((a - mt) ** 2 for a in ts)
zeta = sigma / math.hypot(sigma, 2 * math.pi * fd)
env_rest = math.exp(ml + sigma * mt - sigma * rest)
first17 = {}
for s in ('none', 'notch', 'zv'):
    Rs = load(out + '/move74_%s.csv' % s); rs = rest_time(Rs, 'xd', 0.1)
    first17[s] = max(abs(r['x_true'] - r['x_hat']) for r in Rs if rs <= r['t'] < rs + 0.17)
ev.append('frame after the unshaped Eq. 7.4 move (x_true − x̂ from the set-point\'s rest at %.1f ms): '
          '%d half periods, f_d %.3f Hz, ζ %.4f (log-linear fit of %d extrema), ω₀ %.1f s⁻¹; first '
          'extremum %.3f mm, fitted envelope at the rest %.3f mm, largest |x_f| in the first 0.17 s '
          '%.3f mm (notch %.3f, ZV %.3f)' % (rest * 1e3, len(zc) - 1, fd, zeta, len(ext),
          math.hypot(sigma, 2 * math.pi * fd), abs(ext[0][1]) * 1e3, env_rest * 1e3,
          first17['none'] * 1e3, first17['notch'] * 1e3, first17['zv'] * 1e3))

# Eq. 7.4 move times (Fig. 7.8): the EE as the cameras see it (inertial) within 1 mm of the goal.
times = {}
for s in ('none', 'notch', 'zv'):
    Rs = load(out + '/move74_%s.csv' % s)
    times[s] = {k: first_within(Rs, k, 0.1, 1e-3) * 1e3 for k in ('x_true', 'x_hat', 'xd')}
    ev.append('Eq. 7.4, %s: inertial EE within 2 / 1 / 0.5 mm of the goal at %.1f / %.1f / %.1f ms; '
              'forward kinematics within 1 mm %.1f ms; set-point within 1 mm %.1f ms, at rest %.1f ms' % (
              s, first_within(Rs, 'x_true', 0.1, 2e-3) * 1e3, times[s]['x_true'],
              first_within(Rs, 'x_true', 0.1, 0.5e-3) * 1e3, times[s]['x_hat'], times[s]['xd'],
              rest_time(Rs, 'xd', 0.1) * 1e3))

# Eq. 7.3: cable mode in the angular velocity error (Fig. 7.5(d)): the 50–80 Hz peak of ė_φ.
def peak(R, key, t0=0.0, t1=0.25, f0=50, f1=80):
    dt = R[1]['t'] - R[0]['t']
    e = [r[key] - r['phid'] for r in R]
    s = [(e[i + 1] - e[i]) / dt for i in range(int(t0 / dt), int(t1 / dt))]
    m = st.mean(s); s = [v - m for v in s]; n = len(s)
    w = [0.5 - 0.5 * math.cos(2 * math.pi * k / (n - 1)) for k in range(n)]
    spec = [(abs(sum(w[k] * s[k] * cmath.exp(-2j * math.pi * f * k * dt) for k in range(n))), f)
            for f in [f0 + 0.5 * i for i in range(int(2 * (f1 - f0)) + 1)]]
    return max(spec)[1]
cable_true, cable_fk = peak(R3, 'phi_true'), peak(R3, 'phi_hat')
ev.append('Eq. 7.3 unshaped, 0–250 ms: largest 50–80 Hz component of ė_φ at %.1f Hz (plant), %.1f Hz '
          '(forward kinematics)' % (cable_true, cable_fk))

# The catches.
med = lambda v: st.median(v)
def pct(v, p): v = sorted(v); return v[min(len(v) - 1, int(p * len(v)))]
def dist(v, scale=1e3, fmt='%.1f'):  # median (p5, p95)
    v = [x * scale for x in v]
    return (fmt + ' (p5 ' + fmt + ', p95 ' + fmt + ')') % (med(v), pct(v, 0.05), pct(v, 0.95))
sets = {}
for w in ('nominal', 'far'):
    for s in ('zv', 'none'):
        sets[w, s] = json.load(open('%s/throws_%s_%s.analysis.json' % (out, w, s)))
def m(w, s, f): return 1e3 * med([f(o) for o in sets[w, s]])
for (w, s), a in sets.items():
    ev.append('%s thrower, shaper %s, %d throws (medians, ms after the release): release z %.0f mm at '
              '%.2f m/s; true dart at ẑ 1.8 m %.1f, detecting frame captured %.1f, detected %.1f '
              '(ẑ − z at that capture %+.2f mm, v̂_z/v_z %.3f); first valid prediction %.1f (%.1f '
              'after the detection); impact %.1f; done before the impact: set-point %.1f, forward '
              'kinematics %.1f, inertial %.1f; first valid prediction → forward kinematics done %.1f' % (
              w, s, len(a), 1e3 * med([o['release_z'] for o in a]), -med([o['release_vz'] for o in a]),
              m(w, s, lambda o: o['crossing']), m(w, s, lambda o: o['detecting_capture']),
              m(w, s, lambda o: o['detection']), m(w, s, lambda o: o['zhat_minus_z']),
              med([o['vzhat_over_vz'] for o in a]), m(w, s, lambda o: o['first_prediction']),
              m(w, s, lambda o: o['first_prediction'] - o['detection']), m(w, s, lambda o: o['impact']),
              m(w, s, lambda o: o['impact'] - o['setpoint_done']), m(w, s, lambda o: o['impact'] - o['fk_done']),
              m(w, s, lambda o: o['impact'] - o['true_done']), m(w, s, lambda o: o['fk_done'] - o['first_prediction'])))

a = sets['nominal', 'zv']
ev.append('nominal thrower, shaper zv, spread (ms after the release unless stated): detection %s; '
          'detection − true crossing %s; ẑ − z at the detecting capture %s mm; true z there %s mm; '
          'detection → first valid prediction %s; first valid prediction %s; flight %s; board done '
          'before the impact (forward kinematics) %s' % (
          dist([o['detection'] for o in a]), dist([o['detection'] - o['crossing'] for o in a]),
          dist([o['zhat_minus_z'] for o in a], fmt='%+.2f'), dist([o['z_at_detecting'] for o in a], fmt='%.0f'),
          dist([o['first_prediction'] - o['detection'] for o in a]), dist([o['first_prediction'] for o in a]),
          dist([o['impact'] for o in a]), dist([o['impact'] - o['fk_done'] for o in a])))
vr = [o['vz_at_detecting'] / o['release_vz'] for o in a]
x = [0.1 / -o['vz_at_detecting'] * 1e3 for o in a]; y = [(o['first_prediction'] - o['detection']) * 1e3 for o in a]
mx, my = st.mean(x), st.mean(y)
slope = sum((p - mx) * (q - my) for p, q in zip(x, y)) / sum((p - mx) ** 2 for p in x)
res = st.pstdev([q - my - slope * (p - mx) for p, q in zip(x, y)])
ev.append('  v_z at the detecting frame / at the release: %.4f … %.4f; detection → first valid '
          'prediction = %.2f ms + %.3f × (0.1 m / v_z) (least squares over %d throws, residual σ %.2f ms); '
          '0.1 m / v_z median %.1f ms' % (min(vr), max(vr), my - slope * mx, slope, len(a), res, med(x)))
moves = json.load(open(out + '/throws_nominal_zv.json'))['throws_detail']
tr = [math.hypot(t['move_to']['x_mm'] - t['move_from']['x_mm'], t['move_to']['y_mm'] - t['move_from']['y_mm']) for t in moves]
rot = [abs(t['move_to']['phi_deg'] - t['move_from']['phi_deg']) for t in moves]
ev.append('  the catches\' moves (simulate --detail move_from → move_to): translation %s mm, |rotation| %s°, '
          '%d of %d at prediction.yaml phi_max' % (dist(tr, 1, '%.0f'), dist(rot, 1), sum(r > 29.7 for r in rot), len(rot)))

row('tracking error, Eq. 7.1 (max ‖e‖, Eq. 3.12)', 1.5, '< 1.5 mm (Sect. 7.2.1, Fig. 7.3(c))', e_fk * 1e3, 'mm', bound=True)
row('standstill error e_y (static friction)', 0.5, '≈ 0.5 mm before the move (Sect. 7.2.1)', abs(ey_fk), 'mm, after Eq. 7.1')
row('standstill error e_φ (static friction)', 8.0, '≈ 8 mrad before and after (Sect. 7.2.2)', abs(ephi_fk), 'mrad, after Eq. 7.3')
row('frame mode f_d', 5.87, '5.87 Hz (Eq. 7.6)', fd, 'Hz')
row('frame mode ζ', 0.0373, '0.0373 (Eq. 7.5)', zeta, '')
row('frame residual amplitude, unshaped Eq. 7.4', 1.58, 'A = 1.58 mm (Eq. 7.5)', first17['none'] * 1e3, 'mm')
row('frame residual, ZV / notch', None, '"greatly reduced" (Fig. 7.9)', first17['zv'] * 1e3, 'mm (ZV)')
row('move time Eq. 7.4, no shaper', 110, '≈ 110 ms (Fig. 7.8(a))', times['none']['x_true'], 'ms')
row('move time Eq. 7.4, notch', 220, '≈ 220 ms (Fig. 7.8(b))', times['notch']['x_true'], 'ms')
row('move time Eq. 7.4, ZV', 190, '≈ 190 ms (Fig. 7.8(c))', times['zv']['x_true'], 'ms')
row('cable mode (ė_φ of Eq. 7.3)', 65, '60–70 Hz (Sect. 7.2.2, Fig. 7.5(d))', cable_true, 'Hz')
row('release → detection', 80, '≈ 80 ms (Sect. 7.4, Fig. 7.11)', m('nominal', 'zv', lambda o: o['detection']), 'ms')
row('detection → first valid prediction', 15, '≈ 15 ms (Sect. 7.4, Fig. 7.13(a))',
    m('nominal', 'zv', lambda o: o['first_prediction'] - o['detection']), 'ms')
row('release → first valid prediction', 95, '≈ 80 + 15 ms (Sect. 7.4)', m('nominal', 'zv', lambda o: o['first_prediction']), 'ms')
row('flight time', 400, '≈ 400 ms (Sect. 7.4)', m('nominal', 'zv', lambda o: o['impact']), 'ms')
row('board done before the impact', 130, '≈ 130 ms (Sect. 7.4, Fig. 7.13(b)–(d))',
    m('nominal', 'zv', lambda o: o['impact'] - o['fk_done']), 'ms (forward kinematics)')
print('| quantity | thesis | simulator | ratio | within ±20 %? |')
print('|---|---|---|---|---|')
for q, src, sim, how, ratio, verdict in rows:
    print('| %s | %s | %.4g %s | %s | %s |' % (q, src, sim, how, ratio, verdict))
print()
for e in ev: print('- ' + e)
EOF
