import sys, collections
samples = []
cur = None
for line in open(sys.argv[1]):
    if not line.strip():
        if cur: samples.append(cur)
        cur = None; continue
    if not line.startswith('\t') and not line.startswith(' '):
        p = line.split(); cur = [p[0], int(p[1]), []]
    else:
        s = line.strip().split(None, 1)
        cur[2].append(s[1] if len(s) > 1 else '?')
if cur: samples.append(cur)
tot = sum(s[1] for s in samples)
main_tid = collections.Counter(s[0] for s in samples).most_common(1)[0][0]
def has(st, key): return any(key in f for f in st)
def phase(st):
    for k, name in [('replay_check', 'replay of the final plan'), ('write_', 'writing results'),
                    ('backtracking_line_search', 'line search rollouts'),
                    ('sensitivity_combinations', 'derivatives'), ('gauss_newton_hessian', 'derivatives'),
                    ('objective_curvature', 'derivatives'), ('adjoint_gradient', 'derivatives'), ('linearize', 'derivatives'),
                    ('start_solve', 'initial rollout (+ its derivatives)'),
                    ('solve_static_equilibrium', 'equilibrium'), ('load_scene', 'scene set-up'), ('build_scene', 'scene set-up')]:
        if has(st, k): return name
    return 'other / unattributed'
def op(st):
    for k, name in [('cholmod_factorize', 'CHOLMOD factorization'), ('cholmod_solve', 'CHOLMOD solves'),
                    ('hessian_values', 'element Hessians (assembly)'), ('assemble_hessian', 'scatter into CSC (assembly)'),
                    ('::gradient', 'residual / gradient'), ('add_gradient', 'residual / gradient'),
                    ('::value', 'energy values (line search in a step)'), ('::energy', 'energy values (line search in a step)'),
                    ('add_lag_block_times', 'lag blocks × vectors (derivatives)'),
                    ('malloc', 'allocation'), ('memset', 'memset'), ('free', 'allocation'), ('operator new', 'allocation')]:
        if has(st, k): return name
    return 'other'
P = collections.Counter(); Op = collections.Counter(); T = collections.Counter(); PO = collections.Counter()
for tid, per, st in samples:
    if tid != main_tid:
        T['worker threads'] += per; p = 'worker threads (OpenBLAS)'; o = 'worker threads'
    else:
        p = phase(st); o = op(st)
    P[p] += per; Op[o] += per; PO[(p, o)] += per
print(f'samples {len(samples)}, threads {len(set(s[0] for s in samples))}, main share {1 - T["worker threads"]/tot:.3f}')
print('## by phase'); [print(f'{v/tot*100:5.1f}%  {k}') for k, v in P.most_common()]
print('## by operation'); [print(f'{v/tot*100:5.1f}%  {k}') for k, v in Op.most_common()]
print('## phase x operation (>1%)'); [print(f'{v/tot*100:5.1f}%  {k[0]} / {k[1]}') for k, v in PO.most_common() if v/tot > 0.01]
