"""Fingerprint every number the classical chain computes, to check that a refactor changes
nothing: `python scripts/fingerprint.py before.json` on the old tree, the same on the new,
then `python scripts/fingerprint.py --compare before.json after.json`.  (A tool for
developers, not a test: it compares the code with itself.)"""
import hashlib, sys, json
if sys.argv[1:2] == ['--compare']:
    a, b = (json.load(open(f)) for f in sys.argv[2:4])
    bad = [k for k in a if a[k] != (b.get(k) if not isinstance(a[k], dict) else {kk: v for kk, v in b.get(k, {}).items() if kk in a[k]})]
    print(f'{len(a)} fingerprints, {len(bad)} differ' + ''.join(f'\n  {k}' for k in bad))
    sys.exit(1 if bad else 0)
import numpy as np
import os
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, 'src', p) for p in ('motion_common','hexapod_kinematics','motion_cueing','platform_sim','vestibular_monitor','washout_tuner')]
from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.params import WashoutParams
from motion_cueing.washout import WashoutFilter
from motion_cueing.supervisor import CueingSupervisor
from washout_tuner.bags import read_scenario, uniform
from washout_tuner.chain import evaluate_batch, Weights
from washout_tuner.genes import washout_genes, decode
from vestibular_monitor.perception import perceive_series, StreamingPerception
from platform_sim.tiers import Platform
import glob
out = {}
def h(a): return hashlib.sha256(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes()).hexdigest()[:16]
hx = Hexapod(truck_cab_hexapod())
genes = washout_genes()
pop = np.random.default_rng(3).random((5, len(genes)))
base = WashoutParams()
cands, _ = decode(genes, pop, base)
for bag in sorted(glob.glob(os.path.join(ROOT, 'bags', '*'))):
    t, u, _ = read_scenario(bag); t, u = uniform(t, u)
    for tier in ('ideal', 'linear'):
        r = evaluate_batch(cands, t, u, hx, tier, Weights(), keep_series=True, reference=base)
        out[f'{os.path.basename(bag)}:{tier}:J'] = [repr(float(v)) for v in r.j]
        out[f'{os.path.basename(bag)}:{tier}:series'] = {k: h(v) for k, v in r.series.items() if v is not None}
        r1 = evaluate_batch(WashoutParams.stack([base]), t, u, hx, tier, Weights(), keep_series=True)
        out[f'{os.path.basename(bag)}:{tier}:Jdefault'] = repr(float(r1.j[0]))
    f = WashoutFilter(base)
    ys = [f.step(0.0 if k == 0 else 0.01, u[k]) for k in range(min(len(u), 800))]
    out[f'{os.path.basename(bag)}:step'] = h([np.r_[y.position, y.rpy, y.accel] for y in ys])
    pa, pw = perceive_series(t, u[:, :3], u[:, 3:])
    out[f'{os.path.basename(bag)}:perc'] = h(np.c_[pa, pw])
    sp = StreamingPerception()
    out[f'{os.path.basename(bag)}:sperc'] = h([np.r_[sp.step(0.01, u[k, :3], u[k, 3:])] for k in range(400)])
    sup = CueingSupervisor(base)
    cmds = []
    for k in range(600):
        c, _ = sup.on_input(int(1e9) + int(k * 1.01e7 + (k % 7) * 1.3e5), u[k], k * 0.01)
        if c is not None: cmds.append(np.r_[c.position, c.rpy])
    out[f'{os.path.basename(bag)}:sup'] = h(cmds)
plat = Platform(hx, 'hydraulic')
h0 = plat.state.extension.copy()
st = [plat.step(0.002, h0 + 0.005 * np.sin(np.arange(6) + k * 0.01)).pose for k in range(300)]
out['hydraulic'] = h(st)
plat = Platform(hx, 'linear')
st = [plat.step(0.00201 + 1e-5 * (k % 3), h0 + 0.005 * np.sin(np.arange(6) + k * 0.01)).pose for k in range(300)]
out['linear'] = h(st)
json.dump(out, open(sys.argv[1], 'w'), indent=1, sort_keys=True)
print('wrote', sys.argv[1], len(out))
