import csv, statistics as st, math, sys, glob
pre = sys.argv[1] if len(sys.argv) > 1 else 'b2'
def load(f): return {(r['store'],r['view'],r['lod']): r for r in csv.DictReader(open(f))}
runs = {}
for f in glob.glob(f'docs/bench/llvmpipe-7faf46c-ab/{pre}-*.csv'):
    _, v, s, i = f.rsplit('/',1)[1][:-4].split('-')
    runs[(v, s, int(i))] = load(f)
keys = []
for s in [s for s in ['etopo5','olinda','srtm3'] if ('old', s, 1) in runs]:
    keys += [k for k in runs[('old', s, 1)]]
print("| store | view | lod | old wall ms (median of 4) | new wall ms (median of 4) | new/old (median of 4 paired ratios) | steps/ray | fetches/ray |")
print("|---|---|---|---:|---:|---:|---:|---:|")
allr=[]
for k in keys:
    s=k[0]; n=len([1 for (v,ss,i) in runs if v=='old' and ss==s])
    ow=[float(runs[('old',s,i)][k]['wall_ms']) for i in range(1,n+1)]
    nw=[float(runs[('new',s,i)][k]['wall_ms']) for i in range(1,n+1)]
    pr=[b/a for a,b in zip(ow,nw)]
    allr+=pr
    steps={runs[(v,s,i)][k]['steps_per_ray'] for v in ('old','new') for i in range(1,n+1)}
    fet={runs[(v,s,i)][k]['fetches_per_ray'] for v in ('old','new') for i in range(1,n+1)}
    assert len(steps)==1 and len(fet)==1, (k, steps, fet)
    print(f"| {k[0]} | {k[1]} | {k[2]} | {st.median(ow):.1f} | {st.median(nw):.1f} | {st.median(pr):.3f} | {float(steps.pop()):.2f} | {float(fet.pop()):.2f} |")
g=math.exp(st.mean([math.log(x) for x in allr]))
print(f"\nall {len(allr)} paired ratios: geomean {g:.3f}, median {st.median(allr):.3f}, p10 {sorted(allr)[len(allr)//10]:.3f}, p90 {sorted(allr)[len(allr)*9//10]:.3f}")
