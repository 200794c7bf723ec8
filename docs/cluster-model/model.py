"""The cluster model of docs/cluster.md, calibrated on one run and applied to W workers.

usage: model.py CALIBRATION_RUN [W ...]   (a run folder with embodied.jsonl and generations.jsonl)
       model.py CALIBRATION_RUN --check RUN W   (predict RUN's stages from the calibration, per stage)
Each batch of J episodes of mean CPU time e takes e * max(J / W, k(min(J, W))), k(n) = 1 + 0.5 ln n,
with the batch size taken as each generation's mean. The abstract stage's CPU time A takes A / W.
`ahead`: a runner of width W is handed batches of at least W episodes while a genome has them
(40f499d), so a stage loop of S batches of mean J becomes ceil(S*J / max(J, W)) batches.
"""
import json, math, sys, os

def lines(path):
    if path.endswith('.zst'):
        import subprocess
        text = subprocess.run(['zstd', '-dc', path], capture_output=True, text=True).stdout
    else:
        text = open(path).read()
    return [json.loads(l) for l in text.splitlines() if l.strip()]

def run(folder):
    emb = lines(os.path.join(folder, 'embodied.jsonl'))
    g = os.path.join(folder, 'generations.jsonl')
    gens = lines(g if os.path.exists(g) else g + '.zst')
    wall = {x['generation']: x['wall_time_s'] for x in gens}
    return emb, wall

def k(n):
    return 1 + 0.5 * math.log(max(n, 1))

def calibrate(folder, threads):
    emb, wall = run(folder)
    A = sum(e['abstract_s'] for e in emb) * threads
    sel = sum(e['episodes'] - e['confirmation_episodes'] for e in emb)
    conf = sum(e['confirmation_episodes'] for e in emb)
    es = sum(e['episodes_s'] for e in emb)
    cs = sum(e['confirmations_s'] for e in emb)
    serial = sum(wall[e['generation']] - e['abstract_s'] - e['episodes_s'] - e['confirmations_s'] for e in emb)
    # On T threads a stage of mean J takes e * max(J/T, k(min(J,T))); invert for e.
    def unit(kind):
        t = 0.0
        for e in emb:
            n = e['episodes'] - e['confirmation_episodes'] if kind == 'sel' else e['confirmation_episodes']
            b = e['episode_batches'] if kind == 'sel' else e['confirmation_batches']
            if b == 0 or n == 0:
                continue
            J = n / b
            t += b * max(J / threads, k(min(J, threads)))
        return (es if kind == 'sel' else cs) / t if t else 0.0
    return dict(A=A, e_sel=unit('sel'), e_conf=unit('conf'), serial=serial, emb=emb)

def predict(cal, emb, W, ahead=False):
    parts = dict(abstract=0.0, selection=0.0, confirmations=0.0)
    parts['abstract'] = cal['A'] / W
    for e in emb:
        for kind, n, b, unit in (('selection', e['episodes'] - e['confirmation_episodes'], e['episode_batches'], cal['e_sel']),
                                 ('confirmations', e['confirmation_episodes'], e['confirmation_batches'], cal['e_conf'])):
            if b == 0 or n == 0:
                continue
            J = n / b
            if ahead and J < W:
                b = math.ceil(n / W)
                J = n / b
            parts[kind] += unit * b * max(J / W, k(min(J, W)))
    parts['serial'] = cal['serial']
    parts['total'] = sum(parts.values())
    return parts

if __name__ == '__main__':
    folder = sys.argv[1]
    threads = int(os.environ.get('THREADS', '1'))
    cal = calibrate(folder, threads)
    print('calibration %s on %d: A %.0f s CPU, selection episode %.3f s, confirmation episode %.3f s, serial %.1f s'
          % (folder, threads, cal['A'], cal['e_sel'], cal['e_conf'], cal['serial']))
    if len(sys.argv) > 2 and sys.argv[2] == '--check':
        other, W = sys.argv[3], int(sys.argv[4])
        emb, wall = run(other)
        p = predict(cal, cal['emb'], W)
        m = dict(abstract=sum(e['abstract_s'] for e in emb), selection=sum(e['episodes_s'] for e in emb),
                 confirmations=sum(e['confirmations_s'] for e in emb))
        m['total'] = sum(wall[e['generation']] for e in emb)
        m['serial'] = m['total'] - m['abstract'] - m['selection'] - m['confirmations']
        for key in ('abstract', 'selection', 'confirmations', 'serial', 'total'):
            print('%-14s predicted %7.1f s measured %7.1f s (%+.1f%%)' % (key, p[key], m[key], 100 * (p[key] / m[key] - 1) if m[key] else 0))
    else:
        for W in map(int, sys.argv[2:]):
            for ahead in (False, True):
                p = predict(cal, cal['emb'], W, ahead)
                print('W %3d %s: ' % (W, 'ahead ' if ahead else 'stages') + ', '.join('%s %.0f s' % (k_, v) for k_, v in p.items()))
